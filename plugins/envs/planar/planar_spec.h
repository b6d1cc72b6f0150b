// One description of each planar robot of the MuJoCo tasks (inverted-pendulum,
// inverted-double-pendulum, hopper, walker2d), read by both physics backends: ODE builds its
// bodies and joints from it (plugins/envs/ode_support), MuJoCo compiles the MJCF model generated
// from it (plugins/envs/mujoco_support). Nothing here knows an engine.
//
// A robot is a chain of capsule links in MuJoCo's x-z plane with hinge joints about +-y, rooted
// either on a slider along x (the carts) or free in the plane (the walkers' rootx, rootz, rooty).
// Points are given as (x, z) in MuJoCo's world frame at qpos0, angles as pitch about +y.
// Generalized coordinates follow MuJoCo: qpos = [root..., hinge angles in link order], each hinge
// angle the rotation of the child relative to its parent about the joint axis.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace spotter::planar {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A point or direction in MuJoCo's x-z plane.
struct Vec2 {
  double x = 0, z = 0;
};

/// How the root link moves relative to the world.
enum class RootType {
  kSliderX,  ///< One DOF: a slider along x (qpos[0] = x displacement of the root link).
  kPlanar,   ///< Three DOF: rootx, rootz, rooty (x displacement, z, pitch about +y).
};

/// One capsule link and the joint to its parent.
struct LinkSpec {
  std::string name;
  Vec2 from, to;          ///< Capsule axis endpoints, MuJoCo world frame at qpos0.
  double radius = 0.05;   ///< Capsule radius (m).
  double density = 1000;  ///< kg/m^3 (MuJoCo's default).
  int parent = -1;        ///< Index of the parent link; -1 for the root (link 0 only).
  // The hinge to the parent (ignored for the root).
  std::string joint;     ///< The hinge's MuJoCo name ("thigh_joint"); empty: "<name>_joint".
  Vec2 anchor;           ///< Hinge anchor, MuJoCo world frame at qpos0.
  int axis = 1;          ///< +1: MuJoCo axis (0, 1, 0); -1: (0, -1, 0).
  double lower = -kInf;  ///< Hinge limit (rad), -inf/inf for none; within [-pi, pi].
  double upper = kInf;
  double damping = 0;   ///< N m s/rad.
  double armature = 0;  ///< kg m^2.
  // Contact.
  bool collides = false;  ///< Has a capsule geom in the contact pairs.
  double friction = 1;    ///< The geom's sliding friction.
};

/// A colliding capsule on a hinge about MuJoCo's (0, -1, 0), as the locomotion robots' links
/// are (for the root, `parent` -1: the hinge fields are ignored).
LinkSpec LegLink(const char* name, Vec2 from, Vec2 to, double radius, int parent, Vec2 anchor,
                 double lower, double upper, double friction, double damping, double armature);

/// MuJoCo's soft-constraint parameters of a joint limit or a contact: solref = (timeconst, 1),
/// solimp = (dmin, dmax, width, midpoint, power). The constrained acceleration of a violated
/// constraint is (1 - d) a0 + d a_ref with a_ref = -B v - K d r (r the violation, v its rate),
/// K = 1 / (dmax^2 tc^2), B = 2 / (dmax tc), and the impedance d rising from dmin to dmax over
/// the first `width` of violation. The ODE backend maps them onto its stops and contact rows
/// (plugins/envs/ode_support/planar_model.h says how).
struct Softness {
  double timeconst = 0.02;
  double dmin = 0.9, dmax = 0.95, width = 0.001;
  double midpoint = 0.5, power = 2;  ///< the shape of the rise (MuJoCo's defaults)
  /// d at a violation r (m or rad; its sign is ignored), MuJoCo's solimp curve: two power arcs
  /// that meet at `midpoint` of the width.
  double Impedance(double r) const;
  double Stiffness() const { return 1 / (dmax * dmax * timeconst * timeconst); }  ///< K
  double Damping() const { return 2 / (dmax * timeconst); }                       ///< B
};
using LimitSoftness = Softness;

/// The contacts: which geoms touch, their friction and softness. MuJoCo reads solref, solimp,
/// margin and the condims; the ODE backend derives its contact softness from the same numbers
/// (plugins/envs/ode_support/planar_model.h).
struct ContactSpec {
  bool floor = false;           ///< A floor plane at z = 0 (MuJoCo frame).
  double floor_friction = 1;    ///< The floor geom's sliding friction.
  bool self_collision = false;  ///< Non-adjacent colliding links touch each other.
  /// Contacts turn on within this gap (m), MuJoCo's geom margin (on every geom and the floor).
  double margin = 0;
  /// condim of the robot's geoms: 3 (friction) or 1 (frictionless). A contact with the floor
  /// (condim 3) takes the larger, so only contacts between links can be frictionless.
  int link_condim = 3;
  Softness softness;  ///< solref and solimp of every contact
};

/// MuJoCo's global options the Gymnasium models set (the rest are MuJoCo's defaults: Newton
/// solver, pyramidal cone, 100 iterations, tolerance 1e-8).
struct MujocoOptions {
  double timestep = 0.002;  ///< s; the control period is timestep x frame_skip.
  int frame_skip = 4;
  bool rk4 = true;  ///< integrator="RK4" (every one of the four models); false: Euler.
};

struct ModelSpec {
  std::string name;  ///< The model's name ("hopper").
  RootType root = RootType::kPlanar;
  /// kSliderX: the slider's range (m; -inf/inf for none) and damping.
  double slider_lower = -kInf, slider_upper = kInf, slider_damping = 0;
  /// kPlanar: qpos[1] is the root centre's z minus its z at qpos0 plus this (MuJoCo's ref).
  double root_z_ref = 0;
  std::vector<LinkSpec> links;  ///< links[0] is the root; parents come before children.
  Vec2 gravity = {0, -9.81};
  LimitSoftness limits;
  ContactSpec contacts;
  MujocoOptions mujoco;
  double h = 0.002;  ///< The simulation step (s), set by the env from its control period.
};

/// MuJoCo's rotation about +y by `pitch` applied to an x-z vector.
Vec2 Rotate(double pitch, Vec2 v);
inline Vec2 Add(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
inline Vec2 Sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
/// The centre of a link's capsule at qpos0.
inline Vec2 Centre(const LinkSpec& l) { return {(l.from.x + l.to.x) / 2, (l.from.z + l.to.z) / 2}; }

/// The diagonal of the inverse joint-space mass matrix at qpos0 (armature included), one entry
/// per generalized coordinate: what MuJoCo calls dof_invweight0 for slide and hinge joints, and
/// the scale its joint limits' softness refers to.
std::vector<double> InverseWeights(const ModelSpec& spec);

/// Each link's translational inverse weight at qpos0, one entry per link: the mean over the
/// three world axes of the diagonal of J M^-1 J^T at the link's centre of mass, what MuJoCo
/// calls body_invweight0[2 i] and the scale its contact softness refers to.
std::vector<double> BodyInverseWeights(const ModelSpec& spec);

/// The hinge name of link i (> 0): its `joint`, or "<name>_joint".
std::string JointName(const LinkSpec& link);

}  // namespace spotter::planar

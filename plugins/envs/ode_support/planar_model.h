// Articulated planar models on ODE, shared by the MuJoCo-task envs (inverted-pendulum,
// inverted-double-pendulum, hopper, walker2d): a chain of capsule links in MuJoCo's x-z plane
// with hinge joints about the y axis, rooted either on a slider along x (the carts) or free in
// the plane (the walkers' rootx, rootz, rooty).
//
// Frames. The model is described in MuJoCo's world frame at qpos0 (points as (x, z), angles as
// pitch about +y). It is simulated in ODE's frame with the mapping MuJoCo (x, y, z) -> ODE
// (x, z, -y), a proper rotation: the MuJoCo x-z plane is ODE's x-y plane (so ODE's Plane2D joint
// keeps a free root in it), gravity (gx, 0, gz) becomes (gx, gz, 0), and a pitch phi about +y is
// a rotation by -phi about ODE's z.
//
// Generalized coordinates follow MuJoCo: qpos = [root..., hinge angles in link order], each
// hinge angle the rotation of the child relative to its parent about the joint axis (+y or -y).
// Hinges are created with the bodies at qpos0 with the child as body1, so ODE's hinge angle and
// rate are MuJoCo's qpos and qvel and dJointAddHingeTorque is MuJoCo's joint force. A state
// write places every body by forward kinematics, so every joint holds exactly after it.
//
// Physics. Masses and inertias come from the capsule and density exactly as MuJoCo compiles them
// (dMassSetCapsule uses the same formula). Joint damping is an explicit torque -b qdot on both
// bodies each substep. Armature (reflected rotor inertia) is a user-mode dAMotor per joint with
// FMax = inf, CFM = h / armature and its target speed set to the joint's current rate before
// every substep: the motor then resists a change of joint speed with a torque -armature * qddot,
// exactly the extra diagonal entry MuJoCo adds to the mass matrix. Joint limits are ODE stops
// softened to MuJoCo's soft-constraint impedance (see LimitSoftness). Contacts come from an
// explicit list of geom pairs (the filters: which links touch the floor, which touch each
// other), with the pair's friction (the max of the two geoms, as MuJoCo mixes it), ODE's
// friction pyramid (dContactApprox1, MuJoCo's pyramidal cone) and soft ERP/CFM.
#pragma once

#include <ode/ode.h>

#include <limits>
#include <string>
#include <vector>

#include "ode_support.h"
#include "spotter/state_io.h"

namespace spotter::ode_support {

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
inline LinkSpec LegLink(const char* name, Vec2 from, Vec2 to, double radius, int parent,
                        Vec2 anchor, double lower, double upper, double friction, double damping,
                        double armature) {
  LinkSpec l;
  l.name = name;
  l.from = from;
  l.to = to;
  l.radius = radius;
  l.parent = parent;
  l.anchor = anchor;
  l.axis = -1;
  l.lower = lower;
  l.upper = upper;
  l.damping = damping;
  l.armature = armature;
  l.collides = true;
  l.friction = friction;
  return l;
}

/// MuJoCo's soft-constraint parameters of a joint limit (solref = (timeconst, 1), solimp =
/// (dmin, dmax, width)). In MuJoCo a violated limit gives the constrained acceleration
/// (1 - d) a0 + d a_ref with a_ref = -B v - K d r, K = 1 / (dmax^2 tc^2), B = 2 / (dmax tc).
/// An ODE stop row gives (1 - d') a0 + d' a_ref' with d' = A / (A + CFM / h) (A = 1 / I, I the
/// effective inertia) and a_ref' = -(ERP / h^2) r - v / h. So the stop is set to
/// CFM = h (1 - d) / (d I) and ERP = h^2 K d, with d = dmax: the same share of the pushing
/// torque leaks through and the same restoring stiffness (hence MuJoCo's static violation
/// (1 - d) a0 / (d^2 K)); only the damping differs (ODE stops the approach within a substep,
/// MuJoCo over about tc). I is the child link's inertia about its anchor plus the armature
/// (for the slider: the total moving mass).
struct LimitSoftness {
  double timeconst = 0.02;
  double dmax = 0.95;
};

/// Contact parameters: ODE soft ERP/CFM per contact point, and the floor.
struct ContactSpec {
  bool floor = false;           ///< A floor plane at z = floor_height (MuJoCo frame).
  double floor_height = 0;      ///< Lowered by MuJoCo's contact margin where there is one.
  double floor_friction = 1;    ///< The floor geom's sliding friction.
  bool self_collision = false;  ///< Non-adjacent colliding links touch each other.
  double erp = 0.2;
  double cfm = 1e-3;
};

struct ModelSpec {
  RootType root = RootType::kPlanar;
  /// kSliderX: the slider's range (m; -inf/inf for none) and damping.
  double slider_lower = -kInf, slider_upper = kInf, slider_damping = 0;
  /// kPlanar: qpos[1] is the root centre's z minus its z at qpos0 plus this (MuJoCo's ref).
  double root_z_ref = 0;
  std::vector<LinkSpec> links;  ///< links[0] is the root; parents come before children.
  Vec2 gravity = {0, -9.81};
  LimitSoftness limits;
  ContactSpec contacts;
  double h = 0.002;  ///< The ODE step (s), fixed per model.
};

/// The generalized coordinates of a planar-root or slider-root chain, on ODE bodies.
/// Owns its ODE world, geoms and joints (RAII). Not copyable.
class PlanarModel {
 public:
  /// Builds the model at qpos0. @throws Error naming `who` on a malformed spec.
  PlanarModel(std::string who, const ModelSpec& spec);
  ~PlanarModel();
  PlanarModel(const PlanarModel&) = delete;
  PlanarModel& operator=(const PlanarModel&) = delete;

  /// Entries of qpos (= of qvel).
  int nq() const { return nq_; }
  /// DOFs of the root (1 or 3); hinge i (link i + 1) is DOF root_dofs() + i.
  int root_dofs() const { return root_dofs_; }
  const ModelSpec& spec() const { return spec_; }

  /// Reads qpos and qvel (nq() entries each). Hinge and root angles read back wrapped to
  /// [-pi, pi].
  void GetState(double* qpos, double* qvel) const;
  /// Places every body by forward kinematics from qpos/qvel (nq() entries each, finite), and
  /// clears pending forces.
  void SetState(const double* qpos, const double* qvel);

  /// One ODE step of h: applies `force` (nq() generalized forces: the slider force and hinge
  /// torques; entries on a planar root are ignored) plus damping, sets the armature motors,
  /// collides, steps and clears the contacts.
  void Step(const double* force);

  /// Centre (MuJoCo x, z) and pitch about +y of link i.
  void LinkPose(int i, double& x, double& z, double& pitch) const;
  /// Where the point `p` (MuJoCo world frame at qpos0, rigid with link i) is now.
  Vec2 LinkPoint(int i, Vec2 p) const;
  /// The slider limit's force on the root along x during the last Step() (kSliderX), N: the
  /// slider joint's feedback along its axis (its other rows act across it), 0 when the stop was
  /// not engaged (ODE engages it when the position is at or beyond a stop).
  double slider_limit_force() const { return slider_limit_force_; }
  /// Contact points created during the last Step().
  int last_contacts() const { return last_contacts_; }
  /// The ODE body of link i (for tests and external forces; forces added before Step() act
  /// during it).
  dBodyID body(int i) const { return links_[i].body; }

  /// Appends every body's raw state to a state blob.
  void Write(StateWriter& w) const;
  /// Reads what Write() wrote without applying it (a truncated blob changes nothing).
  std::vector<BodyState> Read(StateReader& r) const;
  /// Applies what Read() returned, bit for bit.
  void Restore(const std::vector<BodyState>& saved);

 private:
  struct Link {
    dBodyID body = nullptr;
    dGeomID geom = nullptr;
    dJointID hinge = nullptr;  // to the parent
    dJointID motor = nullptr;  // armature
    Vec2 centre0;              // capsule centre at qpos0
  };
  struct Pair {
    dGeomID a, b;
    double mu;
  };

  std::string who_;
  ModelSpec spec_;
  int nq_ = 0;
  int root_dofs_ = 0;
  dWorldID world_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dGeomID floor_ = nullptr;
  dJointID root_joint_ = nullptr;  // slider or Plane2D
  dJointFeedback slider_feedback_{};
  double slider_limit_force_ = 0;
  std::vector<Link> links_;
  std::vector<Pair> pairs_;
  int last_contacts_ = 0;
};

}  // namespace spotter::ode_support

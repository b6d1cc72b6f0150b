// The ODE backend of the planar robots (plugins/envs/planar/planar_spec.h) the MuJoCo-task envs
// (inverted-pendulum, inverted-double-pendulum, hopper, walker2d) run on.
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
// exactly the extra diagonal entry MuJoCo adds to the mass matrix.
//
// Joint limits and contacts are MuJoCo's soft constraints written as ODE rows. ODE's dWorldStep
// solves (A + CFM / h) f = target - a0 over all rows at once, with f >= 0 on one-sided rows; MuJoCo
// solves (A + R) f = a_ref - a0 with the same true A = J M^-1 J^T. So a row with CFM = h R,
// ERP = h^2 K d (the spring K d r of a_ref through ODE's depth term) and a target velocity of
// (J v) (1 - B h) (which turns ODE's own -J v / h into a_ref's -B J v) is MuJoCo's row exactly,
// bounds included, in every pose and together with every other active row. Here d is MuJoCo's
// impedance at the row's violation r (planar_spec.h's Softness: solimp's curve from dmin to dmax),
// K = 1 / (dmax tc)^2 and B = 2 / (dmax tc).
//
// A violated joint limit (at or past it) is one frictionless contact row between the child and
// the parent at a point 1 m from the anchor along x with its normal along ODE's y: the hinge holds
// the anchor, so the row's separation rate is the limit's (q - lower, or upper - q) and its force
// a pure joint torque. Its R is (1 - d) / d times the joint's inverse weight at qpos0
// (planar::InverseWeights, tested equal to MuJoCo's dof_invweight0). ODE's own hinge stops, whose
// target is -v / h, are not used: they swallowed an impact within a substep that MuJoCo lets in by
// about v / B (0.05 against 0.40 rad for a walker's ankle in flight). The cart's slider keeps an
// ODE stop (its force is read back as a signal), with CFM and ERP as above and, while it moves
// further in, an extra force I d / (1 - d) (1 / h - B) v that gives it MuJoCo's damping when it is
// the only active row, as it is on the pendulum tasks (SoftStop).
//
// Contacts come from an explicit list of geom pairs (the filters: which links touch the floor,
// which touch each other), with the pair's friction mu (the max of the two geoms, as MuJoCo mixes
// it). The floor is raised by MuJoCo's contact margin. MuJoCo turns a point with friction into
// the four edges n +- mu t1, n +- mu t2 of a friction pyramid, each edge force >= 0, all four
// regularized by R = 2 mu^2 (1 + mu^2) w (1 - d) / d, w the sum of the two bodies' translational
// inverse weights at qpos0 (planar::BodyInverseWeights, tested equal to MuJoCo's
// body_invweight0), t1 along the capsule's axis on the floor (in the plane of motion). A planar
// robot never moves along t2, so those two edges act along n alone: one ODE row along n with
// R / 2. The other two are ODE rows along u = (n +- mu t1) / s, s = sqrt(1 + mu^2), with R / s^2
// and the spring divided by s (the row is the edge scaled by 1 / s). No ODE friction row is used:
// the edges are the cone, as in MuJoCo, and they make its friction soft (a steady push below the
// friction limit creeps). A frictionless pair (the hopper's links, condim 1) is the normal row
// alone with R = w (1 - d) / d. Nothing is calibrated: the standing depth, the drop rebound and
// the slide follow (tests/fidelity).
#pragma once

#include <ode/ode.h>

#include <memory>
#include <string>
#include <vector>

#include "ode_support.h"
#include "planar_physics.h"
#include "spotter/state_io.h"

namespace spotter::ode_support {

using planar::ModelSpec;
using planar::Vec2;

/// The generalized coordinates of a planar-root or slider-root chain, on ODE bodies.
/// Owns its ODE world, geoms and joints (RAII). Not copyable.
class PlanarModel final : public planar::PlanarPhysics {
 public:
  /// Builds the model at qpos0. @throws Error naming `who` on a malformed spec.
  PlanarModel(std::string who, const ModelSpec& spec);
  ~PlanarModel() override;
  PlanarModel(const PlanarModel&) = delete;
  PlanarModel& operator=(const PlanarModel&) = delete;

  /// Reads qpos and qvel (nq() entries each). Hinge and root angles read back wrapped to
  /// [-pi, pi].
  void GetState(double* qpos, double* qvel) const override;
  /// Places every body by forward kinematics from qpos/qvel (nq() entries each, finite), and
  /// clears pending forces.
  void SetState(const double* qpos, const double* qvel) override;

  /// One ODE step of h: applies `force` (nq() generalized forces: the slider force and hinge
  /// torques; entries on a planar root are ignored) plus damping, sets the armature motors,
  /// collides, steps and clears the contacts.
  void Step(const double* force) override;

  /// Centre (MuJoCo x, z) and pitch about +y of link i.
  void LinkPose(int i, double& x, double& z, double& pitch) const override;
  /// The slider limit's force on the root along x during the last Step() (kSliderX), N: the
  /// slider joint's feedback along its axis (its other rows act across it), 0 when the stop was
  /// not engaged (ODE engages it when the position is at or beyond a stop).
  double slider_limit_force() const override { return slider_limit_force_; }
  /// Contact points created during the last Step().
  int last_contacts() const override { return last_contacts_; }
  /// The ODE body of link i (for tests and external forces; forces added before Step() act
  /// during it).
  dBodyID body(int i) const { return links_[i].body; }

  /// Every body's raw state (ode_support.h's BodyState), in link order.
  void Write(StateWriter& w) const override;
  std::vector<double> Read(StateReader& r) const override;
  void Restore(const std::vector<double>& saved) override;

 private:
  /// Sets a stop's ERP and CFM to MuJoCo's impedance at the joint's violation and returns the
  /// extra force along the joint that gives the stop MuJoCo's damping (see above): 0 unless the
  /// joint is at or past a stop and moving further in.
  double SoftStop(dJointID joint, bool slider, double q, double v, double lower, double upper,
                  double inertia) const;

  struct Link {
    dBodyID body = nullptr;
    dGeomID geom = nullptr;
    dJointID hinge = nullptr;  // to the parent
    dJointID motor = nullptr;  // armature
    Vec2 centre0;              // capsule centre at qpos0
    double stop_inertia = 0;   // 1 / the hinge's inverse weight at qpos0 (its stop's scale)
  };
  struct Pair {
    dGeomID a, b;
    double mu;
    double weight;  // the sum of the two links' translational inverse weights at qpos0
  };
  /// A hinge's violated limit as a contact row (none when within its range).
  void AddStopRow(const Link& link, const planar::LinkSpec& l, double q, double qdot);
  /// One contact point of `pair` as ODE rows with MuJoCo's impedance (see above).
  void AddContactRows(const Pair& pair, const dContactGeom& point);

  dWorldID world_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dGeomID floor_ = nullptr;
  dJointID root_joint_ = nullptr;  // slider or Plane2D
  dJointFeedback slider_feedback_{};
  double slider_limit_force_ = 0;
  double slider_inertia_ = 0;  // 1 / the slider's inverse weight at qpos0 (its stop's scale)
  std::vector<Link> links_;
  std::vector<Pair> pairs_;
  int last_contacts_ = 0;
};

/// The ODE backend's PhysicsFactory.
std::unique_ptr<planar::PlanarPhysics> MakeOdePhysics(const std::string& who,
                                                      const ModelSpec& spec);

}  // namespace spotter::ode_support

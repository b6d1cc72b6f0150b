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
// Joint limits, matched to MuJoCo's. A violated MuJoCo limit (planar_spec.h's LimitSoftness)
// gives the joint the acceleration (1 - d) a0 + d (-B v - K d r): a0 the acceleration without
// the limit, r the violation, v its rate, B = 2 / (dmax tc), K = 1 / (dmax tc)^2. An ODE stop
// row with CFM = h (1 - d) / (d I) and ERP = h^2 K d gives
// (1 - d') a0 + d' (-v / h - K d r), d' = A / (A + (1 - d) / (d I)) with A the joint's true
// inverse inertia at this instant (the LCP's diagonal). MuJoCo scales its regularizer the same
// way by the inverse weight at qpos0, so with 1 / I = that weight (planar::InverseWeights, equal
// to MuJoCo's dof_invweight0: tested) d' is MuJoCo's effective impedance in every pose: the same
// leak of the pushing force and the same stiffness,
// but a damping of 1 / h = 500 /s where MuJoCo has B = 105 /s, so an ODE stop swallows an
// impact within a substep that MuJoCo lets in by about v / B (0.05 against 0.40 rad for a
// walker's ankle in flight). While the joint moves further into a stop, an extra torque
// I d / (1 - d) (1 / h - B) v on the joint (StopDamping) turns ODE's 1 / h into MuJoCo's B
// exactly, since the stop row passes (1 - d') of it on and (1 - d') I d / (1 - d) A = d': the
// overshoot then matches MuJoCo's
// (the fidelity suite, tests/fidelity). Moving out of a stop it is left alone: there the row
// could let go and the torque would act in full.
//
// Contacts come from an explicit list of geom pairs (the filters: which links touch the floor,
// which touch each other), with the pair's friction (the max of the two geoms, as MuJoCo mixes
// it) and ODE's friction pyramid (dContactApprox1, MuJoCo's pyramidal cone). The floor is raised
// by MuJoCo's contact margin. Each contact point's normal row is a spring and damper
// (ContactSpec's ode_stiffness, ode_damping; as ODE's ERP = h kp / (h kp + kd),
// CFM = 1 / (h kp + kd)), calibrated per robot so that it rests as deep in the floor and
// rebounds from a drop as high as on MuJoCo, whose contact impedance on a pyramidal cone has
// no closed form worth copying here.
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
  /// The extra force along a stopped joint that gives its stop MuJoCo's damping (see above): 0
  /// unless the joint is at or past a stop and moving further in.
  double StopDamping(double q, double v, double lower, double upper, double inertia) const;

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
  };

  dWorldID world_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dGeomID floor_ = nullptr;
  dJointID root_joint_ = nullptr;  // slider or Plane2D
  dJointFeedback slider_feedback_{};
  double slider_limit_force_ = 0;
  double slider_inertia_ = 0;  // 1 / the slider's inverse weight at qpos0 (its stop's scale)
  // A contact point's spring as ODE's soft ERP and CFM: ERP = h kp / (h kp + kd),
  // CFM = 1 / (h kp + kd).
  double contact_erp_ = 0, contact_cfm_ = 0;
  std::vector<Link> links_;
  std::vector<Pair> pairs_;
  int last_contacts_ = 0;
};

/// The ODE backend's PhysicsFactory.
std::unique_ptr<planar::PlanarPhysics> MakeOdePhysics(const std::string& who,
                                                      const ModelSpec& spec);

}  // namespace spotter::ode_support

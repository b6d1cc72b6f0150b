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
// exactly the extra diagonal entry MuJoCo adds to the mass matrix. Joint limits are ODE stops
// softened to MuJoCo's soft-constraint impedance (see LimitSoftness). Contacts come from an
// explicit list of geom pairs (the filters: which links touch the floor, which touch each
// other), with the pair's friction (the max of the two geoms, as MuJoCo mixes it), ODE's
// friction pyramid (dContactApprox1, MuJoCo's pyramidal cone) and soft ERP/CFM.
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

/// The ODE backend's PhysicsFactory.
std::unique_ptr<planar::PlanarPhysics> MakeOdePhysics(const std::string& who,
                                                      const ModelSpec& spec);

}  // namespace spotter::ode_support

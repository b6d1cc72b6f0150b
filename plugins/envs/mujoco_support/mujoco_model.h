// The MuJoCo backend of the planar robots: the model compiled from the generated MJCF (mjcf.h)
// by the MuJoCo library the system has (Debian's libmujoco-dev), stepped with mj_step.
//
// Generalized coordinates are MuJoCo's own (qpos = qvel layout, one DOF per joint, in link
// order), so GetState/SetState copy them. A control period is `substeps` mj_step calls with the
// env's generalized forces in qfrc_applied (the same as MuJoCo's motors: gear x clamped ctrl on
// the joint), damping and armature MuJoCo's own. The saved state is time, qpos, qvel and
// qacc_warmstart (the Newton solver's starting point): restoring it steps on to the same bits.
// A state write zeroes the warm start and runs mj_forward, as Gymnasium's set_state does after
// mj_resetData. A step that MuJoCo flags as diverged (bad qacc, qpos or qvel) is an Error naming
// the env, never a silent reset.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "planar_physics.h"

namespace spotter::mujoco_support {

class MujocoModel final : public planar::PlanarPhysics {
 public:
  /// Compiles the model. @throws Error naming `who` when MuJoCo refuses it (with its message).
  MujocoModel(std::string who, const planar::ModelSpec& spec);
  ~MujocoModel() override;
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  void GetState(double* qpos, double* qvel) const override;
  void SetState(const double* qpos, const double* qvel) override;
  void Step(const double* force) override;
  void LinkPose(int i, double& x, double& z, double& pitch) const override;
  /// qfrc_constraint on the slider after the last mj_step (Gymnasium's value).
  double slider_limit_force() const override;
  int last_contacts() const override { return data_->ncon; }
  void Write(StateWriter& w) const override;
  std::vector<double> Read(StateReader& r) const override;
  void Restore(const std::vector<double>& saved) override;

  /// The compiled model and its data (for tests and measurements).
  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }

 private:
  /// Updates body positions from qpos if a step or write left them behind (mj_kinematics).
  void Kinematics() const;

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mutable bool kinematics_current_ = false;
};

/// The MuJoCo backend's PhysicsFactory.
std::unique_ptr<planar::PlanarPhysics> MakeMujocoPhysics(const std::string& who,
                                                         const planar::ModelSpec& spec);

}  // namespace spotter::mujoco_support

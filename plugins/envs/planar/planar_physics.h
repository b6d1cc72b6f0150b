// The physics a planar env runs on: the generalized coordinates of a ModelSpec robot, stepped by
// one engine. The ODE backend (plugins/envs/ode_support/planar_model.h) and the MuJoCo backend
// (plugins/envs/mujoco_support/mujoco_model.h) implement it; the envs (planar_env.h) see only
// this.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "planar_spec.h"
#include "spotter/state_io.h"

namespace spotter::planar {

class PlanarPhysics {
 public:
  virtual ~PlanarPhysics() = default;

  /// Entries of qpos (= of qvel).
  int nq() const { return nq_; }
  /// DOFs of the root (1 or 3); hinge i (link i + 1) is DOF root_dofs() + i.
  int root_dofs() const { return root_dofs_; }
  const ModelSpec& spec() const { return spec_; }

  /// Reads qpos and qvel (nq() entries each).
  virtual void GetState(double* qpos, double* qvel) const = 0;
  /// Places every body at qpos/qvel (nq() entries each, finite) and clears pending forces.
  virtual void SetState(const double* qpos, const double* qvel) = 0;
  /// One simulation step of spec().h with the generalized forces `force` (nq() entries: the
  /// slider force and hinge torques; entries on a planar root are ignored) held, plus damping.
  virtual void Step(const double* force) = 0;

  /// Centre (MuJoCo x, z) and pitch about +y of link i's capsule.
  virtual void LinkPose(int i, double& x, double& z, double& pitch) const = 0;
  /// Where the point `p` (MuJoCo world frame at qpos0, rigid with link i) is now.
  Vec2 LinkPoint(int i, Vec2 p) const;
  /// The slider limit's force on the root along x during the last Step() (kSliderX), N; 0 when
  /// the limit was not engaged.
  virtual double slider_limit_force() const = 0;
  /// Contact points active in the last Step().
  virtual int last_contacts() const = 0;

  /// Appends the engine's full state to a state blob (bit-exact: a restored state steps on to
  /// the same numbers).
  virtual void Write(StateWriter& w) const = 0;
  /// Reads what Write() wrote without applying it (a truncated blob changes nothing).
  virtual std::vector<double> Read(StateReader& r) const = 0;
  /// Applies what Read() returned, bit for bit.
  virtual void Restore(const std::vector<double>& saved) = 0;

 protected:
  /// Checks the spec (a root first, parents before children, real capsules, limits within
  /// [-pi, pi], a positive step) and sets nq() and root_dofs(). @throws Error naming `who`.
  PlanarPhysics(std::string who, const ModelSpec& spec);

  const std::string who_;
  const ModelSpec spec_;

 private:
  int nq_ = 0;
  int root_dofs_ = 0;
};

/// Makes the physics of `spec` for the env `who`: one per backend.
using PhysicsFactory = std::unique_ptr<PlanarPhysics> (*)(const std::string& who,
                                                          const ModelSpec& spec);

}  // namespace spotter::planar

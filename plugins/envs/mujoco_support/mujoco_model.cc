#include "mujoco_model.h"

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <utility>

#include "mjcf.h"
#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter::mujoco_support {
namespace {

/// MuJoCo's fatal errors (out of memory in mjData) end the process through its handler; this one
/// says so on one line and aborts, so the host's crash handler names the plugin call. Warnings
/// are read from mjData's counters after each step instead of printed.
void OnMujocoError(const char* message) {
  std::fprintf(stderr, "spotter: MuJoCo error: %s\n", message);
  std::abort();
}
void OnMujocoWarning(const char*) {}

/// Compiles `xml` through MuJoCo's in-memory file system. mj_loadXML keeps global parser state,
/// so one compile at a time.
mjModel* Compile(const std::string& who, const std::string& xml) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  static std::once_flag handlers;
  std::call_once(handlers, [] {
    // MuJoCo stays loaded for the life of the process, as ODE does (ode_support.cc): unloaded with
    // the last env plugin, it would orphan what its global state holds. A later plugin sets the
    // handlers again to its own functions before its first MuJoCo call.
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&mj_loadXML), &info) != 0 && info.dli_fname != nullptr) {
      dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    }
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  SPOTTER_THROW_UNLESS(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) == 0,
                       Error, who + ": MuJoCo's in-memory file system refused the model");
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  SPOTTER_THROW_UNLESS(model != nullptr, Error,
                       who + ": MuJoCo refused the generated model: " + std::string(error));
  return model;
}

/// The warnings that mean the simulation diverged (MuJoCo then resets mjData on its own).
int Divergences(const mjData* d) {
  return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
         d->warning[mjWARN_BADQVEL].number;
}

}  // namespace

MujocoModel::MujocoModel(std::string who, const planar::ModelSpec& spec)
    : PlanarPhysics(std::move(who), spec) {
  model_ = Compile(who_, Mjcf(spec_));
  SPOTTER_THROW_UNLESS(model_->nq == nq() && model_->nv == nq(), Error,
                       who_ + ": the compiled model has " + std::to_string(model_->nq) +
                           " coordinates, not " + std::to_string(nq()));
  data_ = mj_makeData(model_);
  mj_forward(model_, data_);
  kinematics_current_ = true;
}

MujocoModel::~MujocoModel() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void MujocoModel::GetState(double* qpos, double* qvel) const {
  std::copy(data_->qpos, data_->qpos + nq(), qpos);
  std::copy(data_->qvel, data_->qvel + nq(), qvel);
}

void MujocoModel::SetState(const double* qpos, const double* qvel) {
  std::copy(qpos, qpos + nq(), data_->qpos);
  std::copy(qvel, qvel + nq(), data_->qvel);
  mju_zero(data_->qacc_warmstart, model_->nv);
  mju_zero(data_->qfrc_applied, model_->nv);
  mj_forward(model_, data_);
  kinematics_current_ = true;
}

void MujocoModel::Step(const double* force) {
  // Generalized forces on the slider and the hinges; the planar root's three DOFs are free.
  for (int k = 0; k < nq(); ++k) {
    const bool free_root = spec_.root == planar::RootType::kPlanar && k < root_dofs();
    data_->qfrc_applied[k] = free_root ? 0.0 : force[k];
  }
  const int before = Divergences(data_);
  mj_step(model_, data_);
  kinematics_current_ = false;
  SPOTTER_THROW_UNLESS(Divergences(data_) == before, Error,
                       who_ + ": MuJoCo's simulation diverged at t = " + FormatDouble(data_->time) +
                           " s (a bad acceleration or state)");
}

void MujocoModel::Kinematics() const {
  if (kinematics_current_) return;
  // Positions only: the dynamics of the next step start from qpos and qvel (mj_forward), so this
  // changes no number of the simulation.
  mj_kinematics(model_, data_);
  kinematics_current_ = true;
}

void MujocoModel::LinkPose(int i, double& x, double& z, double& pitch) const {
  Kinematics();
  const int body = i + 1;  // body 0 is the world
  x = data_->xipos[3 * body];
  z = data_->xipos[3 * body + 2];
  const double* r = data_->xmat + 9 * body;
  pitch = std::atan2(r[2], r[0]);
}

double MujocoModel::slider_limit_force() const {
  return spec_.root == planar::RootType::kSliderX ? data_->qfrc_constraint[0] : 0.0;
}

void MujocoModel::Write(StateWriter& w) const {
  w.Put(data_->time);
  for (int k = 0; k < nq(); ++k) w.Put(data_->qpos[k]);
  for (int k = 0; k < nq(); ++k) w.Put(data_->qvel[k]);
  for (int k = 0; k < nq(); ++k) w.Put(data_->qacc_warmstart[k]);
}

std::vector<double> MujocoModel::Read(StateReader& r) const {
  std::vector<double> out(1 + 3 * static_cast<std::size_t>(nq()));
  for (double& v : out) v = r.Get<double>();
  return out;
}

void MujocoModel::Restore(const std::vector<double>& saved) {
  const std::size_t n = static_cast<std::size_t>(nq());
  SPOTTER_THROW_UNLESS(saved.size() == 1 + 3 * n, Error,
                       who_ + ": the saved state is not one of this model");
  data_->time = saved[0];
  std::copy(saved.begin() + 1, saved.begin() + 1 + n, data_->qpos);
  std::copy(saved.begin() + 1 + n, saved.begin() + 1 + 2 * n, data_->qvel);
  std::copy(saved.begin() + 1 + 2 * n, saved.end(), data_->qacc_warmstart);
  kinematics_current_ = false;
}

std::unique_ptr<planar::PlanarPhysics> MakeMujocoPhysics(const std::string& who,
                                                         const planar::ModelSpec& spec) {
  return std::make_unique<MujocoModel>(who, spec);
}

}  // namespace spotter::mujoco_support

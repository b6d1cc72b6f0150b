// The MuJoCo backend on real MuJoCo: the generated model has the robots' masses, joints and
// contacts, steps as the physics says, restores bit for bit, and reports a divergence.
#include "mujoco_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mjcf.h"
#include "robots.h"
#include "spotter/error.h"
#include "spotter/state_io.h"

namespace {

using spotter::mujoco_support::MujocoModel;
using spotter::planar::ModelSpec;

ModelSpec WithStep(ModelSpec m, double h) {
  m.h = h;
  return m;
}

// The capsule masses MuJoCo compiles (density 1000) are the robots' published ones.
TEST(MujocoModel, CompilesTheRobotsWithTheirMasses) {
  MujocoModel hopper("test", WithStep(spotter::planar::HopperModel(), 0.002));
  const std::vector<double> masses = {3.66519143, 4.05789051, 2.7813567, 5.31557477};
  ASSERT_EQ(hopper.model()->nbody, 5);
  for (int b = 1; b < 5; ++b) EXPECT_NEAR(hopper.model()->body_mass[b], masses[b - 1], 1e-7);
  EXPECT_EQ(hopper.model()->nq, 6);
  EXPECT_NEAR(hopper.model()->qpos0[1], 1.25, 1e-15);  // rootz's ref
  EXPECT_NEAR(hopper.model()->dof_armature[3], 1.0, 1e-15);
  MujocoModel walker("test", WithStep(spotter::planar::Walker2dModel(), 0.002));
  EXPECT_EQ(walker.model()->nq, 9);
  EXPECT_NEAR(walker.model()->body_mass[4], 3.16672539, 1e-7);  // a foot
  MujocoModel cart("test", WithStep(spotter::planar::InvertedPendulumModel(), 0.02));
  EXPECT_NEAR(cart.model()->body_mass[1], 10.4719755, 1e-6);
  EXPECT_NEAR(cart.model()->body_mass[2], 5.01859164, 1e-6);
  EXPECT_NEAR(cart.model()->opt.timestep, 0.02, 1e-15);
  EXPECT_EQ(cart.model()->opt.integrator, mjINT_RK4);
}

// Standing on the floor the hopper touches it with the foot; in the air it falls at g.
TEST(MujocoModel, TheHopperFallsAndLands) {
  MujocoModel hopper("test", WithStep(spotter::planar::HopperModel(), 0.002));
  const double zero[6] = {};
  double qpos[6] = {0, 1.25, 0, 0, 0, 0}, qvel[6] = {};
  hopper.SetState(qpos, qvel);
  for (int i = 0; i < 20; ++i) hopper.Step(zero);  // 0.04 s: the foot falls 7.8 mm of its 40
  hopper.GetState(qpos, qvel);
  EXPECT_NEAR(qvel[1], -9.81 * 0.04, 1e-9);
  EXPECT_EQ(hopper.last_contacts(), 0);
  for (int i = 0; i < 200; ++i) hopper.Step(zero);
  EXPECT_GT(hopper.last_contacts(), 0);
  double x = 0, z = 0, pitch = 0;
  hopper.LinkPose(3, x, z, pitch);  // the foot
  EXPECT_NEAR(z, 0.06, 0.02);
}

// Save, step, restore, step again: the same bits.
TEST(MujocoModel, RestoresBitForBit) {
  MujocoModel walker("test", WithStep(spotter::planar::Walker2dModel(), 0.002));
  double qpos[9] = {0, 1.25, 0.05, 0.1, -0.2, 0.1, -0.3, 0.1, 0}, qvel[9] = {};
  walker.SetState(qpos, qvel);
  double force[9] = {0, 0, 0, 30, -50, 10, 20, 40, -10};
  for (int i = 0; i < 300; ++i) walker.Step(force);
  std::string blob;
  {
    spotter::StateWriter w(blob, "test");
    walker.Write(w);
  }
  auto run = [&] {
    for (int i = 0; i < 200; ++i) walker.Step(force);
    std::vector<double> q(9), v(9);
    walker.GetState(q.data(), v.data());
    q.insert(q.end(), v.begin(), v.end());
    return q;
  };
  const std::vector<double> first = run();
  spotter::StateReader r(blob, "test", "test");
  const std::vector<double> saved = walker.Read(r);
  r.Finish();
  walker.Restore(saved);
  EXPECT_EQ(run(), first);
}

// A force no physics can hold makes MuJoCo flag a bad acceleration: an Error naming the env.
TEST(MujocoModel, ADivergenceIsAnError) {
  MujocoModel cart("env 'x'", WithStep(spotter::planar::InvertedDoublePendulumModel(), 0.01));
  const double q[3] = {}, v[3] = {};
  cart.SetState(q, v);
  const double force[3] = {1e300, 0, 0};
  try {
    for (int i = 0; i < 10; ++i) cart.Step(force);
    FAIL() << "no error";
  } catch (const spotter::Error& e) {
    EXPECT_NE(std::string(e.what()).find("env 'x': MuJoCo's simulation diverged"),
              std::string::npos)
        << e.what();
  }
}

// The generator is deterministic and prints exact numbers.
TEST(Mjcf, IsTheSameTextForTheSameSpec) {
  const ModelSpec m = WithStep(spotter::planar::HopperModel(), 0.002);
  EXPECT_EQ(spotter::mujoco_support::Mjcf(m), spotter::mujoco_support::Mjcf(m));
  EXPECT_NE(spotter::mujoco_support::Mjcf(m).find("ref=\"1.25\""), std::string::npos);
}

}  // namespace

namespace {

// The scale MuJoCo's limit softness refers to (dof_invweight0) is the diagonal of the inverse
// mass matrix at qpos0, which planar::InverseWeights computes from the table for the ODE port.
TEST(MujocoModel, InverseWeightsAreMujocosDofInvweight0) {
  for (const ModelSpec& spec :
       {spotter::planar::HopperModel(), spotter::planar::Walker2dModel(),
        spotter::planar::InvertedPendulumModel(), spotter::planar::InvertedDoublePendulumModel()}) {
    MujocoModel model("test", WithStep(spec, 0.002));
    const std::vector<double> weights = spotter::planar::InverseWeights(spec);
    ASSERT_EQ(static_cast<int>(weights.size()), model.model()->nv) << spec.name;
    for (int k = 0; k < model.model()->nv; ++k) {
      EXPECT_NEAR(weights[k] / model.model()->dof_invweight0[k], 1.0, 1e-6) << spec.name << k;
    }
  }
}

// The scale of MuJoCo's contact softness (body_invweight0) likewise, per link.
TEST(MujocoModel, BodyInverseWeightsAreMujocosBodyInvweight0) {
  for (const ModelSpec& spec :
       {spotter::planar::HopperModel(), spotter::planar::Walker2dModel(),
        spotter::planar::InvertedPendulumModel(), spotter::planar::InvertedDoublePendulumModel()}) {
    MujocoModel model("test", WithStep(spec, 0.002));
    const std::vector<double> weights = spotter::planar::BodyInverseWeights(spec);
    ASSERT_EQ(weights.size(), spec.links.size()) << spec.name;
    for (std::size_t i = 0; i < spec.links.size(); ++i) {
      const int body = mj_name2id(model.model(), mjOBJ_BODY, spec.links[i].name.c_str());
      ASSERT_GE(body, 1) << spec.name << " " << spec.links[i].name;
      EXPECT_NEAR(weights[i] / model.model()->body_invweight0[2 * body], 1.0, 1e-6)
          << spec.name << " " << spec.links[i].name;
    }
  }
}

}  // namespace

// Physics checks of the planar-model helper on real ODE: the armature motor is MuJoCo's
// reflected inertia, forward kinematics agrees with the joints, and contacts have Coulomb
// friction (mu times the normal force, not a force limit in newtons).
#include "planar_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using spotter::ode_support::PlanarModel;
using spotter::planar::LinkSpec;
using spotter::planar::ModelSpec;
using spotter::planar::RootType;

// A pole on a cart so heavy that it stands still: the pole turns about a fixed pivot.
ModelSpec Pivot(double armature) {
  ModelSpec m;
  m.root = RootType::kSliderX;
  m.gravity = {0, 0};
  m.h = 0.002;
  LinkSpec cart;
  cart.name = "cart";
  cart.from = {-0.1, 0};
  cart.to = {0.1, 0};
  cart.radius = 0.1;
  cart.density = 1e12;
  LinkSpec pole;
  pole.name = "pole";
  pole.from = {0, 0};
  pole.to = {0, 0.6};
  pole.radius = 0.045;
  pole.parent = 0;
  pole.armature = armature;
  m.links = {cart, pole};
  return m;
}

// MuJoCo adds the armature to the joint's diagonal of the mass matrix: a torque tau accelerates
// the joint by tau / (I + armature). The pole (docs/envs.md section 5: m = 4.19873858 kg,
// I = 0.15497067 about its centre) has I = 0.15497067 + m 0.3^2 about the pivot.
TEST(PlanarModel, ArmatureIsReflectedInertiaOnTheJoint) {
  const double inertia = 0.15497067 + 4.19873858 * 0.09;
  for (double armature : {0.0, 0.01, 1.0}) {
    PlanarModel model("test", Pivot(armature));
    const double q[2] = {0, 0}, v[2] = {0, 0};
    model.SetState(q, v);
    const double force[2] = {0, 2.0};
    for (int i = 0; i < 10; ++i) model.Step(force);
    double qpos[2], qvel[2];
    model.GetState(qpos, qvel);
    const double expected = 2.0 * 10 * 0.002 / (inertia + armature);
    EXPECT_NEAR(qvel[1] / expected, 1.0, 1e-6) << armature;
  }
}

TEST(PlanarModel, ForwardKinematicsPlacesLinksOnTheirJoints) {
  ModelSpec m = Pivot(0);
  m.gravity = {0, -9.81};
  LinkSpec pole2 = m.links[1];
  pole2.name = "pole2";
  pole2.from = {0, 0.6};
  pole2.to = {0, 1.2};
  pole2.parent = 1;
  pole2.anchor = {0, 0.6};
  pole2.axis = -1;
  m.links.push_back(pole2);
  PlanarModel model("test", m);
  const double q[3] = {0.3, 0.4, -0.7}, v[3] = {0.5, -1, 2};
  model.SetState(q, v);
  double qpos[3], qvel[3];
  model.GetState(qpos, qvel);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(qpos[i], q[i], 1e-12);
    EXPECT_NEAR(qvel[i], v[i], 1e-12);
  }
  // The upper pole's free end: up pole 1 (0.4 about +y) then pole 2 (0.7 more about +y, since
  // its axis is -y and its angle -0.7).
  const auto tip = model.LinkPoint(2, {0, 1.2});
  EXPECT_NEAR(tip.x, 0.3 + 0.6 * std::sin(0.4) + 0.6 * std::sin(1.1), 1e-12);
  EXPECT_NEAR(tip.z, 0.6 * std::cos(0.4) + 0.6 * std::cos(1.1), 1e-12);
}

// The friction check of docs/envs.md section 8 on a foot-sized capsule (hopper's foot: 5.32 kg,
// mu = max(2, 1)) lying on the floor: below mu m g = 104 N it holds up to MuJoCo's creep (its
// friction is soft: a steady push slides the foot slowly, the faster the harder the push), above
// it it slides.
TEST(PlanarModel, ContactsHaveCoulombFriction) {
  ModelSpec m;
  m.root = RootType::kPlanar;
  m.root_z_ref = 0.06;
  m.h = 0.002;
  LinkSpec foot;
  foot.name = "foot";
  foot.from = {-0.13, 0.06};
  foot.to = {0.26, 0.06};
  foot.radius = 0.06;
  foot.collides = true;
  foot.friction = 2.0;
  m.links = {foot};
  m.contacts.floor = true;
  m.contacts.floor_friction = 1.0;
  double pushed[3];
  const double forces[3] = {5, 60, 150};
  for (int k = 0; k < 3; ++k) {
    PlanarModel model("test", m);
    const double q[3] = {0, 0.06, 0}, v[3] = {0, 0, 0}, none[3] = {0, 0, 0};
    model.SetState(q, v);
    for (int i = 0; i < 100; ++i) model.Step(none);
    EXPECT_EQ(model.last_contacts(), 2);
    double qpos[3], qvel[3];
    model.GetState(qpos, qvel);
    const double sink = 0.06 - qpos[1];
    EXPECT_GT(sink, 0.5e-3);  // MuJoCo's default impedance: 0.75 mm under 52 N
    EXPECT_LT(sink, 1.0e-3);
    const double x0 = qpos[0];
    for (int i = 0; i < 250; ++i) {
      dBodyAddForce(model.body(0), forces[k], 0, 0);
      model.Step(none);
    }
    model.GetState(qpos, qvel);
    pushed[k] = qpos[0] - x0;
  }
  EXPECT_GT(pushed[0], 0);          // measured: 0.44 mm under 5 N, 7.3 mm under 60 N in 0.5 s
  EXPECT_GT(pushed[1], pushed[0]);  // creep grows with the push
  EXPECT_LT(pushed[1], 1e-2);
  EXPECT_GT(pushed[2], 0.5);  // (150 - 104) / 5.32 m/s^2 for 0.5 s: about 1.1 m
}

}  // namespace

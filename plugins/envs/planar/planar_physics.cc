#include "planar_physics.h"

#include <Eigen/Dense>
#include <cmath>
#include <utility>

#include "spotter/error.h"

namespace spotter::planar {

LinkSpec LegLink(const char* name, Vec2 from, Vec2 to, double radius, int parent, Vec2 anchor,
                 double lower, double upper, double friction, double damping, double armature) {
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

std::string JointName(const LinkSpec& link) {
  return link.joint.empty() ? link.name + "_joint" : link.joint;
}

namespace {

/// The model at qpos0: each link centre's velocity (x, z) and rate as rows of a Jacobian in
/// qdot, and the joint-space mass matrix (armature included).
struct Qpos0Inertia {
  std::vector<Eigen::MatrixXd> jac;  // 3 x n per link
  Eigen::MatrixXd inverse_mass;      // n x n
};

Qpos0Inertia InertiaAtQpos0(const ModelSpec& spec) {
  // The Jacobians are built outward from the root; M = sum_i J_i^T diag(m_i, m_i, I_i) J_i plus
  // the armature.
  const auto& links = spec.links;
  const int root = spec.root == RootType::kSliderX ? 1 : 3;
  const int n = root + static_cast<int>(links.size()) - 1;
  std::vector<Eigen::MatrixXd> jac(links.size(), Eigen::MatrixXd::Zero(3, n));
  jac[0](0, 0) = 1;
  if (root == 3) {
    jac[0](1, 1) = 1;
    jac[0](2, 2) = 1;
  }
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const LinkSpec& l = links[i];
    const Vec2 c = Centre(l);
    if (i > 0) {
      // The parent's motion carried to this centre, plus this hinge's turn about its anchor.
      const Eigen::MatrixXd& p = jac[l.parent];
      const Vec2 d = Sub(c, Centre(links[l.parent]));
      jac[i].row(0) = p.row(0) + d.z * p.row(2);
      jac[i].row(1) = p.row(1) - d.x * p.row(2);
      jac[i].row(2) = p.row(2);
      const int k = root + static_cast<int>(i) - 1;
      const Vec2 a = Sub(c, l.anchor);
      jac[i](0, k) += l.axis * a.z;
      jac[i](1, k) -= l.axis * a.x;
      jac[i](2, k) += l.axis;
      mass(k, k) += l.armature;
    }
    const double length = std::hypot(l.to.x - l.from.x, l.to.z - l.from.z);
    const double r = l.radius, rho = l.density;
    const double cylinder = rho * M_PI * r * r * length, caps = rho * 4.0 / 3.0 * M_PI * r * r * r;
    const double transverse = cylinder * (r * r / 4 + length * length / 12) +
                              caps * (2 * r * r / 5 + length * length / 4 + 3 * length * r / 8);
    const Eigen::Vector3d inertia(cylinder + caps, cylinder + caps, transverse);
    mass += jac[i].transpose() * inertia.asDiagonal() * jac[i];
  }
  return {std::move(jac), mass.inverse()};
}

}  // namespace

double Softness::Impedance(double r) const {
  if (dmin == dmax || width <= 0) return (dmin + dmax) / 2;
  const double x = std::abs(r) / width;
  if (x >= 1) return dmax;
  double y = x;
  if (power != 1) {
    y = x <= midpoint ? std::pow(x, power) / std::pow(midpoint, power - 1)
                      : 1 - std::pow(1 - x, power) / std::pow(1 - midpoint, power - 1);
  }
  return dmin + y * (dmax - dmin);
}

std::vector<double> InverseWeights(const ModelSpec& spec) {
  const Eigen::VectorXd diagonal = InertiaAtQpos0(spec).inverse_mass.diagonal();
  return std::vector<double>(diagonal.data(), diagonal.data() + diagonal.size());
}

std::vector<double> BodyInverseWeights(const ModelSpec& spec) {
  // MuJoCo averages the diagonal of J M^-1 J^T over the three world axes; the planar models
  // never move along y, so that row adds 0 to the sum and still counts in the mean.
  const Qpos0Inertia q = InertiaAtQpos0(spec);
  std::vector<double> out;
  for (const Eigen::MatrixXd& j : q.jac) {
    const Eigen::Matrix3d a = j * q.inverse_mass * j.transpose();
    out.push_back((a(0, 0) + a(1, 1)) / 3);
  }
  return out;
}

Vec2 Rotate(double pitch, Vec2 v) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  return {v.x * c + v.z * s, -v.x * s + v.z * c};
}

PlanarPhysics::PlanarPhysics(std::string who, const ModelSpec& spec)
    : who_(std::move(who)), spec_(spec) {
  // A root first, parents before children, real capsules, limits an engine can hold.
  const auto& links = spec_.links;
  SPOTTER_THROW_UNLESS(!links.empty() && links[0].parent == -1, Error,
                       who_ + ": a model needs a root link first (parent -1)");
  SPOTTER_THROW_UNLESS(spec_.h > 0, Error, who_ + ": the simulation step must be positive");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const LinkSpec& l = links[i];
    const double length = std::hypot(l.to.x - l.from.x, l.to.z - l.from.z);
    SPOTTER_THROW_UNLESS(
        l.radius > 0 && length > 0 && l.density > 0, Error,
        who_ + ": link '" + l.name + "' needs a positive radius, length and density");
    if (i == 0) continue;
    SPOTTER_THROW_UNLESS(l.parent >= 0 && l.parent < static_cast<int>(i), Error,
                         who_ + ": link '" + l.name + "' must name an earlier link as parent");
    SPOTTER_THROW_UNLESS(l.axis == 1 || l.axis == -1, Error,
                         who_ + ": link '" + l.name + "' needs axis +1 or -1");
    SPOTTER_THROW_UNLESS(l.lower <= l.upper && (std::isinf(l.lower) || l.lower >= -M_PI) &&
                             (std::isinf(l.upper) || l.upper <= M_PI),
                         Error, who_ + ": link '" + l.name + "' has a limit outside [-pi, pi]");
    SPOTTER_THROW_UNLESS(l.damping >= 0 && l.armature >= 0, Error,
                         who_ + ": link '" + l.name + "' needs non-negative damping and armature");
  }
  root_dofs_ = spec_.root == RootType::kSliderX ? 1 : 3;
  nq_ = root_dofs_ + static_cast<int>(links.size()) - 1;
}

Vec2 PlanarPhysics::LinkPoint(int i, Vec2 point) const {
  double x = 0, z = 0, pitch = 0;
  LinkPose(i, x, z, pitch);
  return Add({x, z}, Rotate(pitch, Sub(point, Centre(spec_.links[i]))));
}

}  // namespace spotter::planar

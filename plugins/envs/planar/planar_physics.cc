#include "planar_physics.h"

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

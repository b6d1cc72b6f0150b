#include "mjcf.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace spotter::mujoco_support {
namespace {

using planar::ContactSpec;
using planar::LimitSoftness;
using planar::LinkSpec;
using planar::ModelSpec;
using planar::Vec2;

/// A number as MJCF wants it: 17 significant digits, so the double is read back exactly.
std::string N(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

/// An x-z point as an MJCF vector "x 0 z".
std::string P(Vec2 v) { return N(v.x) + " 0 " + N(v.z); }

std::string Solref(const planar::Softness& s) { return N(s.timeconst) + " 1"; }
std::string Solimp(const planar::Softness& s) {
  return N(s.dmin) + " " + N(s.dmax) + " " + N(s.width) + " " + N(s.midpoint) + " " + N(s.power);
}

/// A joint's limit attributes: the range and MuJoCo's soft-constraint parameters, or none.
std::string Limit(double lower, double upper, const LimitSoftness& soft) {
  if (std::isinf(lower) && std::isinf(upper)) return " limited=\"false\"";
  return " limited=\"true\" range=\"" + N(lower) + " " + N(upper) + "\" solreflimit=\"" +
         Solref(soft) + "\" solimplimit=\"" + Solimp(soft) + "\"";
}

/// A contact-capable geom's attributes: who it touches, friction, margin and softness.
std::string Contact(bool collides, bool floor, int condim, double friction, const ContactSpec& c) {
  if (!collides) return " contype=\"0\" conaffinity=\"0\"";
  // Links always touch the floor (contype 1 meets the floor's conaffinity 1); they touch each
  // other only when their conaffinity is 1 too (MuJoCo never pairs a parent with its child).
  const bool affinity = floor || c.self_collision;
  return " contype=\"1\" conaffinity=\"" + std::string(affinity ? "1" : "0") + "\" condim=\"" +
         std::to_string(condim) + "\" friction=\"" + N(friction) + " 0.005 0.0001\" margin=\"" +
         N(c.margin) + "\" solref=\"" + Solref(c.softness) + "\" solimp=\"" + Solimp(c.softness) +
         "\"";
}

/// The root's joints: the slider along x, or rootx, rootz (ref: qpos[1] at qpos0) and rooty.
void RootJoints(const ModelSpec& spec, std::ostringstream& out) {
  if (spec.root == planar::RootType::kSliderX) {
    out << "<joint name=\"slider\" type=\"slide\" axis=\"1 0 0\" damping=\""
        << N(spec.slider_damping) << "\""
        << Limit(spec.slider_lower, spec.slider_upper, spec.limits) << "/>\n";
    return;
  }
  out << "<joint name=\"rootx\" type=\"slide\" axis=\"1 0 0\" limited=\"false\"/>\n"
      << "<joint name=\"rootz\" type=\"slide\" axis=\"0 0 1\" limited=\"false\" ref=\""
      << N(spec.root_z_ref) << "\"/>\n"
      << "<joint name=\"rooty\" type=\"hinge\" axis=\"0 1 0\" limited=\"false\"/>\n";
}

/// Link i and, nested in it, its children. A body's frame sits at its hinge anchor (the root's
/// at its capsule centre), unrotated at qpos0, so every position is the world one minus the
/// frame's origin.
void Body(const ModelSpec& spec, int i, std::ostringstream& out) {
  const LinkSpec& l = spec.links[i];
  const Vec2 origin = i == 0 ? planar::Centre(l) : l.anchor;
  const Vec2 parent_origin = i == 0          ? Vec2{0, 0}
                             : l.parent == 0 ? planar::Centre(spec.links[0])
                                             : spec.links[l.parent].anchor;
  out << "<body name=\"" << l.name << "\" pos=\"" << P(planar::Sub(origin, parent_origin))
      << "\">\n";
  if (i == 0) {
    RootJoints(spec, out);
  } else {
    out << "<joint name=\"" << planar::JointName(l) << "\" type=\"hinge\" axis=\"0 " << l.axis
        << " 0\" damping=\"" << N(l.damping) << "\" armature=\"" << N(l.armature) << "\""
        << Limit(l.lower, l.upper, spec.limits) << "/>\n";
  }
  out << "<geom name=\"" << l.name << "_geom\" type=\"capsule\" size=\"" << N(l.radius)
      << "\" density=\"" << N(l.density) << "\" fromto=\"" << P(planar::Sub(l.from, origin)) << " "
      << P(planar::Sub(l.to, origin)) << "\""
      << Contact(l.collides, false, spec.contacts.link_condim, l.friction, spec.contacts) << "/>\n";
  for (std::size_t j = 1; j < spec.links.size(); ++j) {
    if (spec.links[j].parent == i) Body(spec, static_cast<int>(j), out);
  }
  out << "</body>\n";
}

}  // namespace

std::string Mjcf(const ModelSpec& spec) {
  // MuJoCo's defaults stand for the rest: Newton solver, pyramidal cone, 100 iterations,
  // tolerance 1e-8, inertia from the geoms.
  std::ostringstream out;
  out << "<mujoco model=\"" << spec.name << "\">\n"
      << "<compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
      << "<option timestep=\"" << N(spec.h) << "\" integrator=\""
      << (spec.mujoco.rk4 ? "RK4" : "Euler") << "\" gravity=\"" << P(spec.gravity) << "\"/>\n"
      << "<worldbody>\n";
  if (spec.contacts.floor) {
    out << "<geom name=\"floor\" type=\"plane\" size=\"0 0 1\""
        << Contact(true, true, 3, spec.contacts.floor_friction, spec.contacts) << "/>\n";
  }
  Body(spec, 0, out);
  out << "</worldbody>\n</mujoco>\n";
  return out.str();
}

}  // namespace spotter::mujoco_support

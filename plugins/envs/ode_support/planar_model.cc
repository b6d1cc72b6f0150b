#include "planar_model.h"

#include <algorithm>
#include <cmath>

#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter::ode_support {
namespace {

using planar::Add;
using planar::LimitSoftness;
using planar::LinkSpec;
using planar::RootType;
using planar::Rotate;
using planar::Sub;

/// omega (about +y) x d, for d in the x-z plane.
Vec2 Cross(double omega, Vec2 d) { return {omega * d.z, -omega * d.x}; }

/// The pitch about MuJoCo's +y of an ODE body turned about ODE's z only.
double BodyPitch(dBodyID body) {
  const dReal* r = dBodyGetRotation(body);
  return -std::atan2(r[4], r[0]);
}

/// The ODE stop parameters that reproduce MuJoCo's limit impedance d (see LimitSoftness).
void SetSoftStop(dJointID joint, bool slider, double h, const LimitSoftness& soft, double d,
                 double inertia) {
  const double erp = h * h * soft.Stiffness() * d;
  const double cfm = h * (1 - d) / (d * inertia);
  if (slider) {
    dJointSetSliderParam(joint, dParamStopERP, erp);
    dJointSetSliderParam(joint, dParamStopCFM, cfm);
    dJointSetSliderParam(joint, dParamBounce, 0);
  } else {
    dJointSetHingeParam(joint, dParamStopERP, erp);
    dJointSetHingeParam(joint, dParamStopCFM, cfm);
    dJointSetHingeParam(joint, dParamBounce, 0);
  }
}

}  // namespace

PlanarModel::PlanarModel(std::string who, const ModelSpec& spec)
    : PlanarPhysics(std::move(who), spec) {
  const auto& links = spec_.links;
  InitOde(who_);

  world_ = dWorldCreate();
  dWorldSetGravity(world_, spec_.gravity.x, spec_.gravity.z, 0);
  contact_group_ = dJointGroupCreate(0);

  // The stops' softness is scaled as MuJoCo scales a limit's: by the joint's inverse weight at
  // qpos0 (the diagonal of the inverse mass matrix, armature included).
  const std::vector<double> weights = planar::InverseWeights(spec_);
  // Bodies at qpos0, identity orientation, centre of mass at the capsule centre. The capsule's
  // mass is built along the body's z and turned onto the link's direction in the plane.
  for (std::size_t i = 0; i < links.size(); ++i) {
    const LinkSpec& l = links[i];
    Link link;
    const double dx = l.to.x - l.from.x, dz = l.to.z - l.from.z;
    const double length = std::hypot(dx, dz);
    link.centre0 = {(l.from.x + l.to.x) / 2, (l.from.z + l.to.z) / 2};
    dMatrix3 r;
    dRFromZAxis(r, dx, dz, 0);
    dMass m;
    dMassSetCapsule(&m, l.density, 3, l.radius, length);
    dMassRotate(&m, r);
    link.body = dBodyCreate(world_);
    dBodySetMass(link.body, &m);
    dBodySetPosition(link.body, link.centre0.x, link.centre0.z, 0);
    if (l.collides) {
      link.geom = dCreateCapsule(nullptr, l.radius, length);
      dGeomSetBody(link.geom, link.body);
      dGeomSetOffsetRotation(link.geom, r);
    }
    links_.push_back(link);
  }

  // The root joint.
  if (spec_.root == RootType::kSliderX) {
    root_joint_ = dJointCreateSlider(world_, nullptr);
    dJointAttach(root_joint_, links_[0].body, nullptr);
    dJointSetSliderAxis(root_joint_, 1, 0, 0);
    if (std::isfinite(spec_.slider_lower))
      dJointSetSliderParam(root_joint_, dParamLoStop, spec_.slider_lower);
    if (std::isfinite(spec_.slider_upper))
      dJointSetSliderParam(root_joint_, dParamHiStop, spec_.slider_upper);
    slider_inertia_ = 1 / weights[0];
    SetSoftStop(root_joint_, true, spec_.h, spec_.limits, spec_.limits.dmin, slider_inertia_);
    dJointSetFeedback(root_joint_, &slider_feedback_);
  } else {
    root_joint_ = dJointCreatePlane2D(world_, nullptr);
    dJointAttach(root_joint_, links_[0].body, nullptr);
  }

  // The hinges, child as body1, axis MuJoCo (0, s, 0) = ODE (0, 0, -s).
  for (std::size_t i = 1; i < links.size(); ++i) {
    const LinkSpec& l = links[i];
    Link& link = links_[i];
    const dBodyID parent = links_[l.parent].body;
    link.hinge = dJointCreateHinge(world_, nullptr);
    dJointAttach(link.hinge, link.body, parent);
    dJointSetHingeAnchor(link.hinge, l.anchor.x, l.anchor.z, 0);
    dJointSetHingeAxis(link.hinge, 0, 0, -l.axis);
    link.stop_inertia = 1 / weights[root_dofs() + i - 1];
    if (l.armature > 0) {
      link.motor = dJointCreateAMotor(world_, nullptr);
      dJointAttach(link.motor, link.body, parent);
      dJointSetAMotorMode(link.motor, dAMotorUser);
      dJointSetAMotorNumAxes(link.motor, 1);
      dJointSetAMotorAxis(link.motor, 0, 1, 0, 0, -l.axis);
      dJointSetAMotorParam(link.motor, dParamFMax, dInfinity);
      dJointSetAMotorParam(link.motor, dParamCFM, spec_.h / l.armature);
    }
  }

  // The contact pairs: every colliding link with the floor, and non-adjacent colliding links
  // with each other when the model allows it; friction is the max of the two geoms.
  // A pair's softness scale is the sum of its links' translational inverse weights at qpos0
  // (the floor's is 0), as MuJoCo's.
  const planar::ContactSpec& c = spec_.contacts;
  const std::vector<double> body_weights = planar::BodyInverseWeights(spec_);
  if (c.floor) {
    // MuJoCo's margin holds the bodies that much higher above the floor.
    floor_ = dCreatePlane(nullptr, 0, 1, 0, c.margin);
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (links[i].collides)
        pairs_.push_back({links_[i].geom, floor_, std::max(links[i].friction, c.floor_friction),
                          body_weights[i]});
    }
  }
  if (c.self_collision) {
    for (std::size_t i = 0; i < links.size(); ++i) {
      for (std::size_t j = i + 1; j < links.size(); ++j) {
        if (!links[i].collides || !links[j].collides) continue;
        if (links[j].parent == static_cast<int>(i) || links[i].parent == static_cast<int>(j))
          continue;
        // Two links touch with the links' condim: 1 is frictionless (the hopper's).
        const double mu = c.link_condim == 1 ? 0.0 : std::max(links[i].friction, links[j].friction);
        pairs_.push_back({links_[i].geom, links_[j].geom, mu, body_weights[i] + body_weights[j]});
      }
    }
  }
}

PlanarModel::~PlanarModel() {
  for (const Link& link : links_) {
    if (link.geom != nullptr) dGeomDestroy(link.geom);
  }
  if (floor_ != nullptr) dGeomDestroy(floor_);
  if (contact_group_ != nullptr) dJointGroupDestroy(contact_group_);
  // Destroys the bodies and joints with it.
  if (world_ != nullptr) dWorldDestroy(world_);
}

void PlanarModel::GetState(double* qpos, double* qvel) const {
  const dBodyID root = links_[0].body;
  const dReal* p = dBodyGetPosition(root);
  const dReal* v = dBodyGetLinearVel(root);
  const Vec2 c0 = links_[0].centre0;
  qpos[0] = p[0] - c0.x;
  qvel[0] = v[0];
  if (spec_.root == RootType::kPlanar) {
    qpos[1] = p[1] - c0.z + spec_.root_z_ref;
    qvel[1] = v[1];
    qpos[2] = BodyPitch(root);
    qvel[2] = -dBodyGetAngularVel(root)[2];
  }
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const int k = root_dofs() + static_cast<int>(i) - 1;
    qpos[k] = dJointGetHingeAngle(links_[i].hinge);
    qvel[k] = dJointGetHingeAngleRate(links_[i].hinge);
  }
}

void PlanarModel::SetState(const double* qpos, const double* qvel) {
  // Forward kinematics in MuJoCo's x-z plane: each link's centre, pitch, velocity and rate.
  const std::size_t n = links_.size();
  std::vector<Vec2> centre(n), velocity(n);
  std::vector<double> pitch(n), rate(n);
  const Vec2 c0 = links_[0].centre0;
  if (spec_.root == RootType::kSliderX) {
    centre[0] = {c0.x + qpos[0], c0.z};
    velocity[0] = {qvel[0], 0};
    pitch[0] = 0;
    rate[0] = 0;
  } else {
    centre[0] = {c0.x + qpos[0], c0.z + qpos[1] - spec_.root_z_ref};
    velocity[0] = {qvel[0], qvel[1]};
    pitch[0] = qpos[2];
    rate[0] = qvel[2];
  }
  for (std::size_t i = 1; i < n; ++i) {
    const LinkSpec& l = spec_.links[i];
    const int p = l.parent;
    const int k = root_dofs() + static_cast<int>(i) - 1;
    pitch[i] = pitch[p] + l.axis * qpos[k];
    rate[i] = rate[p] + l.axis * qvel[k];
    const Vec2 anchor = Add(centre[p], Rotate(pitch[p], Sub(l.anchor, links_[p].centre0)));
    const Vec2 anchor_velocity = Add(velocity[p], Cross(rate[p], Sub(anchor, centre[p])));
    centre[i] = Add(anchor, Rotate(pitch[i], Sub(links_[i].centre0, l.anchor)));
    velocity[i] = Add(anchor_velocity, Cross(rate[i], Sub(centre[i], anchor)));
  }
  // Into ODE's frame: (x, z) -> (x, z, 0), a pitch phi -> a turn by -phi about z.
  for (std::size_t i = 0; i < n; ++i) {
    const dBodyID b = links_[i].body;
    dBodySetPosition(b, centre[i].x, centre[i].z, 0);
    const dQuaternion q = {std::cos(-pitch[i] / 2), 0, 0, std::sin(-pitch[i] / 2)};
    dBodySetQuaternion(b, q);
    dBodySetLinearVel(b, velocity[i].x, velocity[i].z, 0);
    dBodySetAngularVel(b, 0, 0, -rate[i]);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
  }
}

void PlanarModel::Step(const double* force) {
  // Actuation and damping, explicit for this step.
  if (spec_.root == RootType::kSliderX) {
    const dBodyID root = links_[0].body;
    const double x = dJointGetSliderPosition(root_joint_);
    const double v = dBodyGetLinearVel(root)[0];
    const double f =
        force[0] - spec_.slider_damping * v +
        SoftStop(root_joint_, true, x, v, spec_.slider_lower, spec_.slider_upper, slider_inertia_);
    if (f != 0) dBodyAddForce(root, f, 0, 0);
  }
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const Link& link = links_[i];
    const double qdot = dJointGetHingeAngleRate(link.hinge);
    const LinkSpec& l = spec_.links[i];
    const double torque = force[root_dofs() + i - 1] - l.damping * qdot;
    if (torque != 0) dJointAddHingeTorque(link.hinge, torque);
    AddStopRow(link, l, dJointGetHingeAngle(link.hinge), qdot);
    // The armature motor holds the current joint speed against a compliance of h / armature.
    if (link.motor != nullptr) dJointSetAMotorParam(link.motor, dParamVel, qdot);
  }

  // Contacts of this step.
  last_contacts_ = 0;
  constexpr int kMaxPoints = 4;
  dContactGeom points[kMaxPoints];
  for (const Pair& pair : pairs_) {
    const int count = dCollide(pair.a, pair.b, kMaxPoints, points, sizeof(dContactGeom));
    for (int k = 0; k < count; ++k) {
      AddContactRows(pair, points[k]);
      ++last_contacts_;
    }
  }
  bool stop_engaged = false;
  if (spec_.root == RootType::kSliderX) {
    const double x = dJointGetSliderPosition(root_joint_);
    stop_engaged = x <= spec_.slider_lower || x >= spec_.slider_upper;
  }
  dWorldStep(world_, spec_.h);
  dJointGroupEmpty(contact_group_);
  slider_limit_force_ = stop_engaged ? slider_feedback_.f1[0] : 0.0;
}

void PlanarModel::AddStopRow(const Link& link, const LinkSpec& l, double q, double qdot) {
  // A violated limit as one frictionless contact row between child and parent at a point 1 m
  // from the anchor along x, normal along ODE's y: the hinge holds the anchor, so the row's
  // separation rate is the limit's (q - lower or upper - q) and its force a pure torque (see the
  // header).
  const double side = q <= l.lower ? 1 : (q >= l.upper ? -1 : 0);
  if (side == 0) return;
  const double violation = side > 0 ? l.lower - q : q - l.upper;
  const LimitSoftness& soft = spec_.limits;
  const double h = spec_.h, d = soft.Impedance(violation);
  dVector3 anchor;
  dJointGetHingeAnchor(link.hinge, anchor);
  dContact row{};
  row.geom.pos[0] = anchor[0] + 1;
  row.geom.pos[1] = anchor[1];
  row.geom.pos[2] = anchor[2];
  row.geom.normal[1] = -l.axis * side;
  row.geom.depth = violation;
  row.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMotionN;
  row.surface.mu = 0;
  row.surface.soft_erp = h * h * soft.Stiffness() * d;
  row.surface.soft_cfm = h * (1 - d) / (d * link.stop_inertia);
  row.surface.motionN = side * qdot * (1 - soft.Damping() * h);
  const dJointID j = dJointCreateContact(world_, contact_group_, &row);
  dJointAttach(j, link.body, links_[l.parent].body);
}

void PlanarModel::AddContactRows(const Pair& pair, const dContactGeom& point) {
  // See the header for the algebra: MuJoCo's pyramid edges as frictionless ODE rows, each with
  // MuJoCo's regularizer and reference acceleration.
  const planar::Softness& soft = spec_.contacts.softness;
  const double h = spec_.h, mu = pair.mu;
  const double imp = soft.Impedance(point.depth);
  const double scale = pair.weight * (1 - imp) / imp;
  // Relative velocity of the two bodies at the point (body 2 may be the static floor).
  dVector3 v1 = {0, 0, 0}, v2 = {0, 0, 0};
  const dBodyID b1 = dGeomGetBody(point.g1), b2 = dGeomGetBody(point.g2);
  if (b1 != nullptr) dBodyGetPointVel(b1, point.pos[0], point.pos[1], point.pos[2], v1);
  if (b2 != nullptr) dBodyGetPointVel(b2, point.pos[0], point.pos[1], point.pos[2], v2);
  const double v[3] = {v1[0] - v2[0], v1[1] - v2[1], v1[2] - v2[2]};
  // One row along the unit direction u with regularizer r, its spring divided by spring_scale.
  auto row = [&](const double u[3], double r, double spring_scale) {
    dContact c{};
    c.geom = point;
    for (int k = 0; k < 3; ++k) c.geom.normal[k] = u[k];
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMotionN;
    c.surface.mu = 0;
    c.surface.soft_erp = h * h * soft.Stiffness() * imp / spring_scale;
    c.surface.soft_cfm = h * r;
    c.surface.motionN = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) * (1 - soft.Damping() * h);
    const dJointID j = dJointCreateContact(world_, contact_group_, &c);
    dJointAttach(j, b1, b2);
  };
  const double n[3] = {point.normal[0], point.normal[1], point.normal[2]};
  if (mu == 0) {
    row(n, scale, 1);
    return;
  }
  // The pyramid's regularizer; the two edges across the plane act along n alone (one row of
  // half the regularizer), the two in it along (n +- mu t) / sqrt(1 + mu^2).
  const double r_edge = 2 * mu * mu * (1 + mu * mu) * scale;
  row(n, r_edge / 2, 1);
  const double len = std::hypot(n[0], n[1]), t[2] = {n[1] / len, -n[0] / len};
  const double norm = std::sqrt(1 + mu * mu);
  for (double side : {1.0, -1.0}) {
    const double u[3] = {(n[0] + side * mu * t[0]) / norm, (n[1] + side * mu * t[1]) / norm,
                         n[2] / norm};
    row(u, r_edge / (norm * norm), norm);
  }
}

double PlanarModel::SoftStop(dJointID joint, bool slider, double q, double v, double lower,
                             double upper, double inertia) const {
  // Engaged as ODE engages a stop (at or past it); see LimitSoftness in the header for the
  // algebra. The impedance follows the violation, the damping acts only while moving further in.
  const double violation = q >= upper ? q - upper : (q <= lower ? lower - q : 0.0);
  const double d = spec_.limits.Impedance(violation);
  SetSoftStop(joint, slider, spec_.h, spec_.limits, d, inertia);
  const bool into = (q <= lower && v < 0) || (q >= upper && v > 0);
  if (!into) return 0;
  return inertia * d / (1 - d) * (1 / spec_.h - spec_.limits.Damping()) * v;
}

void PlanarModel::LinkPose(int i, double& x, double& z, double& pitch) const {
  const dReal* p = dBodyGetPosition(links_[i].body);
  x = p[0];
  z = p[1];
  pitch = BodyPitch(links_[i].body);
}

void PlanarModel::Write(StateWriter& w) const {
  for (const Link& link : links_) WriteBody(w, link.body);
}

std::vector<double> PlanarModel::Read(StateReader& r) const {
  std::vector<double> out;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const BodyState s = ReadBody(r);
    out.insert(out.end(), s.position, s.position + 3);
    out.insert(out.end(), s.quaternion, s.quaternion + 4);
    out.insert(out.end(), s.linear_velocity, s.linear_velocity + 3);
    out.insert(out.end(), s.angular_velocity, s.angular_velocity + 3);
  }
  return out;
}

void PlanarModel::Restore(const std::vector<double>& saved) {
  constexpr std::size_t kPerBody = 13;
  SPOTTER_THROW_UNLESS(saved.size() == kPerBody * links_.size(), Error,
                       who_ + ": the saved state is not one of this model");
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const double* v = saved.data() + kPerBody * i;
    BodyState s{};
    std::copy(v, v + 3, s.position);
    std::copy(v + 3, v + 7, s.quaternion);
    std::copy(v + 7, v + 10, s.linear_velocity);
    std::copy(v + 10, v + 13, s.angular_velocity);
    RestoreBody(links_[i].body, s);
  }
}

std::unique_ptr<planar::PlanarPhysics> MakeOdePhysics(const std::string& who,
                                                      const ModelSpec& spec) {
  return std::make_unique<PlanarModel>(who, spec);
}

}  // namespace spotter::ode_support

// SimRobot's truth accessors: what the simulator knows of the world and of its compiled model,
// for scoring runs and test fixtures only (the skills perceive the world through robot::Robot).
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "domo/sim/sim_robot.hpp"
#include "object_geometry.hpp"
#include "sim_robot_impl.hpp"

namespace domo::sim {

Iso3 SimRobot::bodyPose(const std::string& name) const {
  const detail::World& w = impl_->physics.world();
  return w.bodyPose(w.body(name));
}

Iso3 SimRobot::objectPose(const std::string& object) const {
  const detail::World& w = impl_->physics.world();
  return w.bodyPose(w.objectNamed(object).body);
}

Vec3 SimRobot::objectVelocity(const std::string& object) const {
  const detail::World& w = impl_->physics.world();
  const mjtNum* v = w.d()->qvel + w.objectNamed(object).dof;
  return Vec3(v[0], v[1], v[2]);
}

Vec3 SimRobot::objectFeaturePoint(const std::string& object) const {
  const detail::World& w = impl_->physics.world();
  const detail::ObjectIds& o = w.objectNamed(object);
  return w.bodyPose(o.body) * detail::objectFeaturePoint(o.spec);
}

Iso3 SimRobot::handPose(body::Side side) const noexcept {
  const detail::World& w = impl_->physics.world();
  return w.bodyPose(w.handFrameBody(static_cast<int>(side)));
}

Vec3 SimRobot::graspPoint(body::Side side, double radius) const noexcept {
  const detail::World& w = impl_->physics.world();
  const int s = static_cast<int>(side);
  return w.bodyPose(w.palmBody(s)) * w.graspPointInPalm(s, radius);
}

bool SimRobot::objectInHand(const std::string& object, body::Side side, int min_links) const {
  const detail::World& w = impl_->physics.world();
  const detail::ObjectIds& o = w.objectNamed(object);
  const mjModel* m = w.m();
  const mjData* d = w.d();
  const int s = static_cast<int>(side);
  std::vector<int> bodies;
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    int hg = -1;
    if (m->geom_bodyid[g1] == o.body && w.isHandGeom(s, g2)) hg = g2;
    if (m->geom_bodyid[g2] == o.body && w.isHandGeom(s, g1)) hg = g1;
    if (hg < 0) continue;
    const int b = m->geom_bodyid[hg];
    if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) bodies.push_back(b);
  }
  return static_cast<int>(bodies.size()) >= min_links;
}

std::array<Vec3, 2> SimRobot::fiducialPositions() const {
  const detail::World& w = impl_->physics.world();
  std::array<Vec3, 2> p{};
  for (int i = 0; i < 2; ++i) {
    const int g = w.geom("shelf_fiducial_" + std::to_string(i));
    const mjtNum* x = w.d()->geom_xpos + 3 * g;
    p[static_cast<std::size_t>(i)] = Vec3(x[0], x[1], x[2]);
  }
  return p;
}

Iso3 SimRobot::cameraPose(Eye eye) const noexcept { return impl_->eyes.truePose(static_cast<int>(eye)); }

vision::CameraIntrinsics SimRobot::trueEyeIntrinsics(Eye eye) const noexcept {
  return impl_->eyes.trueIntrinsics(static_cast<int>(eye));
}

const CalibrationDraw& SimRobot::calibration() const noexcept { return impl_->physics.world().calibration(); }

// ---- the compiled model ----

const std::string& SimRobot::mjcf() const noexcept { return impl_->physics.world().xml(); }

SimRobot::ModelJoint SimRobot::modelJoint(const std::string& joint) const {
  const mjModel* m = impl_->physics.world().m();
  const mjData* d = impl_->physics.world().d();
  const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  if (j < 0) throw std::out_of_range("domo::sim: no joint named '" + joint + "'");
  ModelJoint out;
  out.axis_W = Vec3(d->xaxis[3 * j], d->xaxis[3 * j + 1], d->xaxis[3 * j + 2]);
  out.anchor_W = Vec3(d->xanchor[3 * j], d->xanchor[3 * j + 1], d->xanchor[3 * j + 2]);
  out.limited = m->jnt_limited[j] != 0;
  out.lower = m->jnt_range[2 * j];
  out.upper = m->jnt_range[2 * j + 1];
  out.armature = m->dof_armature[m->jnt_dofadr[j]];
  return out;
}

double SimRobot::modelBodyMass(const std::string& body) const {
  const detail::World& w = impl_->physics.world();
  return w.m()->body_mass[w.body(body)];
}

std::size_t SimRobot::mujocoWarnings() noexcept { return detail::mujocoWarningCount(); }

}  // namespace domo::sim

#include "sim_world_script.hpp"

#include <algorithm>
#include <stdexcept>

#include "scene_builder.hpp"

namespace domo::sim::detail {

WorldScript::WorldScript(World& world, const Scenario& s) : world_(world), scenario_(s) {
  shelf_mocap_ = world_.mocapOf(world_.bodyOrMinus1(kShelfBody));
  forces_.reserve(16);
  person_ = std::make_unique<PersonModel>(world_, scenario_, s.seed * 0x2545u + 7u);
}

void WorldScript::moveBodies(double t) noexcept {
  mjModel* m = world_.m();
  mjData* d = world_.d();
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  for (const ExternalForce& f : forces_) world_.addForce(f.body, f.force, f.point);
  updateShelf(t);
}

void WorldScript::updatePerson(double t, double dt,
                               const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept {
  person_->update(t, dt, joints);
}

void WorldScript::updateShelf(double t) noexcept {
  if (shelf_mocap_ < 0) return;
  const auto& moves = scenario_.shelf.moves;
  if (shelf_next_move_ < moves.size() && t >= moves[shelf_next_move_].time) {
    shelf_from_ = shelfPosition();
    shelf_to_ = moves[shelf_next_move_].position;
    shelf_t0_ = t;
    shelf_duration_ = moves[shelf_next_move_].duration;
    ++shelf_next_move_;
  }
  if (shelf_duration_ > 0.0) {
    const double s = std::clamp((t - shelf_t0_) / shelf_duration_, 0.0, 1.0);
    const Vec3 p = shelf_from_ + s * (shelf_to_ - shelf_from_);
    mjtNum* mp = world_.d()->mocap_pos + 3 * shelf_mocap_;
    mp[0] = p.x();
    mp[1] = p.y();
    mp[2] = p.z();
    if (s >= 1.0) shelf_duration_ = 0.0;
  }
}

Vec3 WorldScript::shelfPosition() const noexcept {
  const mjtNum* mp = world_.d()->mocap_pos + 3 * shelf_mocap_;
  return Vec3(mp[0], mp[1], mp[2]);
}

void WorldScript::applyExternalForce(const std::string& body, const Vec3& force_W, const Vec3& point_W) {
  forces_.push_back(ExternalForce{world_.body(body), force_W, point_W});
}

void WorldScript::moveShelf(const Vec3& position, double duration, double now, double dt) {
  if (shelf_mocap_ < 0) throw std::logic_error("domo::sim: the scenario has no shelf");
  shelf_from_ = shelfPosition();
  shelf_to_ = position;
  shelf_t0_ = now;
  shelf_duration_ = std::max(duration, dt);
}

void WorldScript::setObjectPose(const std::string& object, const Iso3& T) {
  const ObjectIds& o = world_.objectNamed(object);
  mjData* d = world_.d();
  writePose(T, d->qpos + o.qpos);
  for (int i = 0; i < 6; ++i) d->qvel[o.dof + i] = 0.0;
  mj_forward(world_.m(), d);
}

void WorldScript::fixObjectToPalm(const std::string& object, body::Side side, bool fixed) {
  const ObjectIds& o = world_.objectNamed(object);
  const int eq = o.palm_fix[static_cast<std::size_t>(side)];
  if (fixed) {
    mj_forward(world_.m(), world_.d());
    world_.activateWeld(eq);
  } else {
    world_.deactivateWeld(eq);
  }
}

}  // namespace domo::sim::detail

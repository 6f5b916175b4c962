#include "person_model.hpp"

#include <algorithm>
#include <cmath>

#include "domo/body/joints.hpp"
#include "object_geometry.hpp"
#include "person_motion.hpp"

namespace domo::sim::detail {

PersonModel::PersonModel(World& world, const Scenario& scenario, std::uint64_t seed)
    : world_(world), spec_(scenario.person), rng_(seed), floor_z_(-scenario.robot.base_height) {
  root_body_ = world_.bodyOrMinus1(kPersonRoot);
  for (int h = 0; h < 2; ++h) {
    hand_body_[static_cast<std::size_t>(h)] = world_.bodyOrMinus1(kPersonHand[h]);
    upper_body_[static_cast<std::size_t>(h)] = world_.bodyOrMinus1(kPersonUpperArm[h]);
    fore_body_[static_cast<std::size_t>(h)] = world_.bodyOrMinus1(kPersonForearm[h]);
  }
  feet_ = Vec3(spec_.position.x(), spec_.position.y(), floor_z_);
  heading_offset_ = spec_.yaw;
  actions_.reserve(spec_.script.size() + 16);
  action_text_.reserve(spec_.script.size() + 16);
  for (int h = 0; h < 2; ++h)
    restPose(h, hand_pos_[static_cast<std::size_t>(h)], hand_quat_[static_cast<std::size_t>(h)]);
  placeBody(0.0);
  for (int h = 0; h < 2; ++h)
    setHandTarget(h, hand_pos_[static_cast<std::size_t>(h)], hand_quat_[static_cast<std::size_t>(h)]);
  updateArms();
  mj_kinematics(world_.m(), world_.d());
  // Objects that start in a hand: put them in the palm and weld them.
  for (std::size_t i = 0; i < world_.objects().size(); ++i) {
    const ObjectIds& o = world_.objects()[i];
    const int h = o.spec.held_by == "person_right" ? 0 : o.spec.held_by == "person_left" ? 1 : -1;
    if (h < 0) continue;
    const Iso3 T_W_P = world_.bodyPose(hand_body_[static_cast<std::size_t>(h)]);
    // The object lies across the palm, 4 cm in front of it (local x), axis along the palm's y.
    Iso3 T_P_O = Iso3::Identity();
    T_P_O.translation() = Vec3(0.02 + 0.5 * o.spec.diameter, 0.0, 0.0);
    T_P_O.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitY()).toRotationMatrix();
    const Iso3 T = T_W_P * T_P_O;
    writePose(T, world_.d()->qpos + o.qpos);
    mj_kinematics(world_.m(), world_.d());
    grip(h, static_cast<int>(i));
  }
  for (const PersonAction& a : spec_.script) enqueue(a);
}

void PersonModel::enqueue(const PersonAction& a) {
  actions_.push_back(a);
  int ti = -1;
  if (a.type == PersonAction::Type::say) {
    texts_.push_back(a.text);
    ti = static_cast<int>(texts_.size()) - 1;
    audio_.emplace_back(synthesise ? synthesise(a.text, synth_ctx) : std::vector<std::int16_t>{});
  }
  action_text_.push_back(ti);
}

void PersonModel::clear() {
  actions_.erase(actions_.begin() + static_cast<std::ptrdiff_t>(std::min(current_, actions_.size())), actions_.end());
  action_text_.resize(actions_.size());
  current_ = actions_.size();
  started_ = false;
  force_body_ = -1;
}

const std::vector<std::int16_t>* PersonModel::audioFor(int text_index) const noexcept {
  if (text_index < 0 || static_cast<std::size_t>(text_index) >= audio_.size()) return nullptr;
  return &audio_[static_cast<std::size_t>(text_index)];
}

std::string PersonModel::currentName() const {
  return idle() ? std::string("idle") : toString(actions_[current_].type);
}

Vec3 PersonModel::headPosition() const noexcept { return feet_ + Vec3(0, 0, spec_.height - 0.12); }

Vec3 PersonModel::shoulder(int h) const noexcept {
  const Vec3 left(-forward_.y(), forward_.x(), 0.0);
  return feet_ + Vec3(0, 0, 0.82 * spec_.height) + (h == 0 ? -0.2 : 0.2) * left;
}

void PersonModel::restPose(int h, Vec3& p, Quat& q) const noexcept {
  const double s = spec_.height / 1.72;
  const Vec3 left(-forward_.y(), forward_.x(), 0.0);
  const Vec3 outward = h == 0 ? -left : left;
  p = shoulder(h) + Vec3(0, 0, -0.6 * s) + 0.06 * forward_ + 0.03 * outward;
  // Fingers down (local z = −z_W), palm facing the thigh (local x = −outward).
  Mat3 R;
  R.col(2) = -Vec3::UnitZ();
  R.col(0) = -outward;
  R.col(1) = R.col(2).cross(R.col(0));
  q = Quat(R);
}

void PersonModel::placeBody(double) noexcept {
  const double base = std::atan2(-feet_.y(), -feet_.x());  // facing the robot's torso
  const double h = base + heading_offset_;
  forward_ = Vec3(std::cos(h), std::sin(h), 0.0);
  setMocap(world_, root_body_, feet_, headingQuat(h));
}

void PersonModel::setHandTarget(int h, const Vec3& p, const Quat& q) noexcept {
  hand_pos_[static_cast<std::size_t>(h)] = p;
  hand_quat_[static_cast<std::size_t>(h)] = q;
  setMocap(world_, hand_body_[static_cast<std::size_t>(h)], p, q);
}

void PersonModel::updateArms() noexcept {
  const double s = spec_.height / 1.72;
  const double L1 = 0.30 * s, L2 = 0.25 * s;
  const Vec3 left(-forward_.y(), forward_.x(), 0.0);
  for (int h = 0; h < 2; ++h) {
    const Vec3 sh = shoulder(h);
    const Vec3 hand = hand_pos_[static_cast<std::size_t>(h)];
    const Vec3 wrist = hand - 0.07 * (hand_quat_[static_cast<std::size_t>(h)] * Vec3::UnitZ());
    Vec3 u = wrist - sh;
    double d = u.norm();
    if (d < 1e-6) {
      u = -Vec3::UnitZ();
      d = 1e-6;
    } else {
      u /= d;
    }
    d = std::clamp(d, std::abs(L1 - L2) + 1e-3, L1 + L2 - 1e-4);
    const double a = (L1 * L1 - L2 * L2 + d * d) / (2.0 * d);
    const double hh = std::sqrt(std::max(0.0, L1 * L1 - a * a));
    const Vec3 outward = h == 0 ? -left : left;
    Vec3 pole = -0.8 * Vec3::UnitZ() + 0.4 * outward - 0.3 * forward_;
    pole -= pole.dot(u) * u;
    if (pole.norm() < 1e-6) pole = outward;
    pole.normalize();
    const Vec3 elbow = sh + a * u + hh * pole;
    const Vec3 w = sh + d * u;  // the reachable wrist
    setMocap(world_, upper_body_[static_cast<std::size_t>(h)], 0.5 * (sh + elbow),
             Quat::FromTwoVectors(Vec3::UnitZ(), elbow - sh));
    setMocap(world_, fore_body_[static_cast<std::size_t>(h)], 0.5 * (elbow + w),
             Quat::FromTwoVectors(Vec3::UnitZ(), w - elbow));
  }
}

int PersonModel::objectIndex(const std::string& name) const noexcept {
  const auto& objs = world_.objects();
  for (std::size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void PersonModel::grip(int h, int object) noexcept {
  if (object < 0) return;
  releaseGrip(h);
  const ObjectIds& o = world_.objects()[static_cast<std::size_t>(object)];
  const int eq = o.person_grip[static_cast<std::size_t>(h)];
  if (eq < 0) return;
  world_.activateWeld(eq);
  held_[static_cast<std::size_t>(h)] = object;
  grip_eq_[static_cast<std::size_t>(h)] = eq;
}

void PersonModel::releaseGrip(int h) noexcept {
  world_.deactivateWeld(grip_eq_[static_cast<std::size_t>(h)]);
  held_[static_cast<std::size_t>(h)] = -1;
  grip_eq_[static_cast<std::size_t>(h)] = -1;
}

void PersonModel::handForObjectPose(int h, const Iso3& T_W_O, Vec3& p, Quat& q) const noexcept {
  const int eq = grip_eq_[static_cast<std::size_t>(h)];
  Iso3 T_P_O = Iso3::Identity();
  if (eq >= 0) {
    const mjtNum* e = world_.m()->eq_data + mjNEQDATA * eq;
    T_P_O.translation() = Vec3(e[3], e[4], e[5]);
    T_P_O.linear() = Quat(e[6], e[7], e[8], e[9]).normalized().toRotationMatrix();
  }
  const Iso3 T_W_P = T_W_O * T_P_O.inverse();
  p = T_W_P.translation();
  q = Quat(T_W_P.rotation());
}

bool PersonModel::fingersOpen(int side, const actuation::JointArray<actuation::JointMeasurement>& j) const noexcept {
  const std::size_t b = body::handBegin(side == 0 ? body::Side::right : body::Side::left);
  for (std::size_t k = 0; k < 3; ++k) {
    if (j[b + k].angle > kOpenAngle) return false;
  }
  return true;
}

bool PersonModel::robotHandReady(int side, double t,
                                 const actuation::JointArray<actuation::JointMeasurement>& j) noexcept {
  const int palm = world_.palmBody(side);
  if (palm < 0) return false;
  Vec3 w;
  const Vec3 v = bodyLinearVelocity(world_, palm, &w);
  const Vec3 p = world_.bodyPose(palm).translation();
  const Vec3 shoulder_pos(0.0, side == 0 ? -0.19 : 0.19, 0.42);
  const bool extended = (p - shoulder_pos).norm() > 0.33 && p.x() > kExtendedForward;
  const bool still = v.norm() < kStillSpeed && w.norm() < kStillAngular;
  if (fingersOpen(side, j) && extended && still) {
    if (still_since_ < 0) still_since_ = t;
    return t - still_since_ >= kStillTime;
  }
  still_since_ = -1.0;
  return false;
}

bool PersonModel::robotGrasping(int side, int object,
                                const actuation::JointArray<actuation::JointMeasurement>& j) const noexcept {
  if (object < 0) return false;
  const int ob = world_.objects()[static_cast<std::size_t>(object)].body;
  const mjModel* m = world_.m();
  const mjData* d = world_.d();
  int bodies[8];
  int n = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    int hand_geom = -1;
    if (m->geom_bodyid[g1] == ob && world_.isHandGeom(side, g2)) hand_geom = g2;
    if (m->geom_bodyid[g2] == ob && world_.isHandGeom(side, g1)) hand_geom = g1;
    if (hand_geom < 0) continue;
    const int b = m->geom_bodyid[hand_geom];
    bool seen = false;
    for (int k = 0; k < n; ++k) seen = seen || bodies[k] == b;
    if (!seen && n < 8) bodies[n++] = b;
  }
  const std::size_t b0 = body::handBegin(side == 0 ? body::Side::right : body::Side::left);
  const double mean = (j[b0].angle + j[b0 + 1].angle + j[b0 + 2].angle) / 3.0;
  return n >= 2 && mean > kClosedAngle;
}

void PersonModel::update(double t, double dt,
                         const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept {
  // Forces are re-applied every step (the owner clears xfrc_applied before this call).
  force_body_ = -1;
  if (!idle()) {
    const PersonAction& a = actions_[current_];
    if (!started_) {
      if (a.at && t < *a.at) {
        // Waiting for the start time: idle pose.
      } else {
        startAction(t);
      }
    }
    if (started_) stepAction(t, dt, joints);
  }
  // Free hands follow the body.
  for (int h = 0; h < 2; ++h) {
    const bool busy =
        !idle() && started_ && handIndex(actions_[current_].hand) == h &&
        actions_[current_].type != PersonAction::Type::say && actions_[current_].type != PersonAction::Type::wait &&
        actions_[current_].type != PersonAction::Type::move_to && actions_[current_].type != PersonAction::Type::wander;
    if (!busy && held_[static_cast<std::size_t>(h)] < 0) {
      Vec3 p;
      Quat q;
      restPose(h, p, q);
      setHandTarget(h, p, q);
    } else if (!busy) {
      // Holding an object while walking: carry it in front at the same height.
      setHandTarget(h, hand_pos_[static_cast<std::size_t>(h)], hand_quat_[static_cast<std::size_t>(h)]);
    }
  }
  updateArms();
}

void PersonModel::startAction(double t) noexcept {
  started_ = true;
  action_start_ = t;
  phase_ = Phase::start;
  phase_start_ = t;
  still_since_ = -1.0;
  const PersonAction& a = actions_[current_];
  const int h = handIndex(a.hand);
  from_pos_[static_cast<std::size_t>(h)] = hand_pos_[static_cast<std::size_t>(h)];
  from_quat_[static_cast<std::size_t>(h)] = hand_quat_[static_cast<std::size_t>(h)];
  target_object_ = objectIndex(a.object);
  target_side_ = sideIndex(a.side);
  switch (a.type) {
    case PersonAction::Type::move_to:
      move_from_ = feet_;
      move_to_ = Vec3(a.position.x(), a.position.y(), floor_z_);
      yaw_from_ = heading_offset_;
      yaw_to_ = a.yaw;
      break;
    case PersonAction::Type::wander:
      move_from_ = feet_;
      move_to_ = feet_;
      wander_next_ = t;
      break;
    case PersonAction::Type::say:
      spoken_[spoken_total_ % spoken_.size()] = SpokenEvent{t, action_text_[current_]};
      ++spoken_total_;
      break;
    default: break;
  }
}

void PersonModel::finishAction(double, bool ok) noexcept {
  ++finished_;
  if (!ok) ++failed_;
  ++current_;
  started_ = false;
  still_since_ = -1.0;
}

}  // namespace domo::sim::detail

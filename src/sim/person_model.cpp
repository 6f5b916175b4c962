#include "person_model.hpp"

#include <algorithm>
#include <cmath>

#include "domo/body/joints.hpp"
#include "object_geometry.hpp"

namespace domo::sim::detail {
namespace {

constexpr double kGraspHoldTime = 0.3;   // [s] the robot must hold the object this long before the person lets go
constexpr double kStillTime = 0.5;       // [s] the robot's hand must be still this long before a hand-over
constexpr double kStillSpeed = 0.03;     // [m/s] "still" palm speed
constexpr double kStillAngular = 0.25;   // [rad/s] "still" palm angular speed
constexpr double kOpenAngle = 0.35;      // [rad] finger angles below this are "open"
constexpr double kClosedAngle = 0.25;    // [rad] mean finger angle above this is "closing on it"
constexpr double kApproachTime = 1.2;    // [s] hand moves to the pre-pose
constexpr double kInsertTime = 0.8;      // [s] from the pre-pose to the target
constexpr double kRetractTime = 1.0;     // [s] back to the side
constexpr double kMaxForce = 60.0;       // [N] cap on any force the person applies to the robot or an object

Quat headingQuat(double h) { return Quat(Eigen::AngleAxisd(h, Vec3::UnitZ())); }

void setMocap(World& w, int body, const Vec3& p, const Quat& q) noexcept {
  const int mid = w.mocapOf(body);
  if (mid < 0) return;
  mjtNum* mp = w.d()->mocap_pos + 3 * mid;
  mjtNum* mq = w.d()->mocap_quat + 4 * mid;
  mp[0] = p.x();
  mp[1] = p.y();
  mp[2] = p.z();
  mq[0] = q.w();
  mq[1] = q.x();
  mq[2] = q.y();
  mq[3] = q.z();
}

/// Applies a force at a point of a body through xfrc_applied (added to what is there).
void addForce(World& w, int body, const Vec3& f, const Vec3& p) noexcept {
  if (body < 0) return;
  mjtNum* x = w.d()->xfrc_applied + 6 * body;
  const Vec3 com(w.d()->xipos[3 * body], w.d()->xipos[3 * body + 1], w.d()->xipos[3 * body + 2]);
  const Vec3 tq = (p - com).cross(f);
  for (int i = 0; i < 3; ++i) {
    x[i] += f[i];
    x[3 + i] += tq[i];
  }
}

Vec3 bodyLinearVelocity(const World& w, int body, Vec3* angular = nullptr) noexcept {
  mjtNum v[6];
  mj_objectVelocity(w.m(), w.d(), mjOBJ_BODY, body, v, 0);
  if (angular) *angular = Vec3(v[0], v[1], v[2]);
  return Vec3(v[3], v[4], v[5]);
}

Quat slerp(const Quat& a, const Quat& b, double s) { return a.slerp(s, b); }

}  // namespace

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
  for (int h = 0; h < 2; ++h) restPose(h, hand_pos_[static_cast<std::size_t>(h)], hand_quat_[static_cast<std::size_t>(h)]);
  placeBody(0.0);
  for (int h = 0; h < 2; ++h) setHandTarget(h, hand_pos_[static_cast<std::size_t>(h)], hand_quat_[static_cast<std::size_t>(h)]);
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
  const bool extended = (p - shoulder_pos).norm() > 0.33 && p.x() > 0.2;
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
    const bool busy = !idle() && started_ && handIndex(actions_[current_].hand) == h &&
                      actions_[current_].type != PersonAction::Type::say &&
                      actions_[current_].type != PersonAction::Type::wait &&
                      actions_[current_].type != PersonAction::Type::move_to &&
                      actions_[current_].type != PersonAction::Type::wander;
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
    default:
      break;
  }
}

void PersonModel::finishAction(double, bool ok) noexcept {
  ++finished_;
  if (!ok) ++failed_;
  ++current_;
  started_ = false;
  still_since_ = -1.0;
}

void PersonModel::stepAction(double t, double dt,
                             const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept {
  (void)dt;
  const PersonAction& a = actions_[current_];
  const int h = handIndex(a.hand);
  const std::size_t hi = static_cast<std::size_t>(h);
  const double ta = t - action_start_;
  const double tp = t - phase_start_;
  auto toPhase = [&](Phase p) {
    phase_ = p;
    phase_start_ = t;
    from_pos_[hi] = hand_pos_[hi];
    from_quat_[hi] = hand_quat_[hi];
  };
  auto moveHand = [&](double duration) {
    const double s = minimumJerk(duration > 0 ? tp / duration : 1.0);
    setHandTarget(h, from_pos_[hi] + s * (to_pos_[hi] - from_pos_[hi]), slerp(from_quat_[hi], to_quat_[hi], s));
    return tp >= duration;
  };
  auto retractTarget = [&]() {
    restPose(h, to_pos_[hi], to_quat_[hi]);
    if (held_[hi] >= 0) {
      // Keep a held object in front of the body at waist height.
      to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.3);
      to_quat_[hi] = from_quat_[hi];
    }
  };
  const ObjectIds* obj =
      target_object_ >= 0 ? &world_.objects()[static_cast<std::size_t>(target_object_)] : nullptr;

  switch (a.type) {
    case PersonAction::Type::wait:
      if (ta >= a.duration) finishAction(t, true);
      return;
    case PersonAction::Type::say: {
      // Speaking takes about 0.35 s per word.
      int words = 1;
      for (char c : a.text) words += c == ' ';
      if (ta >= 0.35 * words) finishAction(t, true);
      return;
    }
    case PersonAction::Type::move_to: {
      const double s = minimumJerk(a.duration > 0 ? ta / a.duration : 1.0);
      feet_ = move_from_ + s * (move_to_ - move_from_);
      heading_offset_ = yaw_from_ + s * (yaw_to_ - yaw_from_);
      placeBody(t);
      if (ta >= a.duration) finishAction(t, true);
      return;
    }
    case PersonAction::Type::wander: {
      // Legs at 0.5 m/s to random points of the area, with pauses of 0.5-1.5 s.
      if (t >= wander_next_) {
        move_from_ = feet_;
        const Vec3 lo = a.area_min, hi2 = a.area_max;
        move_to_ = Vec3(rng_.uniform(std::min(lo.x(), hi2.x()), std::max(lo.x(), hi2.x()) + 1e-9),
                        rng_.uniform(std::min(lo.y(), hi2.y()), std::max(lo.y(), hi2.y()) + 1e-9), floor_z_);
        const double leg = (move_to_ - move_from_).norm() / 0.5 + 0.3;
        yaw_from_ = t;  // leg start time
        yaw_to_ = leg;  // leg duration
        wander_next_ = t + leg + rng_.uniform(0.5, 1.5);
      }
      const double s = minimumJerk(yaw_to_ > 0 ? (t - yaw_from_) / yaw_to_ : 1.0);
      feet_ = move_from_ + s * (move_to_ - move_from_);
      placeBody(t);
      if (ta >= a.duration) {
        heading_offset_ = spec_.yaw;
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::wave: {
      const Vec3 left(-forward_.y(), forward_.x(), 0.0);
      const Vec3 outward = h == 0 ? -left : left;
      const Vec3 raised = shoulder(h) + Vec3(0, 0, 0.3) + 0.12 * outward + 0.12 * forward_;
      Mat3 R;
      R.col(2) = Vec3::UnitZ();  // fingers up
      R.col(0) = forward_;       // palm toward the robot
      R.col(1) = R.col(2).cross(R.col(0));
      const Quat up(R);
      if (phase_ == Phase::start) {
        to_pos_[hi] = raised;
        to_quat_[hi] = up;
        if (moveHand(0.6)) toPhase(Phase::present);
      } else if (phase_ == Phase::present) {
        const double w = 2.0 * M_PI * a.frequency * tp;
        const double swing = std::sin(w);
        const Quat tilt(Eigen::AngleAxisd(0.35 * swing, forward_));
        setHandTarget(h, raised + 0.1 * swing * outward, tilt * up);
        if (tp >= a.duration) {
          toPhase(Phase::retract);
          restPose(h, to_pos_[hi], to_quat_[hi]);
        }
      } else {
        if (moveHand(0.6)) finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::present: {
      if (phase_ == Phase::start) {
        to_pos_[hi] = a.position;
        to_quat_[hi] = from_quat_[hi];
        if (moveHand(1.0)) toPhase(Phase::present);
      } else if (tp >= a.duration) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::retract: {
      if (phase_ == Phase::start) {
        retractTarget();
        phase_ = Phase::retract;
      }
      if (moveHand(a.duration)) finishAction(t, true);
      return;
    }
    case PersonAction::Type::pick_up:
    case PersonAction::Type::take_away: {
      if (!obj) {
        finishAction(t, false);
        return;
      }
      if (phase_ == Phase::start) {
        // Reach the object from the person's side: palm 3 cm short of the object's centre.
        const Vec3 po = world_.bodyPose(obj->body).translation();
        const Vec3 dir = (shoulder(h) - po).normalized();
        to_pos_[hi] = po + 0.03 * dir;
        Mat3 R;
        R.col(0) = -dir;  // palm toward the object
        R.col(2) = (Vec3::UnitZ() - Vec3::UnitZ().dot(R.col(0)) * R.col(0)).normalized();
        R.col(1) = R.col(2).cross(R.col(0));
        to_quat_[hi] = Quat(R);
        if (moveHand(kApproachTime)) {
          grip(h, target_object_);
          toPhase(Phase::retract);
          if (a.type == PersonAction::Type::pick_up) {
            to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.3);
            to_quat_[hi] = hand_quat_[hi];
          } else {
            retractTarget();
          }
        }
      } else if (moveHand(kRetractTime)) {
        finishAction(t, true);
      }
      return;
    }
    case PersonAction::Type::hand_over: {
      if (phase_ == Phase::start) {
        if (!obj || held_[hi] != target_object_) {
          finishAction(t, false);  // nothing to hand over
          return;
        }
        // Hold it out in front while waiting for the robot's hand.
        to_pos_[hi] = shoulder(h) + 0.3 * forward_ + Vec3(0, 0, -0.25);
        to_quat_[hi] = from_quat_[hi];
        moveHand(0.8);
        if (tp >= 0.8 && robotHandReady(target_side_, t, joints)) {
          // Target: the object's axis along the palm's width (palm-link x), centred at the grasp
          // point, then rotated by the person's orientation error (§8.3.1).
          const int palm = world_.palmBody(target_side_);
          const Iso3 T_W_palm = world_.bodyPose(palm);
          double r = 0.5 * obj->spec.diameter;
          Vec3 axis = T_W_palm.rotation() * Vec3::UnitX();
          const Iso3 T_W_O = world_.bodyPose(obj->body);
          const Vec3 z_now = T_W_O.rotation() * Vec3::UnitZ();
          if (axis.dot(z_now) < 0) axis = -axis;
          Quat align = Quat::FromTwoVectors(z_now, axis) * Quat(T_W_O.rotation());
          const bool boxy = obj->spec.kind == ObjectKind::box || obj->spec.kind == ObjectKind::cracker_box;
          if (boxy) {
            // A box is laid flat on the palm: turn it about its long axis (the smallest turn) so that a
            // face lies against the palm, and seat it by that face's half-extent, not a diameter.
            const Vec3 normal = T_W_palm.rotation() * Vec3::UnitY();
            const Mat3 Ra = align.toRotationMatrix();
            const double angle_x = std::atan2(Ra.col(0).cross(normal).dot(axis), Ra.col(0).dot(normal));
            const double quarter = M_PI / 2.0;
            const double k = std::round(angle_x / quarter);
            const double turn = angle_x - k * quarter;  // in [−45°, 45°]
            align = Quat(Eigen::AngleAxisd(turn, axis)) * align;
            r = 0.5 * ((static_cast<long>(k) % 2 == 0) ? obj->spec.size.x() : obj->spec.size.y());
          }
          const Vec3 grasp = T_W_palm * world_.graspPointInPalm(target_side_, r);
          // Error: angle ~ N(0, σ) about a random axis perpendicular to the object's axis.
          Vec3 perp = rng_.unitVector();
          perp -= perp.dot(axis) * axis;
          if (perp.norm() < 1e-6) perp = axis.unitOrthogonal();
          perp.normalize();
          const double err = rng_.normal(0.0, a.orientation_error_deg * M_PI / 180.0);
          last_error_ = std::abs(err);
          error_rotation_ = Quat(Eigen::AngleAxisd(err, perp));
          target_pose_ = Iso3::Identity();
          target_pose_.linear() = (error_rotation_ * align).toRotationMatrix();
          target_pose_.translation() = grasp;
          // Pre-pose: 12 cm out along the palm normal.
          Iso3 pre = target_pose_;
          pre.translation() += 0.12 * (T_W_palm.rotation() * Vec3::UnitY());
          toPhase(Phase::approach);
          handForObjectPose(h, pre, to_pos_[hi], to_quat_[hi]);
        } else if (ta > a.timeout) {
          toPhase(Phase::retract);
          retractTarget();
        }
      } else if (phase_ == Phase::approach) {
        if (moveHand(kApproachTime)) {
          toPhase(Phase::present);
          handForObjectPose(h, target_pose_, to_pos_[hi], to_quat_[hi]);
        }
      } else if (phase_ == Phase::present) {
        moveHand(kInsertTime);
        if (tp > kInsertTime && robotGrasping(target_side_, target_object_, joints)) {
          if (still_since_ < 0) still_since_ = t;
          if (t - still_since_ >= kGraspHoldTime) {
            releaseGrip(h);
            toPhase(Phase::release);
          }
        } else {
          still_since_ = -1.0;
        }
        if (phase_ == Phase::present && ta > a.timeout) {
          toPhase(Phase::retract);
          retractTarget();
        }
      } else if (phase_ == Phase::release) {
        // Let go, then pull the hand back 10 cm toward the body before retracting.
        to_pos_[hi] = from_pos_[hi] + 0.1 * (shoulder(h) - from_pos_[hi]).normalized();
        to_quat_[hi] = from_quat_[hi];
        if (tp > 0.3 && moveHand(0.7)) {
          toPhase(Phase::done);
          retractTarget();
        }
      } else if (phase_ == Phase::done) {
        if (moveHand(kRetractTime)) finishAction(t, true);
      } else if (phase_ == Phase::retract) {
        if (moveHand(kRetractTime)) finishAction(t, false);
      }
      return;
    }
    case PersonAction::Type::take_back: {
      if (!obj) {
        finishAction(t, false);
        return;
      }
      if (phase_ == Phase::start) {
        const bool offered = robotGrasping(target_side_, target_object_, joints);
        Vec3 w;
        const int palm = world_.palmBody(target_side_);
        const bool still = bodyLinearVelocity(world_, palm, &w).norm() < kStillSpeed && w.norm() < kStillAngular;
        const Vec3 pp = world_.bodyPose(palm).translation();
        const bool extended = pp.x() > 0.2;
        if (offered && still && extended) {
          if (still_since_ < 0) still_since_ = t;
        } else {
          still_since_ = -1.0;
        }
        if (still_since_ >= 0 && t - still_since_ >= kStillTime) {
          const Vec3 po = world_.bodyPose(obj->body) * objectFeaturePoint(obj->spec);
          const Vec3 dir = (shoulder(h) - po).normalized();
          to_pos_[hi] = po + 0.03 * dir;
          Mat3 R;
          R.col(0) = -dir;
          R.col(2) = (Vec3::UnitZ() - Vec3::UnitZ().dot(R.col(0)) * R.col(0)).normalized();
          R.col(1) = R.col(2).cross(R.col(0));
          to_quat_[hi] = Quat(R);
          toPhase(Phase::approach);
        } else if (ta > a.timeout) {
          finishAction(t, false);
        }
      } else if (phase_ == Phase::approach) {
        if (moveHand(kApproachTime)) {
          grip(h, target_object_);
          toPhase(Phase::wait_robot);
        }
      } else if (phase_ == Phase::wait_robot) {
        if (fingersOpen(target_side_, joints)) {
          toPhase(Phase::done);
          retractTarget();
        } else if (ta > a.timeout) {
          releaseGrip(h);
          toPhase(Phase::retract);
          retractTarget();
        }
      } else if (phase_ == Phase::done) {
        if (moveHand(kRetractTime)) finishAction(t, true);
      } else if (phase_ == Phase::retract) {
        if (moveHand(kRetractTime)) finishAction(t, false);
      }
      return;
    }
    case PersonAction::Type::push_arm:
    case PersonAction::Type::grab_arm:
    case PersonAction::Type::pull_object: {
      const bool pull = a.type == PersonAction::Type::pull_object;
      int body_id = -1;
      if (pull) {
        if (!obj) {
          finishAction(t, false);
          return;
        }
        body_id = obj->body;
      } else {
        body_id = a.type == PersonAction::Type::push_arm ? world_.forearmBody(target_side_)
                                                         : world_.palmBody(target_side_);
      }
      if (body_id < 0) {
        finishAction(t, false);
        return;
      }
      const Iso3 T_W_B = world_.bodyPose(body_id);
      if (phase_ == Phase::start) {
        // The contact point: forearm middle, wrist (palm origin) or the object's centre.
        anchor_local_ = a.type == PersonAction::Type::push_arm ? Vec3(0, 0, -0.135) : Vec3::Zero();
        const Vec3 p = T_W_B * anchor_local_;
        const Vec3 dir = (shoulder(h) - p).normalized();
        to_pos_[hi] = p + 0.05 * dir;
        to_quat_[hi] = from_quat_[hi];
        if (moveHand(0.8)) {
          toPhase(Phase::present);
          anchor_ = T_W_B * anchor_local_;
        }
      } else if (phase_ == Phase::present) {
        const Vec3 p = T_W_B * anchor_local_;
        const Vec3 to_person = Vec3(feet_.x() - p.x(), feet_.y() - p.y(), 0.0).normalized();
        const double ramp = std::min(1.0, tp / 0.2) * std::min(1.0, std::max(0.0, (a.duration - tp) / 0.2));
        Vec3 f = Vec3::Zero();
        if (a.type == PersonAction::Type::push_arm) {
          f = -a.force * ramp * to_person;  // push away from the person
        } else if (pull) {
          f = a.force * ramp * to_person;  // pull toward the person
        } else {
          // Grab: hold the wrist where it was grabbed (spring-damper).
          const Vec3 v = bodyLinearVelocity(world_, body_id);
          f = a.stiffness * (anchor_ - p) - 2.0 * std::sqrt(a.stiffness) * v;
        }
        if (f.norm() > kMaxForce) f *= kMaxForce / f.norm();
        addForce(world_, body_id, f, p);
        force_body_ = body_id;
        setHandTarget(h, p + 0.05 * (shoulder(h) - p).normalized(), hand_quat_[hi]);
        if (tp >= a.duration) {
          toPhase(Phase::retract);
          retractTarget();
        }
      } else if (moveHand(kRetractTime)) {
        finishAction(t, true);
      }
      return;
    }
  }
}

}  // namespace domo::sim::detail

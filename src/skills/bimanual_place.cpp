// BimanualPlace (bimanual_place.hpp).
#include "domo/skills/bimanual_place.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace domo::skills {

const char* toString(BimanualPlace::Phase p) noexcept {
  switch (p) {
    case BimanualPlace::Phase::idle: return "idle";
    case BimanualPlace::Phase::lowering: return "lowering";
    case BimanualPlace::Phase::opening: return "opening";
    case BimanualPlace::Phase::placed: return "placed";
    case BimanualPlace::Phase::no_surface: return "no_surface";
  }
  return "unknown";
}

void BimanualPlaceParams::validate() const {
  if (!(speed > 0.0) || !(contact_lag > 0.0) || !(stall_speed > 0.0) || !(max_descent > 0.0))
    throw std::invalid_argument("BimanualPlaceParams.speed/contact_lag/stall_speed/max_descent: must be > 0");
  if (!(contact_time >= 0.0) || !(open_time >= 0.0) || !(open_width >= 0.0))
    throw std::invalid_argument("BimanualPlaceParams.contact_time/open_time/open_width: must be >= 0");
}

BimanualPlace::BimanualPlace(const BimanualPlaceParams& params) : p_(params) { p_.validate(); }

void BimanualPlace::start(double t, double box_z) noexcept {
  phase_ = Phase::lowering;
  start_t_ = last_t_ = t;
  start_z_ = goal_z_ = last_z_ = box_z;
  speed_ = 0.0;
  felt_since_ = contact_at_ = open_since_ = -1.0;
  contact_z_ = 0.0;
  opened_from_ = 0.0;
}

BimanualGoal BimanualPlace::step(double t, const BimanualServoStatus& s) noexcept {
  BimanualGoal g;
  if (phase_ == Phase::idle) return g;
  g.valid = true;
  g.height = goal_z_;
  const double z = s.box_W.z();
  if (!std::isfinite(z)) return g;  // hold the last height
  if (phase_ == Phase::lowering) {
    // The descending target (as CompliantLower, §7.4), from where the box was.
    goal_z_ = start_z_ - std::min(p_.speed * (t - start_t_), p_.max_descent);
    const double dt = t - last_t_;
    if (dt > 0.0) speed_ = 0.8 * speed_ + 0.2 * (last_z_ - z) / dt;  // descent speed, low-passed (ours)
    last_t_ = t;
    last_z_ = z;
    // The surface holds the box: it stays above the target and stops coming down.
    // (Not where the arms cannot reach the targets: that stall is the workspace, not a surface.)
    const bool felt = z - goal_z_ > p_.contact_lag && speed_ < p_.stall_speed && s.reached;
    if (felt) {
      if (felt_since_ < 0.0) felt_since_ = t;
      if (t - felt_since_ >= p_.contact_time) {
        phase_ = Phase::opening;
        contact_at_ = t;
        contact_z_ = z;
        goal_z_ = z;
        open_since_ = t;
      }
    } else {
      felt_since_ = -1.0;
    }
    if (phase_ == Phase::lowering && start_z_ - goal_z_ >= p_.max_descent && felt_since_ < 0.0)
      phase_ = Phase::no_surface;
    g.height = goal_z_;
    return g;
  }
  if (phase_ == Phase::opening) {
    // Open until the palms are measured apart by `open_width` more than they held the box (or open_time).
    g.open = true;
    if (opened_from_ <= 0.0) opened_from_ = s.width;
    if (s.width >= opened_from_ + p_.open_width || t - open_since_ >= p_.open_time) phase_ = Phase::placed;
    return g;
  }
  g.open = phase_ == Phase::placed;
  return g;
}

}  // namespace domo::skills

// WristWiggle (thesis §9.5.3): random wrist ramps about a held arm posture (wrist_wiggle.hpp).
#include "domo/skills/wrist_wiggle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace domo::skills {

namespace {
constexpr int kPathSamples = 8;  // points along a ramp at which the predicted tip is projected
}

void WristWiggleParams::validate() const {
  if (!std::isfinite(fixed_priority)) throw std::invalid_argument("WristWiggleParams.fixed_priority: must be finite");
  if (!(range_free > 0.0 && range_free <= M_PI))
    throw std::invalid_argument("WristWiggleParams.range_free: must be in (0, π]");
  if (!(range_prior > 0.0 && range_prior <= M_PI))
    throw std::invalid_argument("WristWiggleParams.range_prior: must be in (0, π]");
  if (!(segment_time > 0.0)) throw std::invalid_argument("WristWiggleParams.segment_time: must be > 0");
  if (!(max_wrist_speed > 0.0)) throw std::invalid_argument("WristWiggleParams.max_wrist_speed: must be > 0");
  if (!(max_tip_speed > 0.0)) throw std::invalid_argument("WristWiggleParams.max_tip_speed: must be > 0");
  if (!(arm_stiffness >= 0.0 && arm_stiffness <= 1.0))
    throw std::invalid_argument("WristWiggleParams.arm_stiffness: must be in [0, 1]");
  if (!(wrist_stiffness >= 0.0 && wrist_stiffness <= 1.0))
    throw std::invalid_argument("WristWiggleParams.wrist_stiffness: must be in [0, 1]");
  if (period_ms <= 0) throw std::invalid_argument("WristWiggleParams.period_ms: must be > 0");
}

WristWiggle::WristWiggle(slate::Process& p, const BodyModules& body, body::Side side, const WristWiggleParams& params,
                         slate::Wire<ObjectTip>* prior)
    : ArmMotorModule(p, "WristWiggle", body, side, params.fixed_priority, params.stiffness_priority),
      params_(params),
      arm_(body.kit.arm(side).arm()),
      hand_eye_(body.kit.model(), side, params.eye),
      camera_(params.camera),
      rng_(params.seed) {
  params_.validate();
  prior_wire_ = prior ? prior : &p.wire<ObjectTip>(name() + ".Prior");
  prior_ = reads(*prior_wire_);
  wiggle_wire_ = &p.wire<WiggleStatus>(name() + ".Wiggle");
  wiggle_ = writes(*wiggle_wire_);
  addThread("wiggle", params_.period_ms, [this] { update(); });
}

void WristWiggle::nextSegment(const ArmVec& from, double t) noexcept {
  const double range = w_.with_prior ? params_.range_prior : params_.range_free;
  ArmVec to = w_.hold;
  for (int k = 4; k < 6; ++k) {
    const double lo = std::max(arm_.lowerLimits()[k], w_.hold[k] - range);
    const double hi = std::min(arm_.upperLimits()[k], w_.hold[k] + range);
    to[k] = lo < hi ? rng_.uniform(lo, hi) : w_.hold[k];
  }
  double duration = std::max(params_.segment_time, 1.875 * (to - from).cwiseAbs().maxCoeff() / params_.max_wrist_speed);
  w_.predicted_tip_speed = 0.0;
  if (w_.with_prior) {
    // §9.5.3: the tip's image speed ‖T_c2(x_q) − T_c1(x_q)‖ / t, summed along the ramp; a minimum-jerk
    // ramp peaks at 1.875 times its mean speed.
    double path = 0.0;
    Vec2 last = Vec2::Zero();
    bool have_last = false;
    for (int i = 0; i <= kPathSamples; ++i) {
      const ArmVec q = from + (double(i) / kPathSamples) * (to - from);
      const auto px = camera_.project(T_C_W_ * (arm_.handPose(q) * x_q_));
      if (!px) continue;
      if (have_last) path += (*px - last).norm();
      last = *px;
      have_last = true;
    }
    duration = std::max(duration, 1.875 * path / params_.max_tip_speed);
    w_.predicted_tip_speed = 1.875 * path / duration;
  }
  trajectory_.start(from, to, t, 0.0, duration);
  ++w_.segments;
}

void WristWiggle::update() noexcept {
  const double t = now();
  const bool owns_arm = ownsArm();
  const ArmVec q = measuredArm(bridge_, side_);
  if (takes(owns_arm)) {
    w_.hold = q;
    w_.since = t;
    w_.segments = 0;
    ++w_.wiggles;
    const ObjectTip& prior = *prior_;
    w_.with_prior = prior.tip_H.ok() && prior.tip_H.value.allFinite();
    if (w_.with_prior) x_q_ = prior.tip_H.value;
    hand_eye_.update(bridge_.state().angle);
    T_C_W_ = hand_eye_.T_W_C().inverse(Eigen::Isometry);
    nextSegment(q, t);
  }
  ArmVec desired = q;
  if (owns_arm) {
    if (trajectory_.finished(t)) nextSegment(trajectory_.goal(), t);
    desired = trajectory_.at(t);
    for (int k = 0; k < 4; ++k) desired[k] = w_.hold[k];  // the arm stays still, only the wrist moves
    stiffness_.request(params_.arm_stiffness, params_.wrist_stiffness);
    setPhase(MotorPhase::moving, t);
    w_.wiggling = true;
  } else {
    idle(t);
    w_.wiggling = false;
  }
  command(desired);
  wiggle_.write(w_);
  publish();
}

}  // namespace domo::skills

// TipPose as a Slate module on one arm (thesis §9.2.1) and what TipServo and PalmServo share with it.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/skills/arm_modules.hpp"
#include "domo/skills/tip_modules.hpp"

namespace domo::skills {

const char* toString(TipControlPhase p) noexcept {
  switch (p) {
    case TipControlPhase::idle: return "idle";
    case TipControlPhase::moving: return "moving";
    case TipControlPhase::arrived: return "arrived";
    case TipControlPhase::invalid_input: return "invalid_input";
  }
  return "?";
}

const char* toString(TipSource s) noexcept {
  switch (s) {
    case TipSource::none: return "none";
    case TipSource::estimate: return "estimate";
    case TipSource::online: return "online";
    case TipSource::fixed: return "fixed";
  }
  return "?";
}

void TipPoseModuleParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("TipPoseModuleParams.") + f + ": " + why);
  };
  if (name.empty()) bad("name", "must not be empty");
  if (!std::isfinite(fixed_priority)) bad("fixed_priority", "must be finite");
  if (!(stiffness >= 0.0 && stiffness <= 1.0)) bad("stiffness", "must be in [0, 1]");
  if (!std::isfinite(stiffness_priority)) bad("stiffness_priority", "must be finite");
  if (!axis_point_H.allFinite()) bad("axis_point_H", "must be finite");
  if (!(max_lead > 0.0)) bad("max_lead", "must be > 0");
  if (!(arrived_error > 0.0) || !(arrived_direction > 0.0) || !(still_speed > 0.0))
    bad("arrived_error/arrived_direction/still_speed", "must be > 0");
  if (period_ms <= 0) bad("period_ms", "must be > 0");
}

namespace {
control::TipPoseParams withoutPalm(control::TipPoseParams p) {
  p.palm_stiffness.setZero();
  return p;
}
// The direction spring adds its stiffness to the loop gain: σ scaled by K_t / (K_t + K_p) over the force
// rows (halved for equal springs; ours: at the full σ the two springs oscillate on the simulated arm).
control::TipPoseParams withPalm(control::TipPoseParams p) {
  const double kt = p.tip_stiffness.head<3>().mean(), kp = p.palm_stiffness.head<3>().mean();
  if (kt + kp > 0.0) p.sigma *= kt / (kt + kp);
  return p;
}
}  // namespace

TipControlModule::TipControlModule(slate::Process& p, const BodyModules& body, body::Side side,
                                   const TipPoseModuleParams& params)
    : ArmMotorModule(p, (params.validate(), params.name.c_str()), body, side, params.fixed_priority,
                     params.stiffness_priority),
      params_(params),
      kit_(body.kit.arm(side)),
      oriented_(kit_.arm(), withPalm(params.controller)),
      position_(kit_.arm(), withoutPalm(params.controller)) {
  target_wire_ = &p.wire<TipTarget>(name() + ".Target");
  target_ = reads(*target_wire_);
  tip_status_wire_ = &p.wire<TipControlStatus>(name() + ".Tip");
  tip_status_ = writes(*tip_status_wire_);
  addThread("servo", params_.period_ms, [this] { update(); });
}

void TipControlModule::setTipPhase(TipControlPhase p, double t) noexcept {
  if (ts_.phase != p) {
    ts_.phase = p;
    ts_.since = t;
  }
}

void TipControlModule::update() noexcept {
  const double t = now();
  beforeControl(t);
  const bool owns_arm = ownsArm();
  const ArmVec q = measuredArm(bridge_, side_);
  const bool taken = takes(owns_arm);
  ArmVec desired = q;
  Vec3 tip_H = Vec3::Zero();
  TipSource source = TipSource::none;
  const bool have_tip = tipForControl(t, tip_H, source);
  ts_.source = source;
  if (!owns_arm) {
    idle(t);
    setTipPhase(TipControlPhase::idle, t);
  } else {
    if (taken) commanded_ = q;
    stiffness_.request(params_.stiffness);
    const TipTarget& target = *target_;
    const bool finite_target = target.tip_W.allFinite() &&
                               (!target.orient || (target.direction_W.allFinite() && target.direction_W.norm() > 1e-9));
    if (!target.valid || !have_tip) {
      // Nothing to servo to: hold the commanded posture.
      setTipPhase(TipControlPhase::idle, t);
      desired = commanded_;
    } else if (!finite_target || !tip_H.allFinite() || !q.allFinite()) {
      ++ts_.invalid_inputs;  // never a command built from it: hold
      setTipPhase(TipControlPhase::invalid_input, t);
      desired = commanded_;
    } else {
      control::TipPoseTargets s;
      s.tip_H = tip_H;
      s.tip_target_W = target.tip_W;
      s.palm_H = params_.axis_point_H;
      const double axis_length = (tip_H - params_.axis_point_H).norm();
      const Vec3 dir = target.orient ? Vec3(target.direction_W.normalized()) : Vec3::UnitZ();
      s.palm_target_W = target.tip_W - axis_length * dir;  // p_d: the axis along the wanted direction (ours)
      const control::TipPoseResult r = (target.orient ? oriented_ : position_).step(q, s);  // Eq. 9.8-9.10 (§9.2.1)
      if (!r.ok()) {
        ++ts_.invalid_inputs;
        setTipPhase(TipControlPhase::invalid_input, t);
        desired = commanded_;
      } else {
        // Δθ accumulates on the commanded angles (the joint controller's integral removes the sag), and
        // the command is kept within max_lead of the measured posture (ours: no wind-up while the arm lags).
        const ArmVec lead = (commanded_ + r.delta - q).cwiseMax(-params_.max_lead).cwiseMin(params_.max_lead);
        commanded_ = (q + lead).cwiseMax(arm().lowerLimits()).cwiseMin(arm().upperLimits());
        desired = commanded_;
        const Iso3 T_W_H = arm().handPose(q);
        ts_.tip_H = tip_H;
        ts_.tip_W = T_W_H * tip_H;
        ts_.tip_error = r.tip_error;
        ts_.direction_error = 0.0;
        if (target.orient && axis_length > 1e-6) {
          const Vec3 a = T_W_H.linear() * (tip_H - params_.axis_point_H) / axis_length;
          ts_.direction_error = std::acos(std::clamp(a.dot(dir), -1.0, 1.0));
        }
        const bool still = measuredArmRates(bridge_, side_).cwiseAbs().maxCoeff() < params_.still_speed;
        const bool at = ts_.tip_error < params_.arrived_error &&
                        (!target.orient || ts_.direction_error < params_.arrived_direction);
        setTipPhase(at && still ? TipControlPhase::arrived : TipControlPhase::moving, t);
      }
    }
    const TipControlPhase ph = ts_.phase;
    setPhase(ph == TipControlPhase::arrived  ? MotorPhase::arrived
             : ph == TipControlPhase::moving ? MotorPhase::moving
             : ph == TipControlPhase::idle   ? MotorPhase::idle
                                             : MotorPhase::failed,
             t);
  }
  command(desired);  // a request at the fixed priority
  publish();
  tip_status_.write(ts_);
}

// --- TipPose ---------------------------------------------------------------------------------------------

TipPoseModule::TipPoseModule(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<ObjectTip>& tip,
                             const TipPoseModuleParams& params)
    : TipControlModule(p, body, side, params) {
  tip_ = reads(tip);
}

bool TipPoseModule::tipForControl(double, Vec3& tip_H, TipSource& source) noexcept {
  const ObjectTip& o = *tip_;
  if (!o.tip_H.ok()) return false;
  tip_H = o.tip_H.value;  // x̂_t (§9.2.1)
  source = TipSource::estimate;
  return true;
}

}  // namespace domo::skills

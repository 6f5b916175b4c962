// TipUse (thesis §9.5.4, Fig. 9-15): tip_use.hpp.
#include "domo/skills/tip_use.hpp"

#include <stdexcept>

#include "domo/kinematics/canonical_postures.hpp"

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(TipUseOutcome o) noexcept {
  switch (o) {
    case TipUseOutcome::none: return "none";
    case TipUseOutcome::arrived: return "arrived";
    case TipUseOutcome::no_presentation: return "no_presentation";
    case TipUseOutcome::no_tip: return "no_tip";
    case TipUseOutcome::lost: return "lost";
  }
  return "unknown";
}

TipServoParams tipUseServoParams() {
  TipServoParams p;
  p.pose.controller.sigma = 0.002;
  return p;
}

void TipUseParams::validate() const {
  presentation.validate();
  if (!default_tip_H.allFinite()) throw std::invalid_argument("TipUseParams.default_tip_H: must be finite");
  if (!(camera.f > 0.0)) throw std::invalid_argument("TipUseParams.camera: focal length must be > 0");
  if (max_estimates < 1) throw std::invalid_argument("TipUseParams.max_estimates: must be >= 1");
  if (!(centred_time >= 0.0) || !(arrived_time >= 0.0) || !(servo_timeout > 0.0) || !(grasp_grace >= 0.0))
    throw std::invalid_argument("TipUseParams: times must be >= 0 (servo_timeout > 0)");
}

TipUse::TipUse(slate::Process& p, const TipUseModules& modules, const TipUseParams& params)
    : ManualSkill(p, "TipUse." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params),
      eyes_(modules.arm.kit.model(), modules.arm.side, robot::Eye::right) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  grasp_ = reads(m_.arm.grasp.output());
  prior_ = reads(m_.prior);
  estimate_ = reads(m_.estimate.output());
  present_status_ = reads(m_.present.status());
  watch_status_ = reads(m_.watch.status());
  servo_status_ = reads(m_.servo.tipStatus());
  present_goal_ = writes(m_.present.goal());
  watch_point_ = writes(m_.watch.pointWire());
  servo_target_ = writes(m_.servo.target());
  goal_wire_ = &p.wire<TipUseGoal>(name() + ".Goal");
  goal_ = reads(*goal_wire_);
  slate::Arbitrator& arm = m_.arm.armArbitrator();
  present_raise_ = raises(arm, m_.present, params_.present_boost, "Precondition: present the predicted tip");
  watch_raise_ = raises(m_.arm.bridge.arbitrator(robot::Resource::head), m_.watch, params_.watch_boost,
                        "Precondition: gaze at the held object");
  wiggle_raise_ = raises(arm, m_.wiggle, params_.wiggle_boost, "Detect: wiggle the wrist for TipEstimate");
  servo_raise_ = raises(arm, m_.servo, params_.servo_boost, "Control: servo the tip");
}

bool TipUse::activated() {
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool TipUse::ready() {
  // "Wait for GraspDetect to signal a power grasp on an object." (held through a drop out shorter than
  // grasp_grace, ours)
  if (grasp_->grasped) grasped_at_ = now();
  return grasped_at_ >= 0.0 && now() - grasped_at_ <= params_.grasp_grace;
}

void TipUse::onEnter(Stage s) {
  if (s == Stage::ready) {
    outcome_ = TipUseOutcome::none;
    estimates_ = 0;
    re_estimated_ = false;
  }
  if (s == Stage::precondition) {
    // "Predict the location of the object's tip using TipPriors."
    const ObjectTip& prior = *prior_;
    const Vec3 x_q = prior.tip_H.ok() && prior.tip_H.value.allFinite() ? prior.tip_H.value : params_.default_tip_H;
    eyes_.update(m_.arm.bridge.state().angle);
    if (params_.search_presentation) {
      presentation_ = presentTip(m_.arm.kit, eyes_.T_W_C().translation(), params_.camera, x_q, params_.presentation);
    } else {
      const kinematics::IkSolution sol = kinematics::solveAtNearestPosture(
          m_.arm.kit.ik(), m_.arm.kit.postures(), params_.present_wrist_W, params_.present_wrist);
      presentation_ = TipPresentation{};
      presentation_.ok = sol.ok() && sol.withinLimits();
      presentation_.q = sol.q;
      presentation_.watch_H = 0.5 * x_q;
      presentation_.depth =
          (m_.arm.kit.arm().handPose(sol.q) * presentation_.watch_H - eyes_.T_W_C().translation()).norm();
    }
    posture_.valid = presentation_.ok;
    posture_.q = presentation_.q;
    ++posture_.sequence;
    centred_since_ = -1.0;
  }
  if (s == Stage::detect) estimate_seen_ = estimate_->sequence;
  if (s == Stage::control) arrived_since_ = -1.0;
}

StageResult TipUse::precondition() {
  if (!presentation_.ok) {
    outcome_ = TipUseOutcome::no_presentation;
    return StageResult::failed();
  }
  // "Make the predicted tip visible to the camera using TipPose. Use WatchHand to direct the eye gaze to
  // the hand."
  present_goal_.write(posture_);
  present_raise_.raise();
  watch_point_.write(Stamped<Vec3>{now(), Status::ok, presentation_.watch_H});
  watch_raise_.raise();
  const bool arrived = present_status_->phase == MotorPhase::arrived;
  // Ours: the presentation is done when the hand and the predicted tip both project inside the image
  // (the robot's model at the measured joints), with `view_margin` of the image kept free at the border.
  eyes_.update(m_.arm.bridge.state().angle);
  const vision::PinholeCamera camera(params_.camera);
  const auto inside = [&](const Vec3& x_H) {
    const auto k = camera.project(eyes_.T_C_H() * x_H);
    const double mu = params_.view_margin * params_.camera.width, mv = params_.view_margin * params_.camera.height;
    return k && k->x() > mu && k->x() < params_.camera.width - mu && k->y() > mv && k->y() < params_.camera.height - mv;
  };
  const bool visible = inside(Vec3::Zero()) && inside(2.0 * presentation_.watch_H);

  if (arrived && (watch_status_->centred || visible)) {
    if (centred_since_ < 0.0) centred_since_ = now();
    if (now() - centred_since_ >= params_.centred_time) return StageResult::done();
  } else {
    centred_since_ = -1.0;
  }
  return StageResult::running();
}

StageResult TipUse::detect() {
  // "Use WristWiggle to assist perception" while "TipEstimate ... estimate[s] its true location"; the head
  // holds the posture WatchHand left it in.
  const ObjectTip& e = *estimate_;
  if (e.sequence != estimate_seen_) {
    estimate_seen_ = e.sequence;
    ++estimates_;
    if (e.tip_H.ok()) {
      tip_ = e;
      return StageResult::done();
    }
    if (estimates_ >= params_.max_estimates) {
      outcome_ = TipUseOutcome::no_tip;
      return StageResult::failed();
    }
    return StageResult::running();  // a wiggle without a tip: WristWiggle is raised again next cycle
  }
  wiggle_raise_.raise();
  return StageResult::running();
}

StageResult TipUse::control() {
  // "Use TipServo to visually servo the tip through a desired trajectory."
  const TipUseGoal& g = *goal_;
  servo_target_.write(g.target);
  servo_raise_.raise();
  // Ours: WatchHand keeps the gaze on x̂_t, so that the controlled tip stays in view.
  if (params_.watch_tip) {
    watch_point_.write(Stamped<Vec3>{now(), Status::ok, tip_.tip_H.value});
    watch_raise_.raise();
  }
  const TipControlStatus& s = *servo_status_;
  const bool near = s.phase == TipControlPhase::arrived ||
                    (s.phase == TipControlPhase::moving && s.tip_error < params_.goal_tolerance);
  if (g.target.valid && g.final && near) {
    if (arrived_since_ < 0.0) arrived_since_ = now();
    if (now() - arrived_since_ >= params_.arrived_time) return StageResult::done();
  } else {
    arrived_since_ = -1.0;
  }
  if (g.target.valid && inStage() > params_.servo_timeout) {
    if (re_estimated_) {
      outcome_ = TipUseOutcome::lost;
      return StageResult::failed();
    }
    re_estimated_ = true;  // the tip is not where x̂_t says: present the object and estimate it again
    ++re_estimates_;
    return StageResult::backTo(Stage::precondition);
  }
  return StageResult::running();
}

StageResult TipUse::success() {
  outcome_ = TipUseOutcome::arrived;
  return StageResult::done();
}

void TipUse::onFinished(bool) { finished_ = true; }

}  // namespace domo::skills

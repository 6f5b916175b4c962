// SwitchHands (thesis §10.1, Fig. 10-1): switch_hands.hpp.
#include "domo/skills/switch_hands.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(SwitchHandsOutcome o) noexcept {
  switch (o) {
    case SwitchHandsOutcome::none: return "none";
    case SwitchHandsOutcome::switched: return "switched";
    case SwitchHandsOutcome::no_plan: return "no_plan";
    case SwitchHandsOutcome::missed_contact: return "missed_contact";
    case SwitchHandsOutcome::missed_grasp: return "missed_grasp";
    case SwitchHandsOutcome::dropped: return "dropped";
    case SwitchHandsOutcome::timeout: return "timeout";
  }
  return "unknown";
}

const char* toString(SwitchHandsRetry r) noexcept {
  switch (r) {
    case SwitchHandsRetry::none: return "none";
    case SwitchHandsRetry::no_contact: return "no_contact";
    case SwitchHandsRetry::no_grasp: return "no_grasp";
  }
  return "unknown";
}

void SwitchHandsParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("SwitchHandsParams.") + f + ": " + why);
  };
  for (double b : {move_boost, palm_boost, lower_boost, watch_boost, grasp_boost, release_boost})
    if (!(b > 0.0) || !std::isfinite(b)) bad("*_boost", "must be finite and > 0");
  if (!holder_wrist_W.allFinite() || !palm_point_H.allFinite()) bad("holder_wrist_W/palm_point_H", "must be finite");
  if (!tip_direction_W.allFinite() || !(tip_direction_W.norm() > 1e-6)) bad("tip_direction_W", "must be non-zero");
  if (!(grip_from_tip >= 0.0) || !(clearance >= 0.0) || !(approach_height >= 0.0))
    bad("grip_from_tip/clearance/approach_height", "must be >= 0");
  if (!(lowered_stiffness >= 0.0 && lowered_stiffness <= 1.0)) bad("lowered_stiffness", "must be in [0, 1]");
  if (!(stiffness_priority > 2.0)) bad("stiffness_priority", "must exceed PostureMove's 2.0");
  if (!(settle_time >= 0.0) || !(grasp_time >= 0.0) || !(grasp_grace >= 0.0) || !(withdraw_time >= 0.0) ||
      !(drop_grace >= 0.0))
    bad("times", "must be >= 0");
  if (!(move_timeout > 0.0) || !(servo_timeout > 0.0) || !(lower_timeout > 0.0) || !(grasp_timeout > 0.0) ||
      !(release_timeout > 0.0))
    bad("timeouts", "must be > 0");
  if (!(servo_tolerance > 0.0)) bad("servo_tolerance", "must be > 0");
  if (max_attempts < 1) bad("max_attempts", "must be >= 1");
}

SwitchHands::SwitchHands(slate::Process& p, const SwitchHandsModules& modules, const SwitchHandsParams& params)
    : ManualSkill(p,
                  "SwitchHands." + std::string(body::sideName(modules.holder.side)) + "_to_" +
                      std::string(body::sideName(modules.receiver.side)),
                  params.skill),
      m_(modules),
      params_(params) {
  params_.validate();
  if (m_.holder.side == m_.receiver.side)
    throw std::invalid_argument("SwitchHands: the holder and the receiver must be different arms");
  needs(m_.holder.task, params_.task_priority);
  needs(m_.receiver.task, params_.task_priority);
  holder_grasp_ = reads(m_.holder.grasp.output());
  receiver_grasp_ = reads(m_.receiver.grasp.output());
  contact_ = reads(m_.holder.contact.output());
  competes(m_.holder.contact.tareArbitrator(), 1.0);
  tare_ = writes(m_.holder.contact.tareWire());
  tare_now_ = reads(m_.holder.contact.tareWire());
  tip_ = reads(m_.tip);
  holder_move_status_ = reads(m_.holder_move.status());
  receiver_move_status_ = reads(m_.receiver_move.status());
  release_status_ = reads(m_.holder.release.status());
  palm_status_ = reads(m_.palm.tipStatus());
  lower_status_ = reads(m_.lower.lowerStatus());
  holder_goal_ = writes(m_.holder_move.goal());
  receiver_goal_ = writes(m_.receiver_move.goal());
  palm_target_ = writes(m_.palm.target());
  watch_point_ = writes(m_.watch.pointWire());
  holder_stiffness_ =
      control::ArmStiffnessRequest(*this, m_.holder.stiffness_wires, m_.holder.side, params_.stiffness_priority);
  holder_move_raise_ = raises(m_.holder.armArbitrator(), m_.holder_move, params_.move_boost,
                              "Precondition-Success: the holder's canonical pose (TipPose)");
  receiver_move_raise_ = raises(m_.receiver.armArbitrator(), m_.receiver_move, params_.move_boost,
                                "Precondition, Success: the receiver's canonical pose, then hold still");
  palm_raise_ = raises(m_.receiver.armArbitrator(), m_.palm, params_.palm_boost, "Precondition: palm below the tip");
  lower_raise_ = raises(m_.receiver.armArbitrator(), m_.lower, params_.lower_boost,
                        "Detect-Control: lower onto the object, press while grasping");
  watch_raise_ = raises(m_.receiver.bridge.arbitrator(robot::Resource::head), m_.watch, params_.watch_boost,
                        "Precondition-Detect: keep the receiving hand in view");
  grasp_raise_ =
      raises(m_.receiver.handArbitrator(), m_.receiver.power_grasp, params_.grasp_boost, "Control-Success: grasp");
  hold_raise_ = raises(m_.holder.handArbitrator(), m_.holder.power_grasp, params_.grasp_boost,
                       "Precondition-Control: keep holding the object");
  release_raise_ = raises(m_.holder.handArbitrator(), m_.holder.release, params_.release_boost, "Success: let go");
}

Vec3 SwitchHands::mirrored(const Vec3& v) const noexcept {
  return m_.holder.side == body::Side::right ? v : Vec3(v.x(), -v.y(), v.z());
}

bool SwitchHands::activated() {
  const bool raised = m_.holder.task.wasRaised(id());
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool SwitchHands::ready() {
  // Control and Success change the grasps by design.
  if (stage() == Stage::control || stage() == Stage::success) return true;
  // "Using TipUse, acquire an object and localize its distal tip": a grasp (held through a drop-out
  // shorter than grasp_grace, as TipUse) and x̂_t; the receiving hand empty.
  if (holder_grasp_->grasped) grasped_at_ = now();
  const bool holding = grasped_at_ >= 0.0 && now() - grasped_at_ <= params_.grasp_grace;
  const ObjectTip& t = *tip_;
  const bool tip = t.tip_H.ok() && t.tip_H.value.allFinite();
  const bool empty = !receiver_grasp_->grasped || stage() == Stage::detect;
  return holding && tip && empty;
}

void SwitchHands::objectAxis(Vec3& point_W, Vec3& axis_W) const noexcept {
  // The axis from the grasp centre (g_a/2 out of the palm, as SurfacePlace) to x̂_t, through the
  // measured holder.
  const Iso3 T = m_.holder.kit.arm().handPose(measuredArm(m_.holder.bridge, m_.holder.side));
  const Vec3 centre_H = params_.palm_point_H + 0.5 * holder_grasp_->aperture * Vec3::UnitX();
  const Vec3 tip_W = T * tip_used_.tip_H.value;
  axis_W = (tip_W - T * centre_H).normalized();
  point_W = tip_W - params_.grip_from_tip * axis_W;
}

bool SwitchHands::receiverHolds() noexcept {
  // GraspDetect on the receiver, held through a drop-out shorter than grasp_grace (its knuckle-speed rule
  // drops while the fingers settle, ours)
  if (receiver_grasp_->grasped) receiver_grasped_at_ = now();
  const double grace = stage() == Stage::success ? params_.drop_grace : params_.grasp_grace;
  return receiver_grasped_at_ >= 0.0 && now() - receiver_grasped_at_ <= grace;
}

void SwitchHands::hold(slate::Writer<PostureGoal>& w, PostureGoal& g, const ArmVec& q) noexcept {
  g.valid = q.allFinite();
  g.q = q;
  ++g.sequence;
  w.write(g);
}

void SwitchHands::onEnter(Stage s) {
  if (s != Stage::detect) release(m_.holder.contact.tareArbitrator());
  if (s != Stage::detect) holder_stiffness_.release();
  if (s == Stage::ready) {
    outcome_ = SwitchHandsOutcome::none;
    last_retry_ = SwitchHandsRetry::none;
    attempts_ = 0;
  }
  since_ = -1.0;
  if (s == Stage::precondition) {
    ++attempts_;
    tip_used_ = *tip_;
    step_ = Step::poses;
    contact_time_ = -1.0;
    plan_ = SwitchHandsPlan{};
    // The plan from x̂_t (model only): the holder's canonical pose, then the object's axis there and the
    // receiver's canonical pose above its palm goal.
    const Vec3 centre_H = params_.palm_point_H + 0.5 * holder_grasp_->aperture * Vec3::UnitX();
    const Vec3 axis_H = tip_used_.tip_H.value - centre_H;
    const kinematics::ArmKit& hk = m_.holder.kit;
    bool ok = planHolderPosture(hk, mirrored(params_.holder_wrist_W), axis_H, mirrored(params_.tip_direction_W),
                                plan_.holder_q, plan_.axis_error);
    if (ok) {
      const Iso3 T = hk.arm().handPose(plan_.holder_q);
      const Vec3 tip_W = T * tip_used_.tip_H.value;
      const Vec3 a_W = (tip_W - T * centre_H).normalized();
      const double up = 0.5 * holder_grasp_->aperture + params_.clearance + params_.approach_height;
      const Vec3 above = tip_W - params_.grip_from_tip * a_W + Vec3(0.0, 0.0, up);
      ok = planReceiverPosture(m_.receiver.kit, params_.palm_point_H, above, a_W, plan_.receiver_q, plan_.palm_error);
    }
    plan_.ok = ok;
    holder_posture_.valid = ok;
    holder_posture_.q = plan_.holder_q;
    ++holder_posture_.sequence;
    receiver_posture_.valid = ok;
    receiver_posture_.q = plan_.receiver_q;
    ++receiver_posture_.sequence;
  }
  if (s == Stage::detect) requested_tare_ = *tare_now_ + 1u;
  if (s == Stage::control) receiver_grasped_at_ = -1.0;
  if (s == Stage::control || s == Stage::success)
    hold(receiver_goal_, receiver_posture_, measuredArm(m_.receiver.bridge, m_.receiver.side));
}

StageResult SwitchHands::retry(SwitchHandsRetry why) noexcept {
  last_retry_ = why;
  if (attempts_ >= params_.max_attempts) {
    outcome_ =
        why == SwitchHandsRetry::no_contact ? SwitchHandsOutcome::missed_contact : SwitchHandsOutcome::missed_grasp;
    return StageResult::failed();
  }
  return StageResult::backTo(Stage::precondition);  // "SwitchHands reattempts the process"
}

StageResult SwitchHands::precondition() {
  if (!plan_.ok) {
    outcome_ = SwitchHandsOutcome::no_plan;
    return StageResult::failed();
  }
  // "Using TipPose and WatchHand, bring both hands into the field-of-view" (Fig. 10-2 D-E).
  holder_goal_.write(holder_posture_);
  holder_move_raise_.raise();
  hold_raise_.raise();
  watch_point_.write(Stamped<Vec3>{now(), Status::ok, params_.palm_point_H});
  watch_raise_.raise();
  if (step_ == Step::poses) {
    receiver_goal_.write(receiver_posture_);
    receiver_move_raise_.raise();
    const bool arrived =
        holder_move_status_->phase == MotorPhase::arrived && receiver_move_status_->phase == MotorPhase::arrived;
    if (arrived) {
      if (since_ < 0.0) since_ = now();
      if (now() - since_ >= params_.settle_time) {
        step_ = Step::servo;
        since_ = -1.0;
        restartStageClock();
        // The palm goal from x̂_t through the measured holder, once per attempt (a goal that followed the
        // holder would chase an object the palm pushes).
        Vec3 point_W, axis_W;
        objectAxis(point_W, axis_W);
        palm_goal_ = point_W + Vec3(0.0, 0.0, 0.5 * holder_grasp_->aperture + params_.clearance);
      }
    } else {
      since_ = -1.0;
    }
    if (inStage() > params_.move_timeout) {
      outcome_ = SwitchHandsOutcome::timeout;
      return StageResult::failed();
    }
    return StageResult::running();
  }
  // "Using PalmServo, visually servo the palm of the empty hand to be just below the object's tip"
  // (Fig. 10-2 F-G): p_t clearance above the object's surface, grip_from_tip back from x̂_t (ours).
  TipTarget t;
  t.valid = palm_goal_.allFinite();
  t.tip_W = palm_goal_;
  palm_target_.write(t);
  palm_raise_.raise();
  const TipControlStatus& ps = *palm_status_;
  const bool there = ps.phase == TipControlPhase::arrived ||
                     (ps.phase == TipControlPhase::moving && ps.tip_error < params_.servo_tolerance);
  if (there) {
    if (since_ < 0.0) since_ = now();
    if (now() - since_ >= params_.settle_time) return StageResult::done();
  } else {
    since_ = -1.0;
  }
  if (inStage() > params_.servo_timeout) {
    outcome_ = SwitchHandsOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

void SwitchHands::requestTare() noexcept {
  // ContactDetect measures the torque error from the start of the lowering (the object's weight is not
  // in the body model).
  if (contact_->tare_sequence == requested_tare_) {
    release(m_.holder.contact.tareArbitrator());
  } else {
    tare_.write(requested_tare_);
  }
}

StageResult SwitchHands::detect() {
  // "StiffnessAdaptR lowers the right arm's stiffness while CompliantLowerL brings the left hand down
  // onto the object. The displacement of the right hand is detected by ContactDetectR" (Fig. 10-2 H).
  holder_stiffness_.request(params_.lowered_stiffness);
  holder_goal_.write(holder_posture_);
  holder_move_raise_.raise();
  hold_raise_.raise();
  watch_raise_.raise();
  requestTare();
  lower_raise_.raise();
  const ContactState& c = *contact_;
  // A contact that began after the lowering started, counted once the tare and the stiffness have settled.
  if (c.tare_sequence == requested_tare_ && c.contact && c.since >= stageStart() && inStage() >= params_.settle_time) {
    contact_time_ = now();
    return StageResult::done();
  }
  const bool missed = lower_status_->phase == control::CompliantLower::Phase::no_surface;
  if (missed || inStage() > params_.lower_timeout) return retry(SwitchHandsRetry::no_contact);
  return StageResult::running();
}

StageResult SwitchHands::control() {
  // "When ContactDetect is signaled by the grasping arm, use PowerGrasp to secure a grasp with the empty hand."
  holder_goal_.write(holder_posture_);
  holder_move_raise_.raise();
  hold_raise_.raise();
  lower_raise_.raise();  // the palm keeps pressing on the object while the fingers close (ours)
  grasp_raise_.raise();
  if (receiverHolds()) {
    if (since_ < 0.0) since_ = now();
    if (now() - since_ >= params_.grasp_time) return StageResult::done();
  } else {
    since_ = -1.0;
  }
  if (inStage() > params_.grasp_timeout) return retry(SwitchHandsRetry::no_grasp);
  return StageResult::running();
}

StageResult SwitchHands::success() {
  // "Detect success when GraspDetect is true for both hands. Release the initial grasp and relinquish
  // control" (Fig. 10-2 I).
  receiver_move_raise_.raise();
  grasp_raise_.raise();
  release_raise_.raise();
  if (!receiverHolds()) {
    outcome_ = SwitchHandsOutcome::dropped;
    return StageResult::failed();
  }
  const MotorStatus& r = *release_status_;
  if (since_ < 0.0 && r.owns && r.phase == MotorPhase::arrived && !holder_grasp_->grasped) since_ = now();
  if (since_ < 0.0) {
    holder_goal_.write(holder_posture_);
    holder_move_raise_.raise();
  } else if (now() - since_ >= params_.withdraw_time) {
    // Ours: the open holder withdraws first (RetractArm) while the receiver holds still, then both
    // are relinquished.
    outcome_ = SwitchHandsOutcome::switched;
    return StageResult::done();
  }
  if (inStage() > params_.release_timeout) {
    outcome_ = SwitchHandsOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

void SwitchHands::onFinished(bool) {
  finished_ = true;
  holder_stiffness_.release();
  release(m_.holder.contact.tareArbitrator());
}

}  // namespace domo::skills

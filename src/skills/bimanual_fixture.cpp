// BimanualFixture (thesis §10.2, Fig. 10-5): bimanual_fixture.hpp.
#include "domo/skills/bimanual_fixture.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/skills/arm_modules.hpp"

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(BimanualOutcome o) noexcept {
  switch (o) {
    case BimanualOutcome::none: return "none";
    case BimanualOutcome::placed: return "placed";
    case BimanualOutcome::no_plan: return "no_plan";
    case BimanualOutcome::no_box: return "no_box";
    case BimanualOutcome::lost: return "lost";
    case BimanualOutcome::no_surface: return "no_surface";
    case BimanualOutcome::timeout: return "timeout";
  }
  return "unknown";
}

const char* toString(BimanualRetry r) noexcept {
  switch (r) {
    case BimanualRetry::none: return "none";
    case BimanualRetry::not_held: return "not_held";
    case BimanualRetry::lost: return "lost";
  }
  return "unknown";
}

void BimanualFixtureParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("BimanualFixtureParams.") + f + ": " + why);
  };
  for (double b : {move_boost, servo_boost})
    if (!(b > 0.0) || !std::isfinite(b)) bad("*_boost", "must be finite and > 0");
  if (!(cue_width > 0.0) || !std::isfinite(cue_width)) bad("cue_width", "must be > 0");
  if (!(cue_stiffness >= 0.0 && cue_stiffness <= 1.0)) bad("cue_stiffness", "must be in [0, 1]");
  if (!(stiffness_priority > 2.0)) bad("stiffness_priority", "must exceed PostureMove's 2.0");
  if (!(settle_time >= 0.0)) bad("settle_time", "must be >= 0");
  if (!(move_timeout > 0.0) || !(give_timeout > 0.0) || !(grasp_timeout > 0.0)) bad("timeouts", "must be > 0");
  if (!(separate_time >= 0.0)) bad("separate_time", "must be >= 0");
  if (max_attempts < 1) bad("max_attempts", "must be >= 1");
  place.validate();
}

BimanualFixture::BimanualFixture(slate::Process& p, const BimanualFixtureModules& modules,
                                 const BimanualFixtureParams& params)
    : ManualSkill(p, "BimanualFixture", params.skill),
      m_(modules),
      params_(params),
      planner_(modules.right.kit.model(), modules.right.kit.ik(), modules.left.kit.ik(), modules.right.kit.postures(),
               modules.left.kit.postures(), modules.servo.params().servo),
      place_(params.place) {
  params_.validate();
  if (m_.right.side != body::Side::right || m_.left.side != body::Side::left)
    throw std::invalid_argument("BimanualFixture: pass the right arm's primitives first, then the left's");
  needs(m_.right.task, params_.task_priority);
  needs(m_.left.task, params_.task_priority);
  person_ = reads(m_.person);
  right_contact_ = reads(m_.right.contact.output());
  left_contact_ = reads(m_.left.contact.output());
  competes(m_.right.contact.tareArbitrator(), 1.0);
  competes(m_.left.contact.tareArbitrator(), 1.0);
  right_tare_ = writes(m_.right.contact.tareWire());
  left_tare_ = writes(m_.left.contact.tareWire());
  right_tare_now_ = reads(m_.right.contact.tareWire());
  left_tare_now_ = reads(m_.left.contact.tareWire());
  right_move_status_ = reads(m_.right_move.status());
  left_move_status_ = reads(m_.left_move.status());
  servo_status_ = reads(m_.servo.status());
  right_goal_ = writes(m_.right_move.goal());
  left_goal_ = writes(m_.left_move.goal());
  servo_goal_ = writes(m_.servo.goal());
  right_stiffness_ =
      control::ArmStiffnessRequest(*this, m_.right.stiffness_wires, body::Side::right, params_.stiffness_priority);
  left_stiffness_ =
      control::ArmStiffnessRequest(*this, m_.left.stiffness_wires, body::Side::left, params_.stiffness_priority);
  right_move_raise_ = raises(m_.right.armArbitrator(), m_.right_move, params_.move_boost,
                             "Precondition-Detect: BimanualCue, the right palm toward the person");
  left_move_raise_ = raises(m_.left.armArbitrator(), m_.left_move, params_.move_boost,
                            "Precondition-Detect: BimanualCue, the left palm toward the person");
  servo_right_raise_ = raises(m_.right.armArbitrator(), m_.servo, params_.servo_boost,
                              "Control-Success: BimanualServo squeezes and positions the box (after a loss, "
                              "first in Precondition: the palms apart)");
  servo_left_raise_ = raises(m_.left.armArbitrator(), m_.servo, params_.servo_boost,
                             "Control-Success: BimanualServo squeezes and positions the box (after a loss, "
                             "first in Precondition: the palms apart)");
}

bool BimanualFixture::activated() {
  const bool raised = m_.right.task.wasRaised(id());
  if (!raised) {
    finished_ = false;
    person_seen_ = false;
  }
  return raised && !finished_;
}

bool BimanualFixture::ready() {
  // "Wait for PersonDetect to signal the presence of a person and VocalRequest to signal a request"; a
  // face lost later does not undo it (BimanualServo keeps the last heading until the face is back).
  if (person_->present()) person_seen_ = true;
  return person_seen_;
}

void BimanualFixture::requestTares() noexcept {
  // ContactDetect measures from the cue posture at the lowered stiffness (as SwitchHands).
  if (right_contact_->tare_sequence == right_requested_)
    release(m_.right.contact.tareArbitrator());
  else
    right_tare_.write(right_requested_);
  if (left_contact_->tare_sequence == left_requested_)
    release(m_.left.contact.tareArbitrator());
  else
    left_tare_.write(left_requested_);
}

bool BimanualFixture::tared() const noexcept {
  return right_contact_->tare_sequence == right_requested_ && left_contact_->tare_sequence == left_requested_;
}

void BimanualFixture::onEnter(Stage s) {
  if (s != Stage::detect) {
    release(m_.right.contact.tareArbitrator());
    release(m_.left.contact.tareArbitrator());
    right_stiffness_.release();
    left_stiffness_.release();
  }
  if (s == Stage::ready) {
    separate_until_ = -1.0;
    outcome_ = BimanualOutcome::none;
    last_retry_ = BimanualRetry::none;
    attempts_ = 0;
  }
  since_ = -1.0;
  if (s == Stage::precondition) {
    ++attempts_;
    separate_until_ = last_retry_ == BimanualRetry::lost ? now() + params_.separate_time : -1.0;
    place_.reset();
    // BimanualCue toward the person's azimuth (the face in the SES), from the measured arms.
    const PersonState& ps = *person_;
    const double heading = ps.face_W.allFinite() ? std::atan2(ps.face_W.y(), ps.face_W.x()) : 0.0;
    const control::BimanualServoParams& sp = m_.servo.params().servo;
    cue_ = planBimanualCue(planner_, m_.right.kit.arm(), m_.left.kit.arm(),
                           measuredArm(m_.right.bridge, body::Side::right),
                           measuredArm(m_.left.bridge, body::Side::left), heading, sp.height, params_.cue_width);
    right_posture_.valid = cue_.ok;
    right_posture_.q = cue_.right_q;
    ++right_posture_.sequence;
    left_posture_.valid = cue_.ok;
    left_posture_.q = cue_.left_q;
    ++left_posture_.sequence;
  }
  if (s == Stage::detect) {
    right_requested_ = *right_tare_now_ + 1u;
    left_requested_ = *left_tare_now_ + 1u;
    contact_time_ = -1.0;
  }
}

StageResult BimanualFixture::retry(BimanualRetry why) noexcept {
  last_retry_ = why;
  if (attempts_ >= params_.max_attempts) {
    outcome_ = BimanualOutcome::lost;
    return StageResult::failed();
  }
  return StageResult::backTo(Stage::precondition);  // "reattempt to grasp the box using BimanualCue"
}

StageResult BimanualFixture::precondition() {
  if (!cue_.ok) {
    outcome_ = BimanualOutcome::no_plan;
    return StageResult::failed();
  }
  if (now() < separate_until_) {
    // After a loss the palms have closed on nothing: BimanualServo first moves them apart (ours).
    BimanualGoal apart;
    apart.valid = true;
    apart.height = m_.servo.params().servo.height;
    apart.open = true;
    servo_goal_.write(apart);
    servo_right_raise_.raise();
    servo_left_raise_.raise();
    restartStageClock();
    return StageResult::running();
  }
  // "Using BimanualCue, raise both arms to signal the person to hand the box."
  BimanualGoal idle_goal;
  servo_goal_.write(idle_goal);
  right_goal_.write(right_posture_);
  left_goal_.write(left_posture_);
  right_move_raise_.raise();
  left_move_raise_.raise();
  const bool arrived =
      right_move_status_->phase == MotorPhase::arrived && left_move_status_->phase == MotorPhase::arrived;
  if (arrived) {
    if (since_ < 0.0) since_ = now();
    if (now() - since_ >= params_.settle_time) return StageResult::done();
  } else {
    since_ = -1.0;
  }
  if (inStage() > params_.move_timeout) {
    outcome_ = BimanualOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult BimanualFixture::detect() {
  // "Lower the arm stiffness and detect placement of the box between the hands using ContactDetect."
  right_stiffness_.request(params_.cue_stiffness);
  left_stiffness_.request(params_.cue_stiffness);
  right_goal_.write(right_posture_);
  left_goal_.write(left_posture_);
  right_move_raise_.raise();
  left_move_raise_.raise();
  requestTares();
  if (tared() && inStage() >= params_.settle_time) {
    const ContactState& r = *right_contact_;
    const ContactState& l = *left_contact_;
    const bool right_felt = r.contact && r.since >= stageStart();
    const bool left_felt = l.contact && l.since >= stageStart();
    if (right_felt || left_felt) {
      contact_time_ = now();
      contact_side_ = right_felt ? body::Side::right : body::Side::left;
      return StageResult::done();
    }
  }
  if (inStage() > params_.give_timeout) {
    outcome_ = BimanualOutcome::no_box;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult BimanualFixture::control() {
  // "Use virtual spring controllers and low arm stiffness to stably grasp the box between the palms."
  BimanualGoal hold;
  servo_goal_.write(hold);
  servo_right_raise_.raise();
  servo_left_raise_.raise();
  const BimanualServoStatus& s = *servo_status_;
  if (s.phase == BimanualPhase::holding) return StageResult::done();
  if (s.phase == BimanualPhase::lost || inStage() > params_.grasp_timeout) return retry(BimanualRetry::not_held);
  return StageResult::running();
}

StageResult BimanualFixture::success() {
  // "Position the box near the person using BimanualServo" (θ_p from PersonDetect inside the servo).
  servo_right_raise_.raise();
  servo_left_raise_.raise();
  const BimanualServoStatus& s = *servo_status_;
  if (place_.phase() == BimanualPlace::Phase::idle) {
    servo_goal_.write(BimanualGoal{});
    if (s.phase == BimanualPhase::lost) return retry(BimanualRetry::lost);  // taken away or slipped out
    // "Upon VocalRequest, lower the box onto a nearby table if it is present."
    if (m_.left.task.wasRaised(id()) && s.phase == BimanualPhase::holding) place_.start(now(), s.box_W.z());
    return StageResult::running();
  }
  servo_goal_.write(place_.step(now(), s));
  switch (place_.phase()) {
    case BimanualPlace::Phase::placed: outcome_ = BimanualOutcome::placed; return StageResult::done();
    case BimanualPlace::Phase::no_surface: outcome_ = BimanualOutcome::no_surface; return StageResult::failed();
    default: break;
  }
  if (place_.phase() == BimanualPlace::Phase::lowering && s.phase == BimanualPhase::lost)
    return retry(BimanualRetry::lost);
  return StageResult::running();
}

void BimanualFixture::onFinished(bool) {
  finished_ = true;
  right_stiffness_.release();
  left_stiffness_.release();
  release(m_.right.contact.tareArbitrator());
  release(m_.left.contact.tareArbitrator());
}

}  // namespace domo::skills

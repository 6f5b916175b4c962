// AssistedGrasp and AssistedGive (thesis §8.2, Fig. 8-8) on the manual-skill template (§5.3.3).
#include "domo/skills/assisted_grasp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

void HandOverSkillParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("HandOverSkillParams.") + f + ": " + why);
  };
  if (!(reach_boost > 0.0) || !(grasp_boost > 0.0) || !(release_boost > 0.0) || !(seek_boost >= 0.0))
    bad("*_boost", "must be > 0");
  if (!(detect_stiffness >= 0.0 && detect_stiffness <= 1.0)) bad("detect_stiffness", "must be in [0, 1]");
  if (max_cues < 1) bad("max_cues", "must be >= 1");
  if (!(person_memory >= 0.0) || !(withdraw_time >= 0.0) || !(settle_time >= 0.0)) bad("times", "must be >= 0");
  if (!(reach_timeout > 0.0) || !(detect_timeout > 0.0) || !(control_time > 0.0) || !(success_timeout > confirm_time)) {
    bad("timeouts", "must be > 0 (success_timeout > confirm_time)");
  }
}

HandOverSkill::HandOverSkill(slate::Process& p, std::string name, const HandOverModules& modules,
                             const HandOverSkillParams& params)
    : ManualSkill(p, std::move(name), params.skill), m_(modules), params_(params) {
  params_.validate();
  const ArmPrimitives& a = m_.arm;
  needs(a.task, params_.task_priority);
  person_ = reads(m_.person);
  contact_ = reads(a.contact.output());
  grasp_ = reads(a.grasp.output());
  reach_status_ = reads(m_.reach.status());
  grasp_status_ = reads(a.power_grasp.status());
  release_status_ = reads(a.release.status());
  stiffness_ = control::ArmStiffnessRequest(*this, a.stiffness_wires, a.side, params_.stiffness_priority);
  competes(a.contact.tareArbitrator(), 1.0);
  tare_ = writes(a.contact.tareWire());
  tare_now_ = reads(a.contact.tareWire());
  if (params_.seek_boost > 0.0) {  // 0: the skill does not seek the person itself
    seek_raise_ =
        raises(a.bridge.arbitrator(robot::Resource::head), m_.seek, params_.seek_boost, "Ready: find the person");
  }
  reach_raise_ = raises(a.armArbitrator(), m_.reach, params_.reach_boost, "Precondition-Success: offer the hand");
}

bool HandOverSkill::activated() {
  // Requested while some module raises this skill's priority on its task arbitrator (§8.1.4).
  // After giving up, the skill waits until the request is withdrawn and made again.
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) gave_up_ = false;
  return raised && !gave_up_;
}

bool HandOverSkill::personLocated() const noexcept {
  const PersonState& p = *person_;
  return p.face.ok() || (p.last_face_seen >= 0.0 && now() - p.last_face_seen <= params_.person_memory);
}

void HandOverSkill::seekReadiness() {
  // §5.3.1 step 2: "Increase priority of modules that may cause readiness" — PersonSeek finds the person.
  seek_raise_.raise();
  releaseStiffness();
}

void HandOverSkill::onEnter(Stage s) {
  if (s != Stage::detect) release(m_.arm.contact.tareArbitrator());
  if (s == Stage::wait || s == Stage::ready) {
    releaseStiffness();
    withdraw_pending_ = false;
    if (s == Stage::wait) cues_ = 0;
  }
  if (s == Stage::precondition) reach_activation_ = reach_status_->activations;
  if (s == Stage::control) control_start_ = now();
}

void HandOverSkill::requestTare() noexcept {
  // ContactDetect measures the torque error relative to the start of Detect (the arm settled at the
  // offer; an object in the hand is not in the body model).
  if (inStage() < 0.015) requested_tare_ = *tare_now_ + 1u;
  if (contact_->tare_sequence == requested_tare_) {
    release(m_.arm.contact.tareArbitrator());  // served: let another skill ask next time
  } else {
    tare_.write(requested_tare_);
  }
}

bool HandOverSkill::contactSinceOffer() const noexcept {
  const ContactState& c = *contact_;
  return c.tare_sequence == requested_tare_ && c.contact && c.since >= stageStart() + params_.settle_time;
}

void HandOverSkill::onFinished(bool succeeded) {
  releaseStiffness();
  if (succeeded) last_success_ = now();
  if (!succeeded) gave_up_ = true;
  cues_ = 0;
  withdraw_pending_ = false;
}

void HandOverSkill::lowerStiffness() noexcept {
  // Compensatory (Fig. 8-8): "Using StiffnessAdapt, lower the arm stiffness to better detect contact."
  stiffness_.request(params_.detect_stiffness);
  if (!lowered_) {
    lowered_ = true;
    lowered_at_ = now();
  }
}

void HandOverSkill::releaseStiffness() noexcept {
  stiffness_.release();
  lowered_ = false;
  lowered_at_ = -1.0;
}

void HandOverSkill::holdOffer() noexcept { reach_raise_.raise(); }

StageResult HandOverSkill::precondition() {
  // Re-cue: withdraw first (RetractArm has the arm while PersonReach is not raised), then reach again.
  if (withdraw_pending_) {
    releaseStiffness();
    if (inStage() < params_.withdraw_time) return StageResult::running();
    withdraw_pending_ = false;
    restartStageClock();
    reach_activation_ = reach_status_->activations;
  }
  const MotorStatus& reach = *reach_status_;
  holdOffer();  // "Use PersonReach to bring an open hand near the person" (gaze: PersonSeek on the face)
  const bool new_reach = reach.activations > reach_activation_;  // PersonReach took the arm for this cue
  if (reach.owns && reach.phase == MotorPhase::failed) return recue();
  if (reach.owns && reach.phase == MotorPhase::arrived && new_reach) {
    lowerStiffness();  // Fig. 8-8's Compensatory step, after the reach (see the header)
    if (now() - lowered_at_ >= params_.settle_time) return StageResult::done();
    return StageResult::running();
  }
  if (inStage() > params_.reach_timeout) return recue();
  return StageResult::running();
}

StageResult HandOverSkill::recue() noexcept {
  // "If ContactDetect or GraspDetect fail, then PersonReach is reactivated and the robot cues the
  // person again" (§8.2); after max_cues the skill gives up.
  ++cues_;
  ++total_cues_;
  releaseStiffness();
  if (cues_ >= params_.max_cues) return StageResult::failed();
  withdraw_pending_ = true;
  return StageResult::backTo(Stage::precondition);
}

// --- AssistedGrasp -----------------------------------------------------------------------------------

AssistedGrasp::AssistedGrasp(slate::Process& p, const HandOverModules& modules, const HandOverSkillParams& params)
    : HandOverSkill(p, "AssistedGrasp." + std::string(body::sideName(modules.arm.side)), modules, params) {
  grasp_raise_ = raises(m_.arm.handArbitrator(), m_.arm.power_grasp, params_.grasp_boost, "Control-Success: grasp");
}

bool AssistedGrasp::ready() {
  // "Wait until PersonSeek and PersonDetect have located a person but GraspDetect is not signaled."
  if (stage() == Stage::control || stage() == Stage::success) return true;  // the grasp is being formed
  return personLocated() && !holding();
}

StageResult HandOverSkill::awaitHandOver() noexcept {
  if (contactSinceOffer()) {
    last_trigger_ = HandOverTrigger::contact;
    return StageResult::done();
  }
  if (params_.offer_timeout >= 0.0 && inStage() >= params_.offer_timeout) {
    last_trigger_ = HandOverTrigger::offer_timeout;
    return StageResult::done();
  }
  if (inStage() > params_.detect_timeout) return recue();
  return StageResult::running();
}

StageResult AssistedGrasp::detect() {
  // "Using ContactDetect, signal when the object is placed in the hand."
  holdOffer();
  lowerStiffness();
  requestTare();
  return awaitHandOver();
}

StageResult AssistedGrasp::control() {
  // "Using PowerGrasp, grasp the offered object."
  holdOffer();
  lowerStiffness();
  grasp_raise_.raise();
  const MotorStatus& g = *grasp_status_;
  if ((g.owns && g.phase == MotorPhase::arrived) || inStage() >= params_.control_time) return StageResult::done();
  return StageResult::running();
}

StageResult AssistedGrasp::success() {
  // "If GraspDetect signals success, allow RetractArm to lower the arm. Otherwise, re-cue the person."
  holdOffer();
  grasp_raise_.raise();
  const GraspPercept& g = *grasp_;
  if (g.grasped && now() - g.since >= params_.confirm_time) return StageResult::done();
  if (inStage() > params_.success_timeout) return recue();  // the hand opens again (GraspRelease)
  return StageResult::running();
}

// --- AssistedGive ------------------------------------------------------------------------------------

HandOverSkillParams AssistedGive::giveDefaults() {
  HandOverSkillParams p;
  p.detect_stiffness = 0.5;
  return p;
}

AssistedGive::AssistedGive(slate::Process& p, const HandOverModules& modules, const HandOverSkillParams& params)
    : HandOverSkill(p, "AssistedGive." + std::string(body::sideName(modules.arm.side)), modules, params) {
  grasp_raise_ = raises(m_.arm.handArbitrator(), m_.arm.power_grasp, params_.grasp_boost, "Detect: keep holding");
  release_raise_ = raises(m_.arm.handArbitrator(), m_.arm.release, params_.release_boost, "Control-Success: let go");
}

bool AssistedGive::ready() {
  // The same readiness with the hand holding the object to give.
  if (stage() == Stage::control || stage() == Stage::success) return true;
  return personLocated() && holding();
}

StageResult AssistedGive::detect() {
  // ContactDetect signals the person taking hold of the object; the held object's weight is tared.
  holdOffer();
  lowerStiffness();
  grasp_raise_.raise();
  requestTare();
  return awaitHandOver();
}

StageResult AssistedGive::control() {
  // GraspRelease instead of PowerGrasp (§8.2): raised above PowerGrasp's hold.
  holdOffer();
  release_raise_.raise();
  const MotorStatus& r = *release_status_;
  if ((r.owns && r.phase == MotorPhase::arrived) || inStage() >= params_.control_time) return StageResult::done();
  return StageResult::running();
}

StageResult AssistedGive::success() {
  holdOffer();
  release_raise_.raise();
  const GraspPercept& g = *grasp_;
  if (!g.grasped && inStage() >= params_.confirm_time) return StageResult::done();
  if (inStage() > params_.success_timeout) return recue();
  return StageResult::running();
}

}  // namespace domo::skills

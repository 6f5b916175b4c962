// PuttingStuffAway (thesis §10.4, Fig. 10-16): putting_stuff_away.hpp.
#include "domo/skills/putting_stuff_away.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

namespace {
constexpr double kGap = 0.05;  // s between two raises of a layered skill: it sees the request withdrawn
}  // namespace

const char* toString(PuttingStuffAwayOutcome o) noexcept {
  switch (o) {
    case PuttingStuffAwayOutcome::none: return "none";
    case PuttingStuffAwayOutcome::placed: return "placed";
    case PuttingStuffAwayOutcome::no_shelf: return "no_shelf";
    case PuttingStuffAwayOutcome::no_surface: return "no_surface";
    case PuttingStuffAwayOutcome::not_taken: return "not_taken";
    case PuttingStuffAwayOutcome::not_transferred: return "not_transferred";
    case PuttingStuffAwayOutcome::not_placed: return "not_placed";
  }
  return "unknown";
}

const char* toString(PuttingStuffAwayRetry r) noexcept {
  switch (r) {
    case PuttingStuffAwayRetry::none: return "none";
    case PuttingStuffAwayRetry::shelf_moved: return "shelf_moved";
    case PuttingStuffAwayRetry::item_lost: return "item_lost";
  }
  return "unknown";
}

void PuttingStuffAwayParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("PuttingStuffAwayParams.") + f + ": " + why);
  };
  if (!std::isfinite(task_priority)) bad("task_priority", "must be finite");
  for (double b : {skill_boost, seek_boost})
    if (!(b > 0.0) || !std::isfinite(b)) bad("*_boost", "must be finite and > 0");
  if (!(moved_distance > 0.0) || !std::isfinite(moved_distance)) bad("moved_distance", "must be > 0");
  if (!(look_time >= 0.0) || !(lost_time >= 0.0) || !std::isfinite(look_time) || !std::isfinite(lost_time))
    bad("look_time/lost_time", "must be >= 0");
  if (!(look_timeout > look_time) || !std::isfinite(look_timeout)) bad("look_timeout", "must exceed look_time");
  if (!(recheck_time >= 0.0) || !std::isfinite(recheck_time)) bad("recheck_time", "must be >= 0");
  if (!(retract_timeout >= 0.0) || !std::isfinite(retract_timeout)) bad("retract_timeout", "must be >= 0");
  if (max_tests < 1 || max_takes < 1 || max_places < 1 || max_transfers < 1) bad("max_*", "must be >= 1");
}

PuttingStuffAway::PuttingStuffAway(slate::Process& p, const PuttingStuffAwayModules& modules,
                                   const PuttingStuffAwayParams& params)
    : ManualSkill(p, "PuttingStuffAway", params.skill), m_(modules), params_(params) {
  params_.validate();
  const ArmPrimitives& take_arm = m_.take.modules().arm;
  two_arms_ = take_arm.side != m_.arm.side;
  if (two_arms_ && !m_.transfer)
    throw std::invalid_argument("PuttingStuffAway: AssistedGrasp on the other arm needs SwitchHands to pass the item");
  // Requested on the task arbitrator(s) like the skills it layers, but it never requests one itself:
  // SurfaceTest, AssistedGrasp, SwitchHands and SurfacePlace, raised above it, take them in turn.
  competes(m_.arm.task, params_.task_priority);
  if (two_arms_) competes(take_arm.task, params_.task_priority);
  shelf_ = reads(m_.shelf);
  grasp_ = reads(m_.arm.grasp.output());
  if (two_arms_) take_grasp_ = reads(take_arm.grasp.output());
  retract_status_ = reads(m_.arm.retract.status());
  seek_raise_ = raises(m_.arm.bridge.arbitrator(robot::Resource::head), m_.seek, params_.seek_boost,
                       "Ready-Detect: find the shelf, compare it with the tested one");
  test_raise_ = raises(m_.arm.task, m_.test, params_.skill_boost, "Compensatory: verify the shelf surface");
  take_raise_ = raises(take_arm.task, m_.take, params_.skill_boost, "Precondition: take an item from the person");
  if (two_arms_)
    transfer_raise_ = raises(take_arm.task, *m_.transfer, params_.skill_boost,
                             "Precondition: pass the item to the hand nearest the shelf");
  place_raise_ = raises(m_.arm.task, m_.place, params_.skill_boost, "Control: deposit the item on the shelf");
}

PuttingStuffAway& PuttingStuffAway::declare(slate::Process& p, const ArmPrimitives& arm, const CooperativeSkills& c,
                                            const SurfaceSkills& s, const PuttingStuffAwayParams& params,
                                            const GraspTipPriorParams& tip) {
  if (!c.assisted_grasp || !s.surface_test || !s.surface_place || !s.shelf_detect || !s.shelf_seek)
    throw std::invalid_argument("PuttingStuffAway::declare: the chapter 8 and the surface graphs must be declared");
  if (c.task != &arm.task || s.task != &arm.task || c.assisted_grasp->side() != arm.side)
    throw std::invalid_argument("PuttingStuffAway::declare: both graphs must be on the primitives of `arm`");
  const GraspTipPrior& prior = p.add<GraspTipPrior>(arm, *s.surface_place, tip);
  const PuttingStuffAwayModules m{
      arm, s.shelf_detect->output(), *s.shelf_seek, *s.surface_test, *c.assisted_grasp, *s.surface_place};
  PuttingStuffAway& skill = p.add<PuttingStuffAway>(m, params);
  skill.tip_prior_ = &prior;
  return skill;
}

PuttingStuffAway& PuttingStuffAway::declare(slate::Process& p, const ArmPrimitives& take_arm,
                                            const CooperativeSkills& c, const ArmPrimitives& place_arm,
                                            const SurfaceSkills& s, SwitchHands& transfer,
                                            const GraspTipPrior& take_tip, const PuttingStuffAwayParams& params,
                                            const GraspTipPriorParams& tip) {
  if (!c.assisted_grasp || !s.surface_test || !s.surface_place || !s.shelf_detect || !s.shelf_seek)
    throw std::invalid_argument("PuttingStuffAway::declare: the chapter 8 and the surface graphs must be declared");
  if (c.task != &take_arm.task || s.task != &place_arm.task || take_arm.side == place_arm.side ||
      take_tip.side() != take_arm.side)
    throw std::invalid_argument(
        "PuttingStuffAway::declare: the chapter 8 graph and take_tip on take_arm, the surface graph on the other arm");
  const GraspTipPrior& prior = p.add<GraspTipPrior>(place_arm, &s.surface_place->tipWire(), tip, &take_tip);
  const PuttingStuffAwayModules m{place_arm,         s.shelf_detect->output(), *s.shelf_seek, *s.surface_test,
                                  *c.assisted_grasp, *s.surface_place,         &transfer};
  PuttingStuffAway& skill = p.add<PuttingStuffAway>(m, params);
  skill.tip_prior_ = &prior;
  return skill;
}

bool PuttingStuffAway::activated() {
  const bool raised = m_.arm.task.wasRaised(id()) || (two_arms_ && m_.take.modules().arm.task.wasRaised(id()));
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool PuttingStuffAway::ready() {
  // "Wait until ShelfDetect signals the presence of a shelf." Seen once, the shelf may leave the view
  // (the gaze goes to the person, the arm occludes it): readiness is kept.
  if (shelf_->present()) shelf_seen_ = true;
  return shelf_seen_ || surface_.outcome == SurfaceOutcome::found;
}

void PuttingStuffAway::seekReadiness() { seek_raise_.raise(); }

void PuttingStuffAway::startLook() noexcept {
  look_start_ = now();
  seen_since_ = -1.0;
}

PuttingStuffAway::Look PuttingStuffAway::look() noexcept {
  seek_raise_.raise();
  const ShelfState& s = *shelf_;
  if (!s.present() || !s.edge_mid.value.allFinite()) {
    seen_since_ = -1.0;
    return now() - look_start_ > params_.look_timeout ? Look::unseen : Look::looking;
  }
  if (seen_since_ < 0.0) seen_since_ = now();
  if (now() - seen_since_ < params_.look_time) return Look::looking;  // ShelfDetect's filter settles
  seen_edge_ = s.edge_mid.value;
  compared_at_ = now();
  if (surface_.outcome != SurfaceOutcome::found) return Look::untested;
  // "If the shelf is moved unexpectedly, SurfaceTest will automatically retest" (§10.4).
  edge_shift_ = (seen_edge_ - surface_.edge_mid_W).norm();
  return edge_shift_ > params_.moved_distance ? Look::moved : Look::same;
}

bool PuttingStuffAway::itemLost() noexcept {
  if (grasp_->grasped) {
    grasp_off_since_ = -1.0;
    return false;
  }
  if (grasp_off_since_ < 0.0) grasp_off_since_ = now();
  return now() - grasp_off_since_ >= params_.lost_time;
}

bool PuttingStuffAway::takenItemLost() noexcept {
  if (take_grasp_->grasped) {
    take_off_since_ = -1.0;
    return false;
  }
  if (take_off_since_ < 0.0) take_off_since_ = now();
  return now() - take_off_since_ >= params_.lost_time;
}

bool PuttingStuffAway::begin(const slate::ManualSkill& skill) noexcept {
  if (ended_at_ >= 0.0 && now() - ended_at_ < kGap) return false;
  sub_successes_ = skill.successes();
  sub_failures_ = skill.failures();
  raising_ = true;
  return true;
}

void PuttingStuffAway::end() noexcept {
  raising_ = false;
  ended_at_ = now();
}

StageResult PuttingStuffAway::fail(PuttingStuffAwayOutcome o) noexcept {
  outcome_ = o;
  return StageResult::failed();
}

void PuttingStuffAway::onEnter(Stage s) {
  if (raising_ || testing_) end();  // a stage left while a layered skill was raised: it is withdrawn
  testing_ = false;
  transferring_ = false;
  grasp_off_since_ = take_off_since_ = -1.0;
  startLook();
  if (s == Stage::wait) shelf_seen_ = false;
  if (s == Stage::ready) {
    outcome_ = PuttingStuffAwayOutcome::none;
    last_retry_ = PuttingStuffAwayRetry::none;
    run_tests_ = run_take_failures_ = run_place_failures_ = run_transfer_failures_ = 0;
  }
}

StageResult PuttingStuffAway::compensatory() {
  // "Using SurfaceTest, verify the location of the shelf surface."
  if (!testing_) {
    switch (look()) {
      case Look::looking: return StageResult::running();
      case Look::same: return StageResult::done();  // tested before and still there
      case Look::unseen:
        if (surface_.outcome == SurfaceOutcome::found) return StageResult::done();  // trust the tested surface
        return fail(PuttingStuffAwayOutcome::no_shelf);
      case Look::moved:
        if (!retesting_) {  // counted once per new place; max_tests afresh there
          ++shelf_moves_;
          run_tests_ = 0;
          retesting_ = true;
        }
        last_retry_ = PuttingStuffAwayRetry::shelf_moved;
        break;
      case Look::untested: break;
    }
    if (!begin(m_.test)) return StageResult::running();
    testing_ = true;
    ++tests_;
    ++run_tests_;
  }
  test_raise_.raise();
  if (m_.test.successes() > sub_successes_ || m_.test.failures() > sub_failures_) {
    testing_ = false;
    end();
    const SurfaceModel& model = m_.test.model();
    if (m_.test.successes() > sub_successes_ && model.outcome == SurfaceOutcome::found && model.height.ok()) {
      surface_ = model;
      retesting_ = false;
      return StageResult::done();
    }
    if (run_tests_ >= params_.max_tests) return fail(PuttingStuffAwayOutcome::no_surface);
    startLook();  // look again, then test again
  }
  return StageResult::running();
}

StageResult PuttingStuffAway::precondition() {
  // The second Ready of Fig. 10-16: "Activate AssistedGrasp to take an item from a person and wait for
  // GraspDetect", then its Precondition: "Use SwitchHands to transfer the object to the hand nearest the
  // shelf". Already holding in the placing hand (a re-test with the item in it): nothing to take.
  if (transferring_) return transfer();
  if (!raising_) {
    if (grasp_->grasped) return StageResult::done();
    if (two_arms_ && take_grasp_->grasped) {  // held by the hand that took it: pass it over
      if (!begin(*m_.transfer)) return StageResult::running();
      transferring_ = true;
      ++transfers_;
      return transfer();
    }
    if (now() - compared_at_ > params_.recheck_time) {
      // The empty hand: the shelf looked at again before the hand-over, and tested again if it moved.
      const Look l = look();
      if (l == Look::looking) return StageResult::running();
      if (l == Look::moved || l == Look::untested) {
        last_retry_ = PuttingStuffAwayRetry::shelf_moved;
        return StageResult::backTo(Stage::compensatory);
      }
      compared_at_ = now();  // unseen: go on with the tested surface
    }
    if (!begin(m_.take)) return StageResult::running();
    ++takes_;
  }
  take_raise_.raise();
  if (m_.take.successes() > sub_successes_) {
    end();
    if (two_arms_ ? take_grasp_->grasped : grasp_->grasped)
      return two_arms_ ? StageResult::running() : StageResult::done();  // two arms: SwitchHands next
    ++run_take_failures_;  // taken, but GraspDetect no longer agrees: ask again
  } else if (m_.take.failures() > sub_failures_) {
    end();
    ++run_take_failures_;
  }
  if (run_take_failures_ >= params_.max_takes) return fail(PuttingStuffAwayOutcome::not_taken);
  return StageResult::running();
}

StageResult PuttingStuffAway::transfer() noexcept {
  // "If a person suddenly removes the grasped object from the Domo's hand during SwitchHands, then Domo
  // will automatically direct its gaze back to the person and AssistedGrasp will wait to be handed another
  // object": neither hand holds it any more (SwitchHands' own Success releases the holder's grasp).
  const SwitchHands& sw = *m_.transfer;
  if (sw.stage() != Stage::success && !grasp_->grasped && takenItemLost()) {
    end();
    transferring_ = false;
    ++items_lost_;
    last_retry_ = PuttingStuffAwayRetry::item_lost;
    return StageResult::running();  // AssistedGrasp next
  }
  transfer_raise_.raise();
  if (sw.successes() > sub_successes_) {
    end();
    transferring_ = false;
    return grasp_->grasped ? StageResult::done() : StageResult::running();
  }
  if (sw.failures() > sub_failures_) {
    end();
    transferring_ = false;
    if (++run_transfer_failures_ >= params_.max_transfers) return fail(PuttingStuffAwayOutcome::not_transferred);
  }
  return StageResult::running();
}

StageResult PuttingStuffAway::detect() {
  // Before the placement: the item still held, the shelf where it was tested (§10.4: "perceptual features
  // such as GraspDetect or ShelfDetect are constantly monitored").
  if (itemLost()) {
    ++items_lost_;
    last_retry_ = PuttingStuffAwayRetry::item_lost;
    return StageResult::backTo(Stage::precondition);
  }
  const Look l = look();
  if (l == Look::moved || l == Look::untested) {
    last_retry_ = PuttingStuffAwayRetry::shelf_moved;
    return StageResult::backTo(Stage::compensatory);  // its look counts the move and tests again
  }
  if (l == Look::looking) return StageResult::running();
  const bool retracted = retract_status_->phase == MotorPhase::arrived || inStage() >= params_.retract_timeout;
  return retracted ? StageResult::done() : StageResult::running();
}

StageResult PuttingStuffAway::control() {
  // "Using SurfacePlace, deposit the item on the shelf." Until SurfacePlace lets go (its Success), losing
  // the grasp means the item was taken away: AssistedGrasp waits for another.
  if (m_.place.stage() != Stage::success && itemLost()) {
    ++items_lost_;
    last_retry_ = PuttingStuffAwayRetry::item_lost;
    return StageResult::backTo(Stage::precondition);
  }
  if (!raising_) {
    if (!begin(m_.place)) return StageResult::running();
    ++places_;
  }
  place_raise_.raise();
  if (m_.place.successes() > sub_successes_) {
    end();
    return StageResult::done();
  }
  if (m_.place.failures() > sub_failures_) {
    end();
    if (++run_place_failures_ >= params_.max_places) return fail(PuttingStuffAwayOutcome::not_placed);
  }
  return StageResult::running();
}

StageResult PuttingStuffAway::success() {
  // SurfacePlace's Success was the contact and the release; it relinquished the arm to RetractArm.
  outcome_ = PuttingStuffAwayOutcome::placed;
  return StageResult::done();
}

void PuttingStuffAway::onFinished(bool /*succeeded*/) {
  finished_ = true;
  shelf_seen_ = false;
}

}  // namespace domo::skills

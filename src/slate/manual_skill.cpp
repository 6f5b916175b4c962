#include "domo/slate/manual_skill.hpp"

#include <cmath>

namespace domo::slate {

std::string_view toString(Stage s) noexcept {
  switch (s) {
    case Stage::wait: return "Wait";
    case Stage::ready: return "Ready";
    case Stage::compensatory: return "Compensatory";
    case Stage::precondition: return "Precondition";
    case Stage::detect: return "Detect";
    case Stage::control: return "Control";
    case Stage::success: return "Success";
    case Stage::failure: return "Failure";
  }
  return "unknown";
}

namespace {
constexpr Fsa::StateId stateOf(Stage s) noexcept { return static_cast<Fsa::StateId>(s); }
}  // namespace

ManualSkill::ManualSkill(Process& process, std::string name, ManualSkillParams params)
    : Module(process, std::move(name)), params_(params) {
  for (std::size_t i = 0; i < kStageCount; ++i) {
    const auto target = static_cast<std::size_t>(params_.on_readiness_lost[i]);
    if (i >= static_cast<std::size_t>(Stage::compensatory) && i <= static_cast<std::size_t>(Stage::success) &&
        target >= i && target != static_cast<std::size_t>(Stage::failure)) {
      throw DeclarationError("manual skill '" + this->name() + "': on_readiness_lost of stage " +
                             std::string(toString(static_cast<Stage>(i))) + " goes forward to " +
                             std::string(toString(static_cast<Stage>(target))) +
                             "; it must return to an earlier stage (or Failure)");
    }
  }
  if (!std::isfinite(params_.active_boost) || params_.active_boost < 0.0) {
    throw DeclarationError("manual skill '" + this->name() + "': active_boost must be finite and >= 0");
  }
  fsa_ = &addFsa("skill", params_.period_ms);
  for (std::size_t i = 0; i < kStageCount; ++i) {
    const auto s = static_cast<Stage>(i);
    fsa_->addState(std::string(toString(s)), [this, s] { return runStage(s); });
  }
  for (std::size_t i = 0; i < kStageCount; ++i) {
    if (params_.timeout_ms[i] > 0)
      fsa_->setTimeout(static_cast<Fsa::StateId>(i), params_.timeout_ms[i], stateOf(Stage::failure));
  }
  fsa_->setIdle(stateOf(Stage::wait));
}

void ManualSkill::needs(Arbitrator& resource, double fixed_priority) {
  competes(resource, fixed_priority);
  fsa_->needs(resource);
  resources_.push_back(&resource);
  if (params_.active_boost > 0.0) active_raises_.push_back(raises(resource, *this, params_.active_boost, "active"));
}

bool ManualSkill::ownsResources() const noexcept {
  for (const Arbitrator* a : resources_) {
    if (!a->owns(id())) return false;
  }
  return true;
}

void ManualSkill::requestAll() noexcept {
  for (Arbitrator* a : resources_) a->request(id());
  for (const Raise& r : active_raises_) r.raise();
}

void ManualSkill::releaseAll() noexcept {
  for (Arbitrator* a : resources_) a->release(id());
}

Fsa::StateId ManualSkill::finish(bool succeeded) {
  releaseAll();  // §5.3.3: the module relinquishes control of the resource
  if (succeeded) {
    ++successes_;
  } else {
    ++failures_;
  }
  onFinished(succeeded);
  return stateOf(Stage::wait);
}

Fsa::StateId ManualSkill::runStage(Stage s) {
  if (fsa_->justEntered()) {
    stage_start_ = now();
    onEnter(s);
  }
  switch (s) {
    case Stage::wait:
      if (fsa_->justEntered()) releaseAll();
      return activated() ? stateOf(Stage::ready) : Fsa::kStay;
    case Stage::failure: return finish(false);
    case Stage::ready:
      if (!activated()) {
        releaseAll();
        return stateOf(Stage::wait);
      }
      if (!ready()) {
        releaseAll();
        seekReadiness();
        return Fsa::kStay;
      }
      requestAll();  // ready: compete for the resources; Slate decides (§5.3.1 step 4)
      return ownsResources() ? stateOf(Stage::compensatory) : Fsa::kStay;
    default: break;
  }
  // Compensatory .. Success: readiness is monitored throughout (§5.3.3).
  if (!activated()) {
    releaseAll();  // cancelled (e.g. "Domo, stop"): relinquish at once
    return stateOf(Stage::wait);
  }
  if (!ready()) {
    const Stage back = params_.on_readiness_lost[static_cast<std::size_t>(s)];
    ++regressions_;
    fsa_->setReason(TransitionReason::readiness_lost);
    if (back <= Stage::ready) releaseAll();
    return stateOf(back);
  }
  requestAll();
  StageResult r = StageResult::running();
  switch (s) {
    case Stage::compensatory: r = compensatory(); break;
    case Stage::precondition: r = precondition(); break;
    case Stage::detect: r = detect(); break;
    case Stage::control: r = control(); break;
    case Stage::success: r = success(); break;
    default: break;
  }
  switch (r.kind) {
    case StageResult::Kind::running: return Fsa::kStay;
    case StageResult::Kind::done:
      if (s == Stage::success) return finish(true);
      return stateOf(static_cast<Stage>(static_cast<std::size_t>(s) + 1));
    case StageResult::Kind::failed: return stateOf(Stage::failure);
    case StageResult::Kind::back:
      if (r.target <= Stage::ready) releaseAll();
      return r.target >= s ? Fsa::kStay : stateOf(r.target);
  }
  return Fsa::kStay;
}

}  // namespace domo::slate

#pragma once
// The manual-skill template of thesis §5.3.3 (Fig. 5-5): "a generic control algorithm for manual
// skills. The flow of control begins in the Wait stage and ends in the Success stage."
//
//   Wait → Ready → Compensatory → Precondition → Detect → Control → Success
//
//   Wait          the skill is not requested (activated() is false).
//   Ready         "Monitor perceptual features required for readiness and activate modules that may
//                 cause these features to be detected" (seekReadiness). Once ready, the skill requests
//                 its resources and waits until Slate grants all of them.
//   Compensatory  "Take actions that assist perception and reduce uncertainty."
//   Precondition  "Pose the robot body to support detection of task relevant features and to prepare
//                 for control."
//   Detect        "Detect the task relevant feature(s), incorporating learned or prior models."
//   Control       "Servo the manipulator to a control objective."
//   Success       "Monitor perceptual features that indicate success."
//
// Readiness is monitored throughout: "if the module loses its readiness (drops an object, for
// example), then the algorithm returns to a previous stage in order to reacquire readiness" — the
// stage given by ManualSkillParams::on_readiness_lost; returning to Ready or Wait releases the
// resources, so the arbitrator hands them to the next-highest module (§5.3.1, PersonTouch). Success
// and failure (a stage returns failed(), or its timeout expires) relinquish the resources too, call
// onFinished and go back to Wait. Losing a resource to a higher-priority module resets the skill to
// Wait (the FSA rule of §5.2.1).
//
// A skill derives from ManualSkill, declares its resources with needs(), and overrides ready(),
// control() and whichever other stages it uses. See docs/slate.md.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "domo/slate/module.hpp"

namespace domo::slate {

enum class Stage : std::uint8_t { wait, ready, compensatory, precondition, detect, control, success, failure };
inline constexpr std::size_t kStageCount = 8;
std::string_view toString(Stage s) noexcept;

/// What a stage callback returns.
struct StageResult {
  enum class Kind : std::uint8_t { running, done, failed, back };
  Kind kind = Kind::running;
  Stage target = Stage::wait;

  static StageResult running() noexcept { return {Kind::running, Stage::wait}; }
  /// The stage is complete: go on to the next one (after Success: finished, succeeded).
  static StageResult done() noexcept { return {Kind::done, Stage::wait}; }
  /// The skill failed: relinquish the resources, finish (not succeeded).
  static StageResult failed() noexcept { return {Kind::failed, Stage::wait}; }
  /// Return to an earlier stage (e.g. Control back to Detect when the feature is lost).
  static StageResult backTo(Stage s) noexcept { return {Kind::back, s}; }
};

struct ManualSkillParams {
  int period_ms = 10;                         // FSA update period, ms (a multiple of the quantum)
  std::array<int, kStageCount> timeout_ms{};  // per-stage timeout, ms (0: none); expiry fails the skill
  std::array<Stage, kStageCount> on_readiness_lost{
      // per stage from Compensatory to Success: the earlier
      // stage (or Failure) to go to when readiness is lost
      Stage::wait, Stage::ready, Stage::ready, Stage::ready, Stage::ready, Stage::ready, Stage::ready, Stage::wait};
  double active_boost = 0.0;  // added every cycle to the skill's priority on its resources from Ready to Success
};

class ManualSkill : public Module {
 public:
  Stage stage() const noexcept { return static_cast<Stage>(fsa_->current()); }
  const Fsa& fsa() const noexcept { return *fsa_; }
  std::uint64_t successes() const noexcept { return successes_; }
  std::uint64_t failures() const noexcept { return failures_; }
  /// Times the skill returned to an earlier stage because it lost readiness.
  std::uint64_t regressions() const noexcept { return regressions_; }
  /// True if the skill owns all of its resources this cycle.
  bool ownsResources() const noexcept;
  const ManualSkillParams& skillParams() const noexcept { return params_; }

 protected:
  /// Validates the params (throws DeclarationError: timeouts not multiples of the quantum,
  /// on_readiness_lost pointing forward).
  ManualSkill(Process& process, std::string name, ManualSkillParams params = {});

  /// A resource the skill controls, with the skill's fixed priority on it.
  void needs(Arbitrator& resource, double fixed_priority);

  // --- stage timing (nominal process time, s) ---------------------------------------------------
  /// When the current stage was entered (or its clock last restarted).
  double stageStart() const noexcept { return stage_start_; }
  /// Time in the current stage.
  double inStage() const noexcept { return now() - stage_start_; }
  /// Restart the current stage's clock (e.g. a stage that begins a new attempt).
  void restartStageClock() noexcept { stage_start_ = now(); }

  // --- the stages (called by the skill's FSA) ---------------------------------------------------
  /// Leave Wait when the skill is requested (e.g. by VocalRequest or a task skill); becoming false
  /// at any stage relinquishes the resources and returns to Wait.
  virtual bool activated() { return true; }
  /// Readiness from perceptual preconditions; monitored in every stage from Ready on.
  virtual bool ready() = 0;
  /// Ready stage, while not ready: raise the priority of modules that may cause readiness.
  virtual void seekReadiness() {}
  virtual StageResult compensatory() { return StageResult::done(); }
  virtual StageResult precondition() { return StageResult::done(); }
  virtual StageResult detect() { return StageResult::done(); }
  virtual StageResult control() = 0;
  virtual StageResult success() { return StageResult::done(); }
  /// Called in the first update of every stage (after the stage clock restarted).
  virtual void onEnter(Stage /*stage*/) {}
  /// Called when the skill finishes (succeeded or failed), after the resources were released.
  virtual void onFinished(bool /*succeeded*/) {}

 private:
  Fsa::StateId runStage(Stage s);
  Fsa::StateId finish(bool succeeded);
  void requestAll() noexcept;
  void releaseAll() noexcept;

  ManualSkillParams params_;
  Fsa* fsa_ = nullptr;
  std::vector<Arbitrator*> resources_;
  std::vector<Raise> active_raises_;  // active_boost on each resource (declared when it is non-zero)
  double stage_start_ = 0.0;
  std::uint64_t successes_ = 0;
  std::uint64_t failures_ = 0;
  std::uint64_t regressions_ = 0;
};

}  // namespace domo::slate

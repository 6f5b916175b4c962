#pragma once
// The steps of a HelpWithChores run (thesis §10.5) as the robot lived them, for the main job's report and
// the HelpWithChores experiment: each command VocalRequest accepted opens a step; the step's skill is the
// task skill the command raises (docs/help-with-chores.md, "Commands"); the step ends when that skill
// succeeds or gives up, when the next command redirects the robot, or when the run ends. "stop" succeeds when
// every task skill has let go of the arms within stop_timeout. Every stage change of every task skill, every
// change of a limb's owner, what the person does and says, and what the robot says are kept as events.
//
// It reads only what the process and the robot publish (the skills' stages and counters, VocalRequest's last
// command, the resources' owners, the robot's speech) plus the simulated person's current action for the
// log; the skills' decisions never depend on it.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "domo/slate/manual_skill.hpp"
#include "domo/speech/command.hpp"
#include "support/chores_rig.hpp"

namespace domo::examples {

struct ChoresStep {
  int index = 0;  // 1, 2, ...
  speech::Command command = speech::Command::none;
  std::string phrase;                    // what VocalRequest heard after "domo"
  double heard = 0.0;                    // process time the command was accepted, s
  std::string skill;                     // the skill's module name ("" for stop)
  double started = -1.0;                 // the skill left Ready (−1: never)
  double ended = -1.0;                   // the step's end (−1: still open)
  std::string outcome = "not finished";  // succeeded, failed, redirected by '...', not started, ...
  std::vector<std::string> transitions;  // "3.21 s Ready → Precondition [percepts]"
  bool reached_control = false;          // the skill reached Control during the step
  bool succeeded() const noexcept { return outcome.rfind("succeeded", 0) == 0; }
  /// Failed, never started or not finished; a step the person stopped or redirected did not fail.
  bool failed() const noexcept { return outcome.rfind("failed", 0) == 0 || outcome.rfind("not ", 0) == 0; }
};

struct ChoresEvent {
  double t;
  std::string what;
};

class ChoresSteps {
 public:
  /// Watches the task skills of `rig` (which outlives this object).
  explicit ChoresSteps(ChoresRig& rig, double stop_timeout = 3.0);

  /// After every cycle (outside the tick).
  void observe();
  /// Ends the open step at the end of the run.
  void finish();

  const std::vector<ChoresStep>& steps() const noexcept { return steps_; }
  const std::vector<ChoresEvent>& events() const noexcept { return events_; }
  /// The open step (nullptr before the first command or after it ended).
  const ChoresStep* current() const noexcept;
  /// The task skill driving the right arm now, with its stage ("RetractArm.right" when none).
  std::string activity() const;
  int succeeded() const noexcept;
  int failed() const noexcept;
  /// A new event or step since the last call (for a program that prints its progress).
  bool changed() noexcept;

 private:
  struct Watched {
    std::string name;
    const slate::ManualSkill* skill;
    slate::Stage stage;
    std::uint64_t successes, failures;
  };
  const slate::ManualSkill* skillFor(speech::Command c, std::string& name) const;
  std::string percepts() const;
  void close(ChoresStep& s, const std::string& outcome, double t);

  ChoresRig& rig_;
  double stop_timeout_;
  std::vector<Watched> watched_;
  std::vector<ChoresStep> steps_;
  std::vector<ChoresEvent> events_;
  std::uint32_t last_sequence_ = 0;
  std::string last_right_, last_left_, last_head_, last_person_;
  std::size_t robot_said_ = 0;
  std::size_t rejected_ = 0;
  bool open_ = false, changed_ = false;
};

/// Runs the rig's scenario with `steps` observing, calling `each_cycle` (if set) after every cycle, until the
/// person's script has run out and no step is open for `linger` s, or `duration` s of process time; ends the
/// open step. Returns the process time at the end.
double runChoresScenario(ChoresRig& rig, ChoresSteps& steps, double duration,
                         const std::function<void()>& each_cycle = {}, double linger = 3.0);

}  // namespace domo::examples

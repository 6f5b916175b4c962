// The manual-skill template of thesis §5.3.3 (Fig. 5-5): the stage sequence, readiness monitored
// throughout with the declared regression, and relinquishing the resource on success or failure.
#include "domo/slate/manual_skill.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "test_modules.hpp"

namespace domo::slate {
namespace {

using test::Open;

// A skill whose perception is scripted by the test. Control writes 2 to the arm wire.
class ScriptedSkill : public ManualSkill {
 public:
  ScriptedSkill(Process& p, Arbitrator& arm, Wire<int>& arm_wire, ManualSkillParams params)
      : ManualSkill(p, "Skill", params), arm_(writes(arm_wire)) {
    needs(arm, 2.0);
  }
  bool activated() override { return active; }
  bool ready() override { return is_ready; }
  void seekReadiness() override { ++seeks; }
  StageResult control() override {
    arm_.write(2);
    return ++control_calls >= control_needs ? StageResult::done() : StageResult::running();
  }
  StageResult success() override { return success_seen ? StageResult::done() : StageResult::running(); }
  StageResult detect() override { return detect_result ? detect_result() : StageResult::done(); }
  void onEnter(Stage s) override { entered.push_back(s); }
  void onFinished(bool succeeded) override {
    finished.push_back(succeeded);
    active = false;
  }

  bool active = true;
  bool is_ready = false;
  bool success_seen = true;
  int control_needs = 3;
  int control_calls = 0;
  int seeks = 0;
  std::function<StageResult()> detect_result;
  std::vector<Stage> entered;
  std::vector<bool> finished;

 private:
  Writer<int> arm_;
};

struct World {
  SteppedClock clock;
  Process p{clock};
  Arbitrator& arm = p.arbitrator("RightArm");
  Wire<int>& arm_wire = p.wire<int>("RightArmCommand", arm, 0);
  Open& holder = p.add<Open>("Holder");  // the next-highest module: holds the arm, writes 1
  Open& rival = p.add<Open>("Rival");    // a higher-priority module that can take the arm
  ScriptedSkill* skill = nullptr;
  bool rival_wants = false;
  std::vector<Stage> stages;     // stage after each cycle
  std::vector<ModuleId> owners;  // arm owner after each cycle

  explicit World(ManualSkillParams params = {}) {
    holder.competes(arm, 1.0);
    rival.competes(arm, 3.0);
    Writer<int> hw = holder.writes(arm_wire);
    holder.addThread("hold", 10, [hw]() mutable { hw.write(1); });
    Writer<int> rw = rival.writes(arm_wire);
    rival.addThread("take", 10, [this, rw]() mutable {
      if (rival_wants) {
        rw.write(3);
      } else {
        rival.release(arm);
      }
    });
    skill = &p.add<ScriptedSkill>(arm, arm_wire, params);
  }
  void run(int cycles, const std::function<void(std::int64_t)>& before = {}) {
    for (int i = 0; i < cycles; ++i) {
      if (before) before(static_cast<std::int64_t>(stages.size()));
      p.runCycles(1);
      stages.push_back(skill->stage());
      owners.push_back(arm.owner());
    }
  }
};

TEST(ManualSkill, RunsTheStagesInOrderAndRelinquishesOnSuccess) {
  World w;
  w.run(14, [&](std::int64_t k) { w.skill->is_ready = k >= 3; });
  using S = Stage;
  const std::vector<Stage> expected = {S::ready,         // 0: Wait -> Ready (activated)
                                       S::ready,         // 1: not ready: seek readiness
                                       S::ready,         // 2
                                       S::ready,         // 3: ready: request the arm; granted at the end of the cycle
                                       S::compensatory,  // 4: owns the arm
                                       S::precondition,  // 5
                                       S::detect,        // 6
                                       S::control,       // 7
                                       S::control,       // 8
                                       S::control,       // 9
                                       S::success,       // 10: third control call done
                                       S::wait,          // 11: success: release, finished
                                       S::wait,         S::wait};
  EXPECT_EQ(w.stages, expected);
  EXPECT_EQ(w.skill->seeks, 2);  // Ready, not ready, in cycles 1 and 2
  EXPECT_EQ(w.skill->successes(), 1u);
  EXPECT_EQ(w.skill->failures(), 0u);
  EXPECT_EQ(w.skill->finished, (std::vector<bool>{true}));
  // Arm ownership: Holder until the end of cycle 3, the skill until it succeeds (cycle 11), then
  // the arbitrator hands the arm back to the next-highest module, Holder.
  for (int k = 0; k < 14; ++k) {
    const ModuleId expected_owner = (k >= 3 && k < 11) ? w.skill->id() : w.holder.id();
    EXPECT_EQ(w.owners[static_cast<std::size_t>(k)], expected_owner) << "cycle " << k;
  }
  EXPECT_EQ(w.arm_wire.value(), 1);  // Holder's command again
  const std::vector<Stage> entered = {S::wait,   S::ready,   S::compensatory, S::precondition,
                                      S::detect, S::control, S::success,      S::wait};
  EXPECT_EQ(w.skill->entered, entered);
}

TEST(ManualSkill, LosingReadinessReturnsToReadyAndHandsTheArmOn) {
  World w;
  w.skill->control_needs = 1000;  // keeps controlling
  w.run(30, [&](std::int64_t k) { w.skill->is_ready = k < 12 || k >= 16; });
  // Ready at 0; in Control from cycle 7 (see the test above); readiness lost in cycle 12.
  EXPECT_EQ(w.stages[11], Stage::control);
  EXPECT_EQ(w.stages[12], Stage::ready);  // regression to the declared stage (default: Ready)
  EXPECT_EQ(w.owners[11], w.skill->id());
  EXPECT_EQ(w.owners[12], w.holder.id());  // released: the next-highest module gets the arm
  EXPECT_EQ(w.stages[15], Stage::ready);
  // Readiness is back in cycle 16: request, granted at its end, then through the stages again.
  EXPECT_EQ(w.owners[16], w.skill->id());
  EXPECT_EQ(w.stages[17], Stage::compensatory);
  EXPECT_EQ(w.stages[21], Stage::control);
  EXPECT_EQ(w.skill->regressions(), 1u);
  const std::string trace = w.p.drainTrace();
  EXPECT_NE(trace.find("\"fsa\":\"skill\",\"from\":\"Control\",\"to\":\"Ready\",\"reason\":\"readiness_lost\""),
            std::string::npos)
      << trace;
  EXPECT_NE(trace.find("\"arbitrator\":\"RightArm\",\"from\":\"Skill\",\"to\":\"Holder\",\"reason\":\"released\""),
            std::string::npos);
}

TEST(ManualSkill, DeclaredRegressionStageKeepsTheArm) {
  ManualSkillParams params;
  params.on_readiness_lost[static_cast<std::size_t>(Stage::control)] = Stage::detect;
  World w(params);
  w.skill->control_needs = 1000;
  w.run(20, [&](std::int64_t k) { w.skill->is_ready = k < 10 || k > 10; });
  EXPECT_EQ(w.stages[9], Stage::control);
  EXPECT_EQ(w.stages[10], Stage::detect);   // cycle 10: not ready -> back to Detect
  EXPECT_EQ(w.stages[11], Stage::control);  // Detect succeeds at once
  for (int k = 3; k < 20; ++k) EXPECT_EQ(w.owners[static_cast<std::size_t>(k)], w.skill->id()) << k;
}

TEST(ManualSkill, LosingTheArmToAHigherPriorityModuleResetsToWait) {
  World w;
  w.skill->control_needs = 1000;
  w.run(20, [&](std::int64_t k) {
    w.skill->is_ready = true;
    w.rival_wants = k >= 9 && k < 13;
  });
  EXPECT_EQ(w.stages[8], Stage::control);
  EXPECT_EQ(w.owners[9], w.rival.id());  // the rival takes it at the end of cycle 9
  EXPECT_EQ(w.stages[9], Stage::control);
  // Cycle 10: the FSA resets to Wait (resource lost), releases, and goes to Ready in cycle 11.
  EXPECT_EQ(w.stages[10], Stage::ready);
  EXPECT_EQ(w.stages[12], Stage::ready);  // the rival still holds it
  // The rival releases in cycle 13: the skill (still requesting from Ready) gets it at its end.
  EXPECT_EQ(w.owners[13], w.skill->id());
  EXPECT_EQ(w.stages[14], Stage::compensatory);
  const std::string trace = w.p.drainTrace();
  EXPECT_NE(trace.find("\"from\":\"Control\",\"to\":\"Wait\",\"reason\":\"resource_lost\""), std::string::npos)
      << trace;
}

TEST(ManualSkill, AStageTimeoutFailsTheSkillAndRelinquishes) {
  ManualSkillParams params;
  params.timeout_ms[static_cast<std::size_t>(Stage::success)] = 50;
  World w(params);
  w.skill->success_seen = false;  // success is never signalled
  w.run(25, [&](std::int64_t) { w.skill->is_ready = true; });
  // Wait 0, Ready 1 (ready at once: request; granted at the end of 1), Compensatory 2 ... Control
  // 5-8, Success entered in cycle 8 (t = 80 ms); the 50 ms timeout fires at cycle 13 (130 ms).
  EXPECT_EQ(w.stages[7], Stage::control);
  EXPECT_EQ(w.stages[8], Stage::success);
  EXPECT_EQ(w.stages[12], Stage::success);
  EXPECT_EQ(w.stages[13], Stage::wait);  // Failure ran in cycle 13: released, finished, -> Wait
  EXPECT_EQ(w.skill->failures(), 1u);
  EXPECT_EQ(w.skill->finished, (std::vector<bool>{false}));
  EXPECT_EQ(w.owners[12], w.skill->id());
  EXPECT_EQ(w.owners[13], w.holder.id());
  const std::string trace = w.p.drainTrace();
  EXPECT_NE(trace.find("\"from\":\"Success\",\"to\":\"Failure\",\"reason\":\"timeout\""), std::string::npos) << trace;
}

TEST(ManualSkill, AFailedStageAndADeactivationBothRelinquish) {
  World w;
  w.skill->detect_result = [] { return StageResult::failed(); };
  w.run(8, [&](std::int64_t) { w.skill->is_ready = true; });
  EXPECT_EQ(w.skill->failures(), 1u);
  EXPECT_EQ(w.arm.owner(), w.holder.id());

  World v;
  v.skill->control_needs = 1000;
  v.run(12, [&](std::int64_t k) {
    v.skill->is_ready = true;
    if (k == 8) v.skill->active = false;  // e.g. "Domo, stop"
  });
  EXPECT_EQ(v.stages[7], Stage::control);
  EXPECT_EQ(v.stages[8], Stage::wait);
  EXPECT_EQ(v.owners[8], v.holder.id());
  EXPECT_EQ(v.skill->finished.size(), 0u);  // cancelled, not finished
}

}  // namespace
}  // namespace domo::slate

#pragma once
// The bimanual skill graph of thesis §10.2 (Fig. 10-5) on one Slate process: PostureMove on each arm
// (BimanualCue's reach), BimanualServoModule on both arms and BimanualFixture, whose Success stage runs
// BimanualPlace — declared on both arms' primitives and PersonDetect's output (the chapter 8 graph of
// cooperative_skills.hpp provides PersonDetect and PersonSeek).
//
//   const skills::BodyModules body = skills::BodyModules::declare(process, bridge, kit);
//   const skills::ArmPrimitives right = skills::ArmPrimitives::declare(process, body, body::Side::right);
//   const skills::ArmPrimitives left = skills::ArmPrimitives::declare(process, body, body::Side::left);
//   const auto ch8 = skills::CooperativeSkills::declare(process, body, right, percepts);
//   const auto b = skills::BimanualSkills::declare(process, body, right, left, ch8.person_detect->output());
//   process.add<skills::TaskRequest>("HoldRequest", right.task, *b.fixture);   // "hold the box"
//   process.add<skills::TaskRequest>("LowerRequest", left.task, *b.fixture);   // "lower the box"
//
// BimanualFixture is requested by a raise on the right arm's task arbitrator and asked to lower the box
// by a raise on the left arm's (bimanual_fixture.hpp). The modules declare their priorities and raises
// (Process::wiring() prints them).
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/bimanual_fixture.hpp"
#include "domo/skills/bimanual_servo_module.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct BimanualSkillsParams {
  PostureMoveParams move{};  // both arms' PostureMove
  BimanualServoModuleParams servo{};
  BimanualFixtureParams fixture{};
};

struct BimanualSkills {
  PostureMove* right_move = nullptr;  // "PostureMove.right"
  PostureMove* left_move = nullptr;   // "PostureMove.left"
  BimanualServoModule* servo = nullptr;
  BimanualFixture* fixture = nullptr;

  /// Declares them on `p` over both arms' primitives (`right` and `left` must be the two sides) and
  /// PersonDetect's output. Throws on bad parameters.
  static BimanualSkills declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& right,
                                const ArmPrimitives& left, slate::Wire<PersonState>& person,
                                const BimanualSkillsParams& params = {});
};

}  // namespace domo::skills

// A manual skill's stage as a SkillStatus, and the Slate trace as TraceLine messages on a port.
#include "domo/ports/slate_messages.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "domo/slate/local_transport.hpp"
#include "domo/slate/process.hpp"
#include "domo/slate/wire.hpp"

namespace domo::ports {
namespace {

using slate::Stage;
using slate::StageResult;

class Skill : public slate::ManualSkill {
 public:
  Skill(slate::Process& p, slate::Arbitrator& arm, slate::Wire<int>& wire)
      : ManualSkill(p, "AVeryLongSkillNameThatDoesNotFitIn31"), out_(writes(wire)) {
    needs(arm, 1.0);
  }
  bool activated() override { return active; }
  bool ready() override { return true; }
  StageResult control() override {
    out_.write(1);
    return finish ? StageResult::done() : StageResult::running();
  }
  StageResult success() override { return StageResult::running(); }  // stays in Success
  bool active = false;
  bool finish = false;

 private:
  slate::Writer<int> out_;
};

TEST(SlateMessages, ASkillStatusFollowsTheStages) {
  SteppedClock clock;
  slate::Process p(clock);
  slate::Arbitrator& arm = p.arbitrator("Arm", 0);
  slate::Wire<int>& wire = p.wire<int>("ArmWire", arm);
  Skill& skill = p.add<Skill>(arm, wire);
  p.runCycles(3);
  SkillStatus s = skillStatus(skill);
  EXPECT_EQ(s.skill.view(), "AVeryLongSkillNameThatDoesNotFi");  // cut to 31 characters
  EXPECT_EQ(s.stage.view(), "Wait");
  EXPECT_EQ(s.stage_index, 0);
  EXPECT_FALSE(s.active);
  EXPECT_EQ(s.outcome, 0);

  skill.active = true;
  p.runCycles(20);
  s = skillStatus(skill);
  EXPECT_EQ(s.stage.view(), "Control");
  EXPECT_EQ(s.stage_index, 5);
  EXPECT_TRUE(s.active);
  EXPECT_EQ(s.outcome, 0);

  skill.finish = true;
  p.runCycles(3);
  s = skillStatus(skill);
  EXPECT_EQ(s.stage.view(), "Success");
  EXPECT_EQ(s.outcome, 1);
}

TEST(SlateMessages, TheTraceGoesOutOneLinePerMessage) {
  slate::LocalTransport t;
  SteppedClock clock;
  slate::Process p(clock);
  slate::Arbitrator& arm = p.arbitrator("Arm", 0);
  slate::Wire<int>& wire = p.wire<int>("ArmWire", arm);
  Skill& skill = p.add<Skill>(arm, wire);
  skill.active = true;
  slate::InPort<TraceLine> in(t, "slate/trace", 64);
  TracePublisher pub(t, "slate/trace", clock);
  p.setTraceSink(&pub.stream());
  p.runCycles(30);  // the skill goes Wait → ... → Control and takes the arm

  std::vector<std::string> lines;
  std::vector<std::int64_t> stamps;
  TraceLine line;
  while (in.receive(line)) {
    lines.emplace_back(line.text.view());
    stamps.push_back(in.lastStampNs());
  }
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(pub.linesSent(), lines.size());
  EXPECT_EQ(pub.linesCut(), 0u);
  bool ownership = false, control = false;
  for (const std::string& l : lines) {
    EXPECT_EQ(l.front(), '{');  // one JSON object per message, no newline
    EXPECT_EQ(l.back(), '}');
    ownership |= l.find(R"("event":"ownership")") != std::string::npos;
    control |= l.find(R"("to":"Control")") != std::string::npos;
  }
  EXPECT_TRUE(ownership);
  EXPECT_TRUE(control);
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_GE(stamps[i], stamps[i - 1]);

  // A line longer than a TraceLine holds is cut and counted.
  pub.stream() << std::string(600, 'x') << '\n' << std::flush;
  ASSERT_TRUE(in.receive(line));
  EXPECT_EQ(line.text.view(), std::string(511, 'x'));
  EXPECT_EQ(pub.linesCut(), 1u);
}

}  // namespace
}  // namespace domo::ports

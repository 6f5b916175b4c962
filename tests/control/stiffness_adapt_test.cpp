// StiffnessAdapt on Slate (thesis §7.1, §5.2.1): the highest-priority module's stiffness reaches the joints.
#include "domo/control/stiffness_adapt.hpp"

#include <gtest/gtest.h>

#include <string>

#include "domo/core/clock.hpp"

namespace domo::control {
namespace {

// A module that asks for a stiffness of one group while `active`.
class Requester final : public slate::Module {
 public:
  Requester(slate::Process& p, std::string name, const StiffnessWires& w, JointGroup g, double priority, double kps)
      : Module(p, std::move(name)), arb_(&w.arbitrator(g)), out_(w.claim(*this, g, priority)), kps_(kps) {
    addThread("request", 10, [this] {
      if (active) {
        out_.write(kps_);
      } else if (arb_->requesting(id())) {
        release(*arb_);
      }
    });
  }
  bool active = true;

 private:
  slate::Arbitrator* arb_;
  slate::Writer<double> out_;
  double kps_;
};

TEST(StiffnessAdapt, TheHighestPriorityRequestReachesTheJointsAndReleasingRestoresTheDefault) {
  SteppedClock clock;
  slate::Process p(clock);
  const StiffnessWires w = StiffnessWires::declare(p);
  // e.g. a reaching module holds the arm at 0.6; PersonReach lowers it to 0.1 with a higher priority
  Requester& reach = p.add<Requester>("Reach", w, JointGroup::right_arm, 1.0, 0.6);
  Requester& person = p.add<Requester>("PersonReach", w, JointGroup::right_arm, 2.0, 0.1);
  Requester& place = p.add<Requester>("SurfacePlace", w, JointGroup::left_wrist, 1.0, 0.05);
  StiffnessAdapt& adapt = p.add<StiffnessAdapt>(w);
  auto kps = [&](body::Joint j) { return adapt.output().value()[body::index(j)]; };
  p.runCycles(4);  // request → arbitration → adapt reads → published
  EXPECT_EQ(kps(body::Joint::right_shoulder_pitch), 0.1);
  EXPECT_EQ(kps(body::Joint::right_elbow_pitch), 0.1);
  EXPECT_EQ(kps(body::Joint::right_wrist_roll), 1.0);  // the wrist is its own group
  EXPECT_EQ(kps(body::Joint::left_wrist_pitch), 0.05);
  EXPECT_EQ(kps(body::Joint::left_shoulder_pitch), 1.0);
  EXPECT_EQ(adapt.arbiter().winner(JointGroup::right_arm), static_cast<int>(person.id()));
  person.active = false;  // PersonReach is done: the lower-priority request takes over
  p.runCycles(4);
  EXPECT_EQ(kps(body::Joint::right_shoulder_pitch), 0.6);
  reach.active = false;
  place.active = false;
  p.runCycles(4);
  EXPECT_EQ(kps(body::Joint::right_shoulder_pitch), 1.0);
  EXPECT_EQ(kps(body::Joint::left_wrist_pitch), 1.0);
}

TEST(StiffnessAdapt, AnOutOfRangeStiffnessFallsBackToTheDefault) {
  SteppedClock clock;
  slate::Process p(clock);
  const StiffnessWires w = StiffnessWires::declare(p);
  p.add<Requester>("Bad", w, JointGroup::neck, 1.0, 1.7);
  StiffnessAdapt& adapt = p.add<StiffnessAdapt>(w);
  p.runCycles(4);
  EXPECT_EQ(adapt.output().value()[body::index(body::Joint::neck_pitch)], 1.0);
  EXPECT_GT(adapt.arbiter().rejectedRequests(), 0u);
}

}  // namespace
}  // namespace domo::control

// The StiffnessAdapt core (thesis §7.1): per joint group the highest-priority request wins.
#include "domo/control/stiffness_requests.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

namespace domo::control {
namespace {

TEST(StiffnessArbiter, HighestPriorityWinsPerGroup) {
  StiffnessArbiter s;
  EXPECT_EQ(s.request(JointGroup::right_arm, 1.0, 0.8, 10), Status::ok);
  EXPECT_EQ(s.request(JointGroup::right_arm, 3.0, 0.2, 11), Status::ok);  // e.g. PersonReach lowering stiffness
  EXPECT_EQ(s.request(JointGroup::right_arm, 2.0, 0.5, 12), Status::ok);
  EXPECT_EQ(s.request(JointGroup::left_wrist, 0.5, 0.1, 13), Status::ok);  // e.g. SurfacePlace on the wrist
  s.resolve();
  EXPECT_EQ(s.stiffness(JointGroup::right_arm), 0.2);
  EXPECT_EQ(s.winner(JointGroup::right_arm), 11);
  EXPECT_EQ(s.winningPriority(JointGroup::right_arm), 3.0);
  EXPECT_EQ(s.stiffness(JointGroup::left_wrist), 0.1);
  EXPECT_EQ(s.winner(JointGroup::left_wrist), 13);
  // groups nobody asked for stay at their default
  EXPECT_EQ(s.stiffness(JointGroup::left_arm), 1.0);
  EXPECT_FALSE(s.requested(JointGroup::left_arm));
  EXPECT_EQ(s.winner(JointGroup::left_arm), StiffnessArbiter::kNoRequester);
}

TEST(StiffnessArbiter, TiesKeepTheEarliestRequest) {
  StiffnessArbiter s;
  s.request(JointGroup::neck, 2.0, 0.4, 1);
  s.request(JointGroup::neck, 2.0, 0.9, 2);
  s.resolve();
  EXPECT_EQ(s.winner(JointGroup::neck), 1);
  EXPECT_EQ(s.stiffness(JointGroup::neck), 0.4);
}

TEST(StiffnessArbiter, RequestsExpireEachCycle) {
  StiffnessParams p;
  p.default_stiffness[static_cast<std::size_t>(JointGroup::right_hand)] = 0.6;
  StiffnessArbiter s(p);
  s.request(JointGroup::right_hand, 1.0, 0.1, 7);
  s.resolve();
  EXPECT_EQ(s.stiffness(JointGroup::right_hand), 0.1);
  s.resolve();  // no request this cycle
  EXPECT_EQ(s.stiffness(JointGroup::right_hand), 0.6);
  EXPECT_FALSE(s.requested(JointGroup::right_hand));
  // a lower-priority request that was beaten last cycle wins when the winner stops asking
  s.request(JointGroup::right_hand, 5.0, 0.3, 1);
  s.request(JointGroup::right_hand, 1.0, 0.9, 2);
  s.resolve();
  EXPECT_EQ(s.winner(JointGroup::right_hand), 1);
  s.request(JointGroup::right_hand, 1.0, 0.9, 2);
  s.resolve();
  EXPECT_EQ(s.winner(JointGroup::right_hand), 2);
  EXPECT_EQ(s.stiffness(JointGroup::right_hand), 0.9);
}

TEST(StiffnessArbiter, RejectsInvalidRequests) {
  StiffnessArbiter s;
  EXPECT_EQ(s.request(JointGroup::right_arm, 1.0, 1.5), Status::invalid_input);
  EXPECT_EQ(s.request(JointGroup::right_arm, 1.0, -0.1), Status::invalid_input);
  EXPECT_EQ(s.request(JointGroup::right_arm, NAN, 0.5), Status::invalid_input);
  EXPECT_EQ(s.request(JointGroup::right_arm, 1.0, NAN), Status::invalid_input);
  EXPECT_EQ(s.rejectedRequests(), 4u);
  s.resolve();
  EXPECT_EQ(s.stiffness(JointGroup::right_arm), 1.0);  // nothing was accepted
  StiffnessParams bad;
  bad.default_stiffness[0] = 2.0;
  EXPECT_THROW(StiffnessArbiter{bad}, std::invalid_argument);
}

TEST(StiffnessArbiter, FillsPerJointStiffnessAndArmRequestsCoverTheWrist) {
  StiffnessArbiter s;
  s.requestArm(body::Side::left, 1.0, 0.25, 3);
  s.request(JointGroup::right_wrist, 1.0, 0.4, 4);
  s.resolve();
  std::array<double, body::kJointCount> kps;
  kps.fill(-1.0);
  s.fill(kps);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(kps[body::armBegin(body::Side::left) + i], 0.25);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(kps[body::armBegin(body::Side::right) + i], 1.0);
  EXPECT_EQ(kps[body::index(body::Joint::right_wrist_roll)], 0.4);
  EXPECT_EQ(kps[body::index(body::Joint::right_wrist_pitch)], 0.4);
  EXPECT_EQ(kps[body::index(body::Joint::neck_pitch)], 1.0);
  EXPECT_EQ(kps[body::index(body::Joint::neck_roll)], 1.0);
  // joints in no group (the head's stiff motors) are left alone
  EXPECT_EQ(kps[body::index(body::Joint::neck_pan)], -1.0);
  EXPECT_EQ(kps[body::index(body::Joint::eyelids)], -1.0);
}

TEST(StiffnessArbiter, DoesNotAllocate) {
  StiffnessArbiter s;
  std::array<double, body::kJointCount> kps{};
  test::AllocationCounter count;
  for (int t = 0; t < 100; ++t) {
    s.request(JointGroup::right_arm, t % 3, 0.01 * (t % 100), t);
    s.requestArm(body::Side::left, 1.0, 0.5, t);
    s.resolve();
    s.fill(kps);
  }
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::control

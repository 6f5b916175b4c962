// FCL self-collision on the URDF primitives: arms against the body and against each other.
#include "domo/body/self_collision.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace domo::body {
namespace {

const RobotModel& domo() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

bool hasPair(const SelfCollisionResult& r, const std::string& a, const std::string& b) {
  return std::any_of(r.colliding.begin(), r.colliding.end(), [&](const LinkPair& p) {
    return (p.name_a == a && p.name_b == b) || (p.name_a == b && p.name_b == a);
  });
}

bool anyPairWith(const SelfCollisionResult& r, const std::string& a, const std::string& prefix_b) {
  return std::any_of(r.colliding.begin(), r.colliding.end(), [&](const LinkPair& p) {
    return (p.name_a == a && p.name_b.rfind(prefix_b, 0) == 0) || (p.name_b == a && p.name_a.rfind(prefix_b, 0) == 0);
  });
}

TEST(SelfCollision, TheRestPostureIsClear) {
  SelfCollision sc(domo());
  const SelfCollisionResult r = sc.check(VecX::Zero(29));
  EXPECT_FALSE(r.inCollision()) << r.colliding.front().name_a << " - " << r.colliding.front().name_b;
  // the closest pair at rest is an arm beside the torso, about 2.5 cm apart
  EXPECT_GT(r.min_distance, 0.01);
  EXPECT_LT(r.min_distance, 0.05);
  const bool torso_arm = (r.closest.name_a == "torso" && r.closest.name_b.find("_arm") != std::string::npos) ||
                         (r.closest.name_b == "torso" && r.closest.name_a.find("_arm") != std::string::npos);
  EXPECT_TRUE(torso_arm) << r.closest.name_a << " - " << r.closest.name_b;
}

TEST(SelfCollision, AnArmFoldedIntoTheTorsoCollides) {
  SelfCollision sc(domo());
  VecX q = VecX::Zero(29);
  // right arm: elbow fully flexed and the forearm swung inward through the chest
  q[index(Joint::right_elbow_pitch)] = 1.6;
  q[index(Joint::right_shoulder_yaw)] = 1.5;
  const SelfCollisionResult r = sc.check(q);
  EXPECT_TRUE(r.inCollision());
  EXPECT_TRUE(anyPairWith(r, "torso", "right_")) << "the right arm should touch the torso";
  EXPECT_LE(r.min_distance, 0.0);
}

TEST(SelfCollision, ArmsCrossedIntoEachOtherCollide) {
  SelfCollision sc(domo());
  VecX q = VecX::Zero(29);
  // both arms raised forward to the horizontal, elbows bent 90° and the forearms swung inward
  // (shoulder yaw) until they cross in front of the chest
  for (Side s : {Side::right, Side::left}) {
    const auto a = static_cast<Eigen::Index>(armBegin(s));
    q[a + 0] = 1.5;  // shoulder pitch: forward
    q[a + 2] = 1.5;  // shoulder yaw: inward
    q[a + 3] = 1.5;  // elbow
  }
  const SelfCollisionResult r = sc.check(q);
  ASSERT_TRUE(r.inCollision());
  const bool arm_arm = std::any_of(r.colliding.begin(), r.colliding.end(), [](const LinkPair& p) {
    return (p.name_a.rfind("right_", 0) == 0 && p.name_b.rfind("left_", 0) == 0) ||
           (p.name_a.rfind("left_", 0) == 0 && p.name_b.rfind("right_", 0) == 0);
  });
  EXPECT_TRUE(arm_arm);
  EXPECT_TRUE(hasPair(r, "right_forearm", "left_forearm"));
  EXPECT_FALSE(anyPairWith(r, "torso", "right_")) << "only the arms touch each other";
  EXPECT_FALSE(anyPairWith(r, "torso", "left_"));
}

TEST(SelfCollision, AHandBroughtToTheHeadCollidesWithIt) {
  SelfCollision sc(domo());
  VecX q = VecX::Zero(29);
  q[index(Joint::right_shoulder_pitch)] = 2.0;  // arm raised forward above the shoulder
  q[index(Joint::right_shoulder_yaw)] = 0.8;    // turned inward
  q[index(Joint::right_elbow_pitch)] = 2.0;     // forearm folded back toward the face
  const SelfCollisionResult r = sc.check(q);
  EXPECT_TRUE(hasPair(r, "head_link", "right_palm"));
  EXPECT_FALSE(anyPairWith(r, "torso", "right_"));
  q[index(Joint::right_elbow_pitch)] = 0.0;  // the same arm reaching straight out clears the head
  EXPECT_FALSE(sc.check(q).inCollision());
}

TEST(SelfCollision, PairSelectionFollowsTheParams) {
  SelfCollisionParams p;
  p.arm_vs_arm = false;
  SelfCollision body_only(domo(), p);
  for (const LinkPair& lp : body_only.checkedPairs()) {
    const bool a_arm = lp.name_a.rfind("right_", 0) == 0 || lp.name_a.rfind("left_", 0) == 0;
    const bool b_arm = lp.name_b.rfind("right_", 0) == 0 || lp.name_b.rfind("left_", 0) == 0;
    EXPECT_NE(a_arm, b_arm) << lp.name_a << " - " << lp.name_b;
  }
  SelfCollision all(domo());
  EXPECT_GT(all.checkedPairs().size(), body_only.checkedPairs().size());
  // no pair inside one arm or inside the body
  for (const LinkPair& lp : all.checkedPairs()) {
    EXPECT_NE(lp.name_a.substr(0, 4), lp.name_b.substr(0, 4)) << lp.name_a << " - " << lp.name_b;
  }
  p.contact_margin = -1.0;
  EXPECT_THROW(SelfCollision(domo(), p), std::invalid_argument);
}

TEST(SelfCollision, AContactMarginFlagsNearMisses) {
  SelfCollisionParams p;
  p.contact_margin = 0.05;  // larger than the rest clearance
  SelfCollision sc(domo(), p);
  EXPECT_TRUE(sc.check(VecX::Zero(29)).inCollision());
}

TEST(SelfCollision, ChecksPrecomputedKinematics) {
  SelfCollision sc(domo());
  RobotData d(domo());
  VecX q = VecX::Zero(29);
  q[index(Joint::left_elbow_pitch)] = 1.6;
  q[index(Joint::left_shoulder_yaw)] = 1.5;
  forwardKinematics(domo(), d, q);
  const SelfCollisionResult r = sc.check(d);
  EXPECT_TRUE(anyPairWith(r, "torso", "left_"));
  EXPECT_FALSE(hasPair(r, "torso", "right_forearm"));
}

}  // namespace
}  // namespace domo::body

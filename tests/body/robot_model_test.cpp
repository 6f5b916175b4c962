// Loading data/domo.urdf: the 29 joints, chains, masses and frames (thesis ch. 4, docs/body-model.md).
#include "domo/body/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "domo/body/kinematics.hpp"

namespace domo::body {
namespace {

const RobotModel& domo() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

TEST(RobotModel, ExposesThe29ActuatedJointsInJointsHppOrder) {
  const RobotModel& m = domo();
  EXPECT_EQ(m.name(), "domo");
  ASSERT_EQ(m.actuatedCount(), 29u);
  for (std::size_t a = 0; a < kJointCount; ++a) {
    const JointInfo& j = m.joint(m.modelJoint(static_cast<Joint>(a)));
    EXPECT_EQ(j.name, kJointNames[a]);
    EXPECT_EQ(j.actuated, static_cast<int>(a));
    EXPECT_EQ(j.master, static_cast<int>(a));
    EXPECT_TRUE(j.isMovable());
  }
  int movable = 0, mimic = 0;
  for (const JointInfo& j : m.joints()) {
    movable += j.isMovable();
    mimic += j.isMimic();
  }
  // passive: per hand 3 fingers x 2 knuckles + the mirrored spread finger
  EXPECT_EQ(mimic, 2 * (3 * 2 + 1));
  EXPECT_EQ(movable, 29 + mimic);
}

TEST(RobotModel, MimicJointsFollowTheirMasters) {
  const RobotModel& m = domo();
  for (Side s : {Side::right, Side::left}) {
    const std::string p(sideName(s));
    const JointInfo& mirror = m.joint(m.jointIndex(p + "_spread_mirror"));
    EXPECT_EQ(mirror.master, static_cast<int>(handBegin(s) + 3));
    EXPECT_DOUBLE_EQ(mirror.multiplier, -1.0);
    for (int f = 0; f < 3; ++f) {
      const std::string fn = p + "_finger" + std::to_string(f);
      const JointInfo& k2 = m.joint(m.jointIndex(fn + "_knuckle2"));
      const JointInfo& k3 = m.joint(m.jointIndex(fn + "_knuckle3"));
      EXPECT_EQ(k2.master, static_cast<int>(index(*jointFromName(fn))));
      EXPECT_EQ(k3.master, k2.master);
      EXPECT_DOUBLE_EQ(k2.multiplier, 1.0);
      EXPECT_GT(k3.multiplier, 0.0);
    }
  }
}

TEST(RobotModel, EveryMovingLinkHasPositiveMassAndInertia) {
  const RobotModel& m = domo();
  for (const JointInfo& j : m.joints()) {
    if (!j.isMovable()) continue;
    const LinkInfo& l = m.link(j.child_link);
    EXPECT_GT(l.mass, 0.0) << l.name;
    EXPECT_GT(l.inertia.determinant(), 0.0) << l.name;
  }
}

TEST(RobotModel, NamedChains) {
  const RobotModel& m = domo();
  for (Side s : {Side::right, Side::left}) {
    const Chain& c = m.armChain(s);
    ASSERT_EQ(c.actuated.size(), 6u);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(c.actuated[static_cast<std::size_t>(i)], static_cast<int>(armBegin(s)) + i);
    EXPECT_EQ(m.link(c.tip_link).name, std::string(sideName(s)) + "_hand");
  }
  const Chain& hr = m.chain(kHeadRightCameraChain);
  const std::vector<int> expect = {index(Joint::neck_pan),     index(Joint::neck_pitch), index(Joint::neck_roll),
                                   index(Joint::head_roll),    index(Joint::head_pitch), index(Joint::eye_tilt),
                                   index(Joint::right_eye_pan)};
  EXPECT_EQ(hr.actuated, expect);  // the 7-DOF torso-to-camera chain of §4.5.2
  EXPECT_EQ(m.link(m.chain(kHeadLeftCameraChain).tip_link).name, "left_camera");
  EXPECT_EQ(m.chain(kHeadLeftCameraChain).actuated.back(), static_cast<int>(index(Joint::left_eye_pan)));
  try {
    m.chain("tail");
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("tail"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("right_arm"), std::string::npos);
  }
}

TEST(RobotModel, LimitsAreHumanLikeAndOrdered) {
  const RobotModel& m = domo();
  for (std::size_t a = 0; a < kJointCount; ++a) {
    const auto i = static_cast<Eigen::Index>(a);
    EXPECT_LT(m.lowerLimits()[i], m.upperLimits()[i]) << kJointNames[a];
    EXPECT_GT(m.velocityLimits()[i], 0.0) << kJointNames[a];
    EXPECT_GT(m.effortLimits()[i], 0.0) << kJointNames[a];
  }
  EXPECT_DOUBLE_EQ(m.lowerLimits()[index(Joint::right_elbow_pitch)], 0.0);  // the elbow only flexes
}

TEST(RobotModel, UnknownNamesThrow) {
  EXPECT_THROW(domo().linkIndex("tail"), std::out_of_range);
  EXPECT_THROW(domo().jointIndex("tail"), std::out_of_range);
  EXPECT_FALSE(domo().hasLink("tail"));
  EXPECT_TRUE(domo().hasLink("right_camera"));
}

}  // namespace
}  // namespace domo::body

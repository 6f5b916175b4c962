// Every malformed fixture in tests/data/urdf/ is rejected with a ModelError whose message names
// the file, the element and the problem (docs/contributing.md).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "domo/body/robot_model.hpp"

namespace domo::body {
namespace {

std::string fixture(const std::string& name) { return std::string(DOMO_TEST_DATA_DIR) + "/urdf/" + name; }

TEST(UrdfValidation, TheMinimalSkeletonLoads) {
  const RobotModel m = RobotModel::fromFile(fixture("minimal_valid.urdf"));
  EXPECT_EQ(m.name(), "domo_minimal");
  EXPECT_EQ(m.chain(kHeadLeftCameraChain).actuated.size(), 7u);
}

struct Case {
  const char* file;
  const char* element;  // must appear in the message
  const char* problem;  // must appear in the message
};

class Malformed : public ::testing::TestWithParam<Case> {};

TEST_P(Malformed, FailsNamingTheFileTheElementAndTheProblem) {
  const Case& c = GetParam();
  const std::string path = fixture(c.file);
  try {
    RobotModel::fromFile(path);
    FAIL() << c.file << " loaded";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.element), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << msg;
    EXPECT_EQ(e.file(), path);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, Malformed,
    ::testing::Values(Case{"missing_joint.urdf", "joint 'right_elbow_pitch'", "is missing"},
                      Case{"zero_axis.urdf", "joint 'neck_pan'", "<axis> is zero"},
                      Case{"nan_axis.urdf", "left_wrist_roll", "axis"},
                      Case{"negative_mass.urdf", "link 'right_arm2'", "mass> is negative"},
                      Case{"nan_mass.urdf", "left_arm3", "mass [nan] is not a float"},
                      Case{"unknown_parent.urdf", "eyelids", "parent link [skull]"},
                      Case{"missing_chain_link.urdf", "chain 'head_left_camera'",
                           "link 'left_camera', which does not exist"},
                      Case{"unknown_mimic.urdf", "joint 'right_finger2_knuckle2'", "names an unknown joint"},
                      Case{"unparsable.urdf", "XML document", "unparsable XML"},
                      Case{"massless_moving_link.urdf", "link 'neck_roll_link'", "<inertial><mass> must be > 0"},
                      Case{"unactuated_joint.urdf", "joint 'tail_wag'", "neither one of Domo's 29"}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(UrdfValidation, AMissingFileIsNamed) {
  try {
    RobotModel::fromFile("/nonexistent/domo.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/domo.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(UrdfValidation, StringSourcesUseTheirSourceName) {
  std::ifstream in(fixture("zero_axis.urdf"));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    RobotModel::fromString(ss.str(), "scenario:robot");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario:robot: joint 'neck_pan'", 0), 0u) << e.what();
  }
  EXPECT_THROW(RobotModel::fromString("", "empty"), ModelError);
  EXPECT_THROW(RobotModel::fromString("<robot name='x'></robot>", "no links"), ModelError);
}

}  // namespace
}  // namespace domo::body

// Bad-input bounds of RobotModel (docs/reliability.md "Bad input"): documents refused before
// parsing (size, nesting depth), and numbers that parse but are not a robot (non-finite or absurd
// coordinates, masses and inertias, axes whose norm overflows). Each case edits one value of
// tests/data/urdf/minimal_valid.urdf and expects a ModelError naming the element and the problem.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "../../src/body/urdf_prescan.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"

namespace domo::body {
namespace {

std::string minimal() {
  std::ifstream in(std::string(DOMO_TEST_DATA_DIR) + "/urdf/minimal_valid.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// minimal_valid.urdf with the first occurrence of `from` replaced by `to` (which must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = minimal();
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The ModelError message of loading `xml`, or "" if it loaded.
std::string loadError(const std::string& xml) {
  try {
    RobotModel::fromString(xml, "edited.urdf");
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file(), "edited.urdf");
    return e.what();
  }
  return "";
}

const std::string kRightShoulder =
    R"(<origin xyz="0 -0.2 0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)";
const std::string kArm0Inertial =
    R"(<link name="right_arm0"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>)";

std::string arm0(const std::string& mass, const std::string& inertia) {
  return R"(<link name="right_arm0"><inertial><mass value=")" + mass + R"("/><inertia )" + inertia +
         R"(/></inertial></link>)";
}
const std::string kUnitInertia = R"(ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4")";

TEST(UrdfPrescan, MeasuresTheNestingDepth) {
  using detail::xmlNestingDepth;
  EXPECT_EQ(xmlNestingDepth("<a/>", 10), 1);
  EXPECT_EQ(xmlNestingDepth("<?xml version='1.0'?><a><b><c/></b><b/></a>", 10), 3);
  // comments, CDATA, quoted '>' and '/>' are not tags
  EXPECT_EQ(xmlNestingDepth("<a><!-- <b><c><d> --><b x='>/>' y=\"<c>\"><![CDATA[<c><d>]]></b></a>", 10), 2);
  EXPECT_EQ(xmlNestingDepth("<!DOCTYPE robot><robot><link/></robot>", 10), 2);
  // stops once past the limit
  std::string deep;
  for (int i = 0; i < 1000; ++i) deep += "<a>";
  EXPECT_EQ(xmlNestingDepth(deep, 64), 65);
  EXPECT_EQ(xmlNestingDepth(deep, 5000), 1000);
  EXPECT_EQ(xmlNestingDepth(minimal(), 64), 4);  // robot > link > inertial > mass
}

TEST(UrdfPrescan, CountsAsTinyXmlParses) {
  // Found by the mutation campaign (LoaderMutation.Urdf): the first scan took any quote in a tag
  // for the start of a value and a "<?" for a declaration running to "?>", so it skipped nesting
  // that urdfdom's TinyXML does parse — and the process died of a stack overflow. TinyXML opens a
  // quoted value only after '=', and ends "<?..." and "<!..." at the first '>'.
  using detail::xmlNestingDepth;
  std::string nest;
  for (int i = 0; i < 100; ++i) nest += "<a>";
  EXPECT_EQ(xmlNestingDepth("<r><x y=1\">" + nest + "\"/></r>", 64), 65);  // an unquoted value holding a quote
  EXPECT_EQ(xmlNestingDepth("<r><x \"y\"=\"1\">" + nest + "</x></r>", 64), 65);
  EXPECT_EQ(xmlNestingDepth("<r><?pi " + nest + "?></r>", 64), 65);
  EXPECT_EQ(xmlNestingDepth("<r><!X \"" + nest + "\"></r>", 64), 65);
  // a quoted value after '=' (also after white space) is skipped whole
  EXPECT_EQ(xmlNestingDepth("<r><x y = \"" + nest + "\"/></r>", 64), 2);
  // and the document that crashed, in small: urdfdom refuses it now
  std::string xml = minimal();
  std::string deep;
  for (int i = 0; i < 40000; ++i) deep += "<a>";
  xml.insert(xml.find("<link name=\"torso\"/>"), "<x y=1\">" + deep + "\"/>");
  EXPECT_NE(loadError(xml).find("nested more than 64 deep"), std::string::npos);
}

TEST(UrdfLimits, DeeplyNestedDocumentIsRefusedBeforeParsing) {
  // 40 000 nested elements overflowed urdfdom's recursive XML parser (the process died); 30 000
  // took 9 s. Refused by the pre-scan in well under a second.
  std::string xml = minimal();
  std::string nest, close;
  for (int i = 0; i < 40000; ++i) {
    nest += "<x>";
    close += "</x>";
  }
  xml.insert(xml.find("<link name=\"torso\"/>"), nest + close);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = loadError(xml);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(msg.find("edited.urdf: XML document: refused before parsing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nested more than 64 deep"), std::string::npos) << msg;
  EXPECT_LT(s, 0.5);
  // 64 levels are allowed: the document then fails only as URDF (unknown elements are ignored)
  std::string ok = minimal();
  std::string n60, c60;
  for (int i = 0; i < 60; ++i) {
    n60 += "<x>";
    c60 += "</x>";
  }
  ok.insert(ok.find("<link name=\"torso\"/>"), n60 + c60);
  EXPECT_EQ(loadError(ok), "");
}

TEST(UrdfPrescan, FindsJointCycles) {
  using detail::urdfJointCycle;
  const std::string two =
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>"
      "<joint name='j2' type='fixed'><parent link=\"b\"/><child link = 'a'/></joint></robot>";
  EXPECT_NE(urdfJointCycle(two).find("cycle through link"), std::string::npos);
  EXPECT_EQ(urdfJointCycle(minimal()), "");
  // a tree where a link has two children is no cycle; <parent> outside a <joint> is not a joint's
  EXPECT_EQ(urdfJointCycle("<robot><joint><parent link='a'/><child link='b'/></joint>"
                           "<joint><parent link='a'/><child link='c'/></joint><x><parent link='c'/><child "
                           "link='a'/></x></robot>"),
            "");
}

TEST(UrdfLimits, JointCycleIsRefusedBeforeUrdfdom) {
  // urdfdom refuses a cycle ("No root link found") but leaks the links (1104 bytes for two links,
  // LeakSanitizer); RobotModel refuses it before urdfdom reads it.
  std::string xml = minimal();
  xml.insert(xml.find("<link name=\"torso\"/>"),
             R"(<joint name="loop" type="fixed"><parent link="right_arm1"/><child link="torso"/></joint>)");
  const std::string msg = loadError(xml);
  EXPECT_NE(msg.find("edited.urdf: XML document: refused before parsing: the joints form a cycle through link"),
            std::string::npos)
      << msg;
}

TEST(UrdfLimits, OversizedDocumentIsRefusedBeforeParsing) {
  std::string xml = minimal();
  xml.insert(xml.find("<robot"), "<!--" + std::string(UrdfLimits::max_bytes, ' ') + "-->");
  const std::string msg = loadError(xml);
  EXPECT_NE(msg.find("refused before parsing: the document is"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more than the limit of 16777216 bytes"), std::string::npos) << msg;
}

TEST(UrdfLimits, OversizedFileIsRefusedBeforeReading) {
  const std::string path = ::testing::TempDir() + "/domo_oversized.urdf";
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp(static_cast<std::streamoff>(UrdfLimits::max_bytes));  // a sparse file one byte too long
    out.put(' ');
  }
  try {
    RobotModel::fromFile(path);
    FAIL() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": XML document: refused before parsing: the file is 16777217 bytes"),
              std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

struct Garbage {
  const char* name;
  std::string from, to;
  const char* element;  // must appear in the message
  const char* problem;  // must appear in the message
};

class UrdfGarbage : public ::testing::TestWithParam<Garbage> {};

TEST_P(UrdfGarbage, IsRejectedNamingTheElement) {
  const Garbage& g = GetParam();
  const std::string msg = loadError(edited(g.from, g.to));
  EXPECT_NE(msg.find(g.element), std::string::npos) << msg;
  EXPECT_NE(msg.find(g.problem), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Values, UrdfGarbage,
    ::testing::Values(
        // coordinates near the largest double load and give NaN/inf mass matrices
        Garbage{"HugeJointOrigin", R"(<origin xyz="0 -0.2 0.4"/>)", R"(<origin xyz="0 -1e308 0.4"/>)",
                "joint 'right_shoulder_pitch'", "<origin> xyz is beyond ±1000 m"},
        Garbage{"JustBeyondTheCoordinateLimit", R"(<origin xyz="0 -0.2 0.4"/>)", R"(<origin xyz="1000.001 0 0"/>)",
                "joint 'right_shoulder_pitch'", "beyond ±1000 m"},
        Garbage{"HugeCentreOfMass", kArm0Inertial,
                R"(<link name="right_arm0"><inertial><origin xyz="1e300 0 0"/><mass value="0.1"/><inertia )" +
                    kUnitInertia + R"(/></inertial></link>)",
                "link 'right_arm0'", "<inertial><origin> xyz is beyond"},
        Garbage{
            "HugeCollisionOrigin", kArm0Inertial,
            R"(<link name="right_arm0"><inertial><mass value="0.1"/><inertia )" + kUnitInertia +
                R"(/></inertial><collision><origin xyz="0 0 -1e308"/><geometry><sphere radius="0.05"/></geometry></collision></link>)",
            "link 'right_arm0'", "<collision><origin> xyz is beyond"},
        Garbage{"HugeCollisionShape", kArm0Inertial,
                R"(<link name="right_arm0"><inertial><mass value="0.1"/><inertia )" + kUnitInertia +
                    R"(/></inertial><collision><geometry><box size="0.1 1e300 0.1"/></geometry></collision></link>)",
                "link 'right_arm0'", "<collision> geometry is larger than 1000 m"},
        Garbage{"HugeMass", kArm0Inertial, arm0("1e308", kUnitInertia), "link 'right_arm0'",
                "<inertial><mass> 1e+308 kg is above the limit"},
        Garbage{"MovingLinkWithoutInertial", kArm0Inertial, R"(<link name="right_arm0"/>)", "link 'right_arm0'",
                "moves (joint 'right_shoulder_pitch') but has no positive <inertial><mass>"},
        Garbage{"ZeroMassInertial", kArm0Inertial, arm0("0", kUnitInertia), "link 'right_arm0'",
                "<inertial><mass> must be > 0"},
        Garbage{"HugeInertia", kArm0Inertial,
                arm0("0.1", R"(ixx="1e300" ixy="0" ixz="0" iyy="1e300" iyz="0" izz="1e300")"), "link 'right_arm0'",
                "<inertia> has an element beyond"},
        // principal moments 1, 1, 3 (kg m² · 1e-4): I1 + I2 < I3 is no rigid body
        Garbage{"UnphysicalInertia", kArm0Inertial,
                arm0("0.1", R"(ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="3e-4")"), "link 'right_arm0'",
                "violate the triangle inequality"},
        Garbage{
            "HugeJointLimit", kRightShoulder,
            R"(<origin xyz="0 -0.2 0.4"/><axis xyz="0 1 0"/><limit lower="-1e300" upper="1" velocity="1" effort="1"/>)",
            "joint 'right_shoulder_pitch'", "<limit> lower/upper is beyond"},
        Garbage{
            "HugeVelocityLimit", kRightShoulder,
            R"(<origin xyz="0 -0.2 0.4"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1e300" effort="1"/>)",
            "joint 'right_shoulder_pitch'", "velocity and effort must be finite and at most"},
        Garbage{"HugeMimicMultiplier", R"(<mimic joint="right_finger0" multiplier="1"/>)",
                R"(<mimic joint="right_finger0" multiplier="1e300"/>)", "joint 'right_finger0_knuckle2'",
                "<mimic> multiplier/offset is beyond"},
        Garbage{
            "TinyAxis", kRightShoulder,
            R"(<origin xyz="0 -0.2 0.4"/><axis xyz="0 1e-12 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)",
            "joint 'right_shoulder_pitch'", "<axis> is zero"}),
    [](const ::testing::TestParamInfo<Garbage>& info) { return std::string(info.param.name); });

TEST(UrdfLimits, AnAxisWhoseNormOverflowsIsNormalisedByItsDirection) {
  // ‖(0, −1e200, 0)‖ overflows to inf: dividing by it gave the zero vector, which had passed the
  // zero-axis check and made a degenerate joint. Scaled first, it is the unit axis −y.
  const RobotModel m = RobotModel::fromString(
      edited(
          kRightShoulder,
          R"(<origin xyz="0 -0.2 0.4"/><axis xyz="0 -1e200 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)"),
      "edited.urdf");
  const Vec3& a = m.joint(m.jointIndex("right_shoulder_pitch")).axis;
  EXPECT_EQ(a, Vec3(0.0, -1.0, 0.0));
  RobotData d(m);
  VecX q = VecX::Zero(29);
  q[0] = 0.3;
  forwardKinematics(m, d, q);
  EXPECT_TRUE(computeMassMatrix(m, d).allFinite());
  EXPECT_TRUE(computeGravityTorques(m, d).allFinite());
  // and it is the mirror of the +y axis: the same joint angle turns the arm the other way
  const RobotModel plus = RobotModel::fromString(minimal(), "minimal");
  RobotData dp(plus);
  q[0] = -0.3;
  forwardKinematics(plus, dp, q);
  const int hand = m.linkIndex("right_hand");
  EXPECT_LT((linkPose(d, hand).translation() - linkPose(dp, hand).translation()).norm(), 1e-12);
}

TEST(UrdfLimits, TheShippedModelIsWithinEveryLimit) {
  const RobotModel m = RobotModel::loadDefault();
  for (const LinkInfo& l : m.links()) {
    EXPECT_LE(l.mass, UrdfLimits::max_mass) << l.name;
    EXPECT_LE(l.com.cwiseAbs().maxCoeff(), UrdfLimits::max_coordinate) << l.name;
  }
  EXPECT_GT(m.totalMass(), 0.0);
}

}  // namespace
}  // namespace domo::body

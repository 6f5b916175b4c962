// data/ros2/domo_msgs/msg/*.msg (what a ROS 2 workspace builds) and src/ports/idl/domo_msgs.idl (what
// libdomo compiles) describe the same messages: the same fields, in the same order, of the types
// rosidl maps to that IDL.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;  // (type, name) in .msg spelling

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The .msg spelling of an IDL member type, as rosidl generates IDL from .msg.
std::string msgType(std::string idl) {
  static const std::map<std::string, std::string> scalars = {
      {"double", "float64"}, {"float", "float32"}, {"boolean", "bool"}, {"string", "string"},
      {"uint8", "uint8"},    {"uint32", "uint32"}, {"int64", "int64"},  {"int32", "int32"}};
  const std::regex seq(R"(sequence<(.+)>)");
  std::smatch m;
  if (std::regex_match(idl, m, seq)) return msgType(m[1].str()) + "[]";
  if (auto it = scalars.find(idl); it != scalars.end()) return it->second;
  const std::regex ros(R"((\w+)::msg::dds_::(\w+)_)");
  if (std::regex_match(idl, m, ros)) {
    return m[1].str() == "domo_msgs" ? m[2].str() : m[1].str() + "/" + m[2].str();
  }
  return "?" + idl;
}

std::map<std::string, Fields> idlStructs(const std::string& text) {
  std::map<std::string, Fields> out;
  const std::regex st(R"(struct (\w+)_ \{([^}]*)\};)");
  const std::regex member(R"(\s*([\w:<>]+) (\w+);)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), st); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2].str();
    Fields f;
    for (auto m = std::sregex_iterator(body.begin(), body.end(), member); m != std::sregex_iterator(); ++m) {
      f.emplace_back(msgType((*m)[1].str()), (*m)[2].str());
    }
    out[(*it)[1].str()] = f;
  }
  return out;
}

Fields msgFields(const std::string& text) {
  Fields f;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream l(line);
    std::string type, name;
    if (l >> type >> name) f.emplace_back(type, name);
  }
  return f;
}

TEST(Ros2Messages, TheDomoMsgsPackageMatchesTheIdlLibdomoCompiles) {
  const std::string root = std::string(DOMO_SOURCE_DATA_DIR) + "/..";
  const auto idl = idlStructs(read(root + "/src/ports/idl/domo_msgs.idl"));
  ASSERT_EQ(idl.size(), 7u);
  for (const auto& [name, fields] : idl) {
    const Fields msg = msgFields(read(root + "/data/ros2/domo_msgs/msg/" + name + ".msg"));
    ASSERT_EQ(msg.size(), fields.size()) << name;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      EXPECT_EQ(msg[i], fields[i]) << name << " field " << i;
    }
  }
}

TEST(Ros2Messages, TheStandardMessagesHaveTheirRos2Layouts) {
  // sensor_msgs/JointState, sensor_msgs/Image, std_msgs/Header, std_msgs/String and
  // builtin_interfaces/Time as ROS 2 defines them (field order and types).
  const std::string root = std::string(DOMO_SOURCE_DATA_DIR) + "/../src/ports/idl/";
  const auto sensor = idlStructs(read(root + "sensor_msgs.idl"));
  EXPECT_EQ(sensor.at("JointState"), (Fields{{"std_msgs/Header", "header"},
                                             {"string[]", "name"},
                                             {"float64[]", "position"},
                                             {"float64[]", "velocity"},
                                             {"float64[]", "effort"}}));
  EXPECT_EQ(sensor.at("Image"), (Fields{{"std_msgs/Header", "header"},
                                        {"uint32", "height"},
                                        {"uint32", "width"},
                                        {"string", "encoding"},
                                        {"uint8", "is_bigendian"},
                                        {"uint32", "step"},
                                        {"uint8[]", "data"}}));
  const auto std_msgs = idlStructs(read(root + "std_msgs.idl"));
  EXPECT_EQ(std_msgs.at("Header"), (Fields{{"builtin_interfaces/Time", "stamp"}, {"string", "frame_id"}}));
  EXPECT_EQ(std_msgs.at("String"), (Fields{{"string", "data"}}));
  const auto time = idlStructs(read(root + "builtin_interfaces.idl"));
  EXPECT_EQ(time.at("Time"), (Fields{{"int32", "sec"}, {"uint32", "nanosec"}}));
}

}  // namespace

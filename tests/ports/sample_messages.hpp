#pragma once
// One message of every port type, made from a seed, for the ports tests and the peer process
// (the peer sends them, the test compares what arrives field by field).
#include <cstdint>
#include <string>

#include "domo/body/joints.hpp"
#include "domo/ports/messages.hpp"

namespace domo::ports::test {

inline JointState sampleJointState(int seed) {
  JointState m;
  m.count = static_cast<std::uint32_t>(body::kJointCount);
  for (std::uint32_t i = 0; i < m.count; ++i) {
    m.name[i].set(body::kJointNames[i]);
    m.position[i] = 0.01 * i + seed;
    m.velocity[i] = -0.5 * i - seed;
    m.effort[i] = 0.25 * i * i + 0.5 * seed;
  }
  return m;
}

inline JointCommands sampleJointCommands(int seed) {
  JointCommands m;
  m.count = 6;
  for (std::uint32_t i = 0; i < m.count; ++i) {
    m.name[i].set(body::kJointNames[i]);
    m.angle[i] = -1.0 + 0.1 * i + seed;
    m.stiffness[i] = 0.1 * i;
    m.bias_torque[i] = 0.5 - 0.2 * i;
    m.mode[i] = static_cast<std::uint8_t>(i % 2);
  }
  return m;
}

inline SesTargets sampleSesTargets(int seed) {
  SesTargets m;
  m.count = 3;
  const char* labels[] = {"face", "bottle", "hand"};
  for (std::uint32_t i = 0; i < m.count; ++i) {
    SesTarget& t = m.targets[i];
    t.id = 100 + i + static_cast<std::uint32_t>(seed);
    t.label.set(labels[i]);
    t.theta = 0.3 * i - 0.2;
    t.phi = -0.1 * i;
    t.r = 0.5 + i;
    t.weight = 1.0 / (1.0 + i);
  }
  return m;
}

inline CameraFrameInfo sampleCameraFrame(int seed) {
  CameraFrameInfo m;
  m.index = 1000 + seed;
  m.eye = 1;
  m.width = 320;
  m.height = 240;
  m.fx = 300.5;
  m.fy = 301.25;
  m.cx = 160.0;
  m.cy = 119.5;
  m.position = {0.1, -0.2, 1.3};
  m.orientation = {0.0, 0.6, 0.0, 0.8};
  m.frame_id.set("left_eye");
  return m;
}

inline Image sampleImage(int seed) {
  Image m;
  m.width = 320;
  m.height = 240;
  m.step = 320 * 3;
  m.encoding.set("bgr8");
  m.frame_id.set("right_eye");
  for (std::uint32_t i = 0; i < m.step * m.height; ++i) m.data[i] = static_cast<std::uint8_t>((i * 7 + seed) & 0xFF);
  return m;
}

inline SkillStatus sampleSkillStatus(int seed) {
  SkillStatus m;
  m.skill.set("AssistedGrasp");
  m.stage.set("Detect");
  m.stage_index = static_cast<std::uint8_t>(4 + seed % 2);
  m.active = true;
  m.outcome = 0;
  return m;
}

inline TraceLine sampleTraceLine(int seed) {
  TraceLine m;
  m.text.set(R"({"cycle":)" + std::to_string(200 + seed) +
             R"(,"t":2,"event":"ownership","arbitrator":"MotorArb","from":"SeekLight","to":"AvoidLight"})");
  return m;
}

inline SpeechCommand sampleSpeechCommand(int seed) {
  SpeechCommand m;
  m.command.set("take");
  m.text.set("domo take this " + std::to_string(seed));
  m.confidence = 0.875f;
  return m;
}

}  // namespace domo::ports::test

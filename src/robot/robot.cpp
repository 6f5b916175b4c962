#include "domo/robot/robot.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/robot/camera_frame.hpp"

namespace domo::robot {

std::string_view name(Resource r) noexcept {
  switch (r) {
    case Resource::right_arm: return "RightArm";
    case Resource::left_arm: return "LeftArm";
    case Resource::right_hand: return "RightHand";
    case Resource::left_hand: return "LeftHand";
    case Resource::head: return "Head";
    case Resource::voice: return "Voice";
  }
  return "unknown";
}

CommandLimits CommandLimits::fromModel(const body::RobotModel& model) {
  CommandLimits l;
  const VecX& lo = model.lowerLimits();
  const VecX& hi = model.upperLimits();
  const VecX& effort = model.effortLimits();
  if (lo.size() != static_cast<Eigen::Index>(kJointCount) || hi.size() != lo.size() || effort.size() != lo.size()) {
    throw std::invalid_argument("CommandLimits::fromModel: the robot model does not have Domo's 29 joints");
  }
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    // Continuous joints have infinite limits; commands must still be finite, so bound them by ±π·8.
    l.angle_min[i] = std::isfinite(lo[i]) ? lo[i] : -8 * kPi;
    l.angle_max[i] = std::isfinite(hi[i]) ? hi[i] : 8 * kPi;
    if (effort[i] > 0.0 && std::isfinite(effort[i])) l.max_bias_torque[i] = effort[i];
  }
  l.validate();
  return l;
}

void CommandLimits::validate() const {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const std::string joint(body::kJointNames[i]);
    if (!std::isfinite(angle_min[k]) || !std::isfinite(angle_max[k])) {
      throw std::invalid_argument("CommandLimits: angle limits of joint " + joint + " are not finite");
    }
    if (angle_min[k] > angle_max[k]) {
      throw std::invalid_argument("CommandLimits: joint " + joint + " has angle_min " + std::to_string(angle_min[k]) +
                                  " > angle_max " + std::to_string(angle_max[k]));
    }
    if (!(max_bias_torque[k] >= 0.0) || !std::isfinite(max_bias_torque[k])) {
      throw std::invalid_argument("CommandLimits: max_bias_torque of joint " + joint + " must be finite and >= 0");
    }
  }
}

CommandCheck checkCommand(Joint j, const JointCommand& c, const CommandLimits& limits) noexcept {
  const auto i = static_cast<Eigen::Index>(body::index(j));
  const int joint = static_cast<int>(i);
  auto bad = [joint](std::string_view problem) { return CommandCheck{Status::invalid_input, joint, problem}; };
  if (c.mode != JointMode::angle && c.mode != JointMode::zero_force) return bad("unknown mode");
  if (!std::isfinite(c.angle)) return bad("angle is not finite");
  if (!std::isfinite(c.stiffness)) return bad("stiffness is not finite");
  if (!std::isfinite(c.bias_torque)) return bad("bias torque is not finite");
  if (c.angle < limits.angle_min[i] || c.angle > limits.angle_max[i]) return bad("angle outside the joint limits");
  if (c.stiffness < 0.0 || c.stiffness > 1.0) return bad("stiffness Kps outside [0, 1]");
  if (std::abs(c.bias_torque) > limits.max_bias_torque[i]) return bad("bias torque above the joint's limit");
  return CommandCheck{};
}

CommandCheck checkCommand(const RobotCommand& cmd, const CommandLimits& limits) noexcept {
  if (cmd.mask >> kJointCount) return CommandCheck{Status::invalid_input, -1, "mask names joints beyond the 29"};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!((cmd.mask >> i) & 1u)) continue;
    const CommandCheck c = checkCommand(static_cast<Joint>(i), cmd.joints[i], limits);
    if (!c.ok()) return c;
  }
  return CommandCheck{};
}

Robot::Robot(const CommandLimits& limits) : limits_(limits) { limits_.validate(); }
Robot::~Robot() = default;

Status Robot::readState(RobotState& out) noexcept {
  const Status s = doReadState(out);
  if (s != Status::ok && s != Status::stale) return s;
  if (!out.angle.allFinite() || !out.velocity.allFinite() || !out.torque.allFinite() || !out.head_gyro.allFinite() ||
      !std::isfinite(out.stamp)) {
    return Status::invalid_input;
  }
  return s;
}

CommandCheck Robot::command(const RobotCommand& cmd) noexcept {
  const CommandCheck c = checkCommand(cmd, limits_);
  if (!c.ok()) {
    ++rejected_;
    last_rejection_ = c;
    return c;  // never forwarded
  }
  if (cmd.mask == 0) return c;
  const Status s = doCommand(cmd);
  ++sent_;
  return CommandCheck{s, -1, s == Status::ok ? std::string_view{} : std::string_view{"the robot refused the command"}};
}

Status Robot::grabFrame(Eye eye, CameraFrame& out) { return doGrabFrame(eye, out); }

Status Robot::grabStereo(StereoFrame& out) { return doGrabStereo(out); }

Status Robot::readAudio(AudioChunk& out) noexcept {
  out.count = 0;
  const Status s = doReadAudio(out);
  if (out.count > AudioChunk::kCapacity) {
    out.count = 0;
    return Status::invalid_input;
  }
  return s;
}

Status Robot::say(std::string_view utterance) noexcept {
  if (utterance.empty()) return Status::invalid_input;
  return doSay(utterance);
}

Status Robot::doGrabFrame(Eye, CameraFrame&) { return Status::no_estimate; }

Status Robot::doGrabStereo(StereoFrame& out) {
  const Status r = doGrabFrame(Eye::right, out.right);
  if (r != Status::ok) return r;
  return doGrabFrame(Eye::left, out.left);
}

Status Robot::doReadAudio(AudioChunk&) noexcept { return Status::no_estimate; }

Status Robot::doSay(std::string_view) noexcept { return Status::no_estimate; }

}  // namespace domo::robot

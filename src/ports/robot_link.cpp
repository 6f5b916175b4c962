// RobotServer and RemoteRobot: the robot interface over ports (docs/ports.md).
#include "domo/ports/robot_link.hpp"

#include <array>
#include <optional>

namespace domo::ports {
namespace {

using body::kJointCount;
using body::kJointNames;

/// The Domo joint a name denotes (the index in joints.hpp order).
std::optional<std::size_t> jointIndex(const JointName& n, std::size_t hint) noexcept {
  const std::string_view v = n.view();
  if (hint < kJointCount && kJointNames[hint] == v) return hint;  // the usual order: one comparison
  if (const auto j = body::jointFromName(v)) return body::index(*j);
  return std::nullopt;
}

}  // namespace

void toJointState(const robot::RobotState& s, JointState& out) noexcept {
  out.count = static_cast<std::uint32_t>(kJointCount);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    out.name[i].set(kJointNames[i]);
    out.position[i] = s.angle[k];
    out.velocity[i] = s.velocity[k];
    out.effort[i] = s.torque[k];
  }
}

bool fromJointState(const JointState& m, robot::RobotState& out) noexcept {
  if (m.count != kJointCount) return false;
  std::array<std::size_t, kJointCount> at{};
  std::array<bool, kJointCount> seen{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto j = jointIndex(m.name[i], i);
    if (!j || seen[*j]) return false;
    seen[*j] = true;
    at[i] = *j;
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(at[i]);
    out.angle[k] = m.position[i];
    out.velocity[k] = m.velocity[i];
    out.torque[k] = m.effort[i];
  }
  return true;
}

void toJointCommands(const robot::RobotCommand& c, JointCommands& out) noexcept {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!((c.mask >> i) & 1u)) continue;
    const robot::JointCommand& j = c.joints[i];
    out.name[n].set(kJointNames[i]);
    out.angle[n] = j.angle;
    out.stiffness[n] = j.stiffness;
    out.bias_torque[n] = j.bias_torque;
    out.mode[n] = static_cast<std::uint8_t>(j.mode);
    ++n;
  }
  out.count = n;
}

bool fromJointCommands(const JointCommands& m, robot::RobotCommand& out) noexcept {
  if (m.count > kJointCount) return false;
  robot::RobotCommand c;
  for (std::uint32_t i = 0; i < m.count; ++i) {
    const auto j = jointIndex(m.name[i], kJointCount);
    if (!j || ((c.mask >> *j) & 1u) || m.mode[i] > 1) return false;
    c.joints[*j] = robot::JointCommand{m.angle[i], m.stiffness[i], m.bias_torque[i],
                                       m.mode[i] == 0 ? robot::JointMode::angle : robot::JointMode::zero_force};
    c.mask |= 1u << *j;
  }
  out = c;
  return true;
}

// --- RobotServer ---------------------------------------------------------------------------------

RobotServer::RobotServer(robot::Robot& robot, slate::Transport& transport, const RobotLinkTopics& topics)
    : robot_(robot),
      state_out_(std::make_unique<slate::OutPort<JointState>>(transport, topics.state)),
      commands_in_(std::make_unique<slate::InPort<JointCommands>>(transport, topics.commands, 8)),
      state_(std::make_unique<robot::RobotState>()),
      js_(std::make_unique<JointState>()),
      jc_(std::make_unique<JointCommands>()),
      cmd_(std::make_unique<robot::RobotCommand>()) {}

RobotServer::~RobotServer() = default;

void RobotServer::step() noexcept {
  while (commands_in_->receive(*jc_)) {
    if (!fromJointCommands(*jc_, *cmd_) || !robot_.command(*cmd_).ok()) {
      ++refused_;
    } else {
      ++applied_;
    }
  }
  if (robot_.readState(*state_) == Status::ok) {
    toJointState(*state_, *js_);
    state_out_->send(*js_, stampNs(state_->stamp));
    ++published_;
  }
}

slate::PortLink RobotServer::commandLink() const noexcept { return commands_in_->link(); }

// --- RemoteRobot ---------------------------------------------------------------------------------

RemoteRobot::RemoteRobot(slate::Transport& transport, const RobotLinkTopics& topics, const robot::CommandLimits& limits)
    : Robot(limits),
      state_in_(std::make_unique<slate::InPort<JointState>>(transport, topics.state, 1)),
      commands_out_(std::make_unique<slate::OutPort<JointCommands>>(transport, topics.commands)),
      js_(std::make_unique<JointState>()),
      jc_(std::make_unique<JointCommands>()),
      last_(std::make_unique<robot::RobotState>()) {}

RemoteRobot::~RemoteRobot() = default;

slate::PortLink RemoteRobot::stateLink() const noexcept { return state_in_->link(); }

Status RemoteRobot::doReadState(robot::RobotState& out) noexcept {
  bool fresh = false;
  while (state_in_->receive(*js_)) {
    if (fromJointState(*js_, *last_)) {
      last_->stamp = 1e-9 * static_cast<double>(state_in_->lastStampNs());
      ++last_->sequence;
      fresh = true;
      have_ = true;
    } else {
      ++malformed_;
    }
  }
  if (!have_) return Status::no_estimate;
  out = *last_;
  return fresh ? Status::ok : Status::stale;
}

Status RemoteRobot::doCommand(const robot::RobotCommand& cmd) noexcept {
  toJointCommands(cmd, *jc_);
  const std::int64_t stamp = have_ ? stampNs(last_->stamp) : 0;
  return commands_out_->send(*jc_, stamp) ? Status::ok : Status::invalid_input;
}

}  // namespace domo::ports

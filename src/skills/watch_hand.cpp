// WatchHand (thesis Appendix A 38, §6.3.1, §9.5.4): the gaze servoed to the hand frame {H}.
#include "domo/skills/watch_hand.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/body/joints.hpp"

namespace domo::skills {

void WatchHandParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("WatchHandParams.") + f + ": " + why);
  };
  if (period_ms <= 0) bad("period_ms", "must be > 0");
  if (!std::isfinite(fixed_priority)) bad("fixed_priority", "must be finite");
  if (!point_H.allFinite()) bad("point_H", "must be finite");
  if (!(centre_tolerance > 0.0 && centre_tolerance < 0.5)) bad("centre_tolerance", "must be in (0, 0.5)");
  if (!(head_stiffness >= 0.0 && head_stiffness <= 1.0)) bad("head_stiffness", "must be in [0, 1]");
  if (!(max_lead >= 0.0 && std::isfinite(max_lead))) bad("max_lead", "must be finite and >= 0");
}

WatchHand::WatchHand(slate::Process& p, robot::RobotBridge& bridge, const kinematics::ArmKit& arm,
                     const WatchHandParams& params)
    : Module(p, (params.validate(), "WatchHand." + std::string(body::sideName(arm.side())))),
      params_(params),
      bridge_(bridge),
      arm_(arm.arm()),
      side_(arm.side()),
      head_(bridge.claimHead(*this, params.fixed_priority)),
      controller_(arm.model(), params.head) {
  status_wire_ = &p.wire<WatchHandStatus>(name() + ".Status");
  status_ = writes(*status_wire_);
  point_wire_ = &p.wire<Stamped<Vec3>>(name() + ".Point");
  point_ = reads(*point_wire_);
  const auto h = static_cast<Eigen::Index>(body::kHeadBegin);
  lower_ = arm.model().lowerLimits().segment<9>(h);
  upper_ = arm.model().upperLimits().segment<9>(h);
  addThread("gaze", params_.period_ms, [this] { update(); });
}

void WatchHand::idle() noexcept {
  release(bridge_.arbitrator(robot::Resource::head));
  s_.active = false;
  s_.centred = false;
  status_.write(s_);
}

void WatchHand::update() noexcept {
  // Acts while a skill raised it in the last arbitration (§6.3.1: "if it has the highest dynamic
  // priority"); a stale or invalid joint state commands nothing.
  if (!bridge_.arbitrator(robot::Resource::head).wasRaised(id()) || bridge_.stateStatus() != Status::ok) {
    idle();
    return;
  }
  const robot::RobotState& state = bridge_.state();
  const body::ArmModel::ArmVec q_arm = state.angle.segment<6>(static_cast<Eigen::Index>(body::armBegin(side_)));
  const kinematics::HeadVec q = state.angle.segment<9>(static_cast<Eigen::Index>(body::kHeadBegin));
  if (!q_arm.allFinite() || !q.allFinite()) {
    idle();
    return;
  }
  // The hand frame {H} in {W} by forward kinematics of the measured joint angles (body model).
  const Stamped<Vec3>& point = *point_;
  const Vec3 point_H = point.ok() && point.value.allFinite() ? point.value : params_.point_H;
  s_.target_W = arm_.handPose(q_arm) * point_H;
  const double dt = params_.period_ms * 1e-3;
  const kinematics::GazeCommand g = controller_.step(q, s_.target_W, dt);
  if (!s_.active) command_ = q;  // the command starts from the posture the head is in
  for (std::size_t i = 0; i < body::kHeadDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!g.ok() || !g.commanded[i]) {
      command_[k] = q[k];
      continue;
    }
    // θ_cmd += θ̇ dt (§4.5.2's velocity loop), kept within max_lead of the measured angle and the limits.
    const double next = std::clamp(command_[k] + g.velocity[k] * dt, q[k] - params_.max_lead, q[k] + params_.max_lead);
    command_[k] = std::clamp(next, lower_[k], upper_[k]);
  }
  Vec2 r, l;
  const bool in_front = controller_.project(q, s_.target_W, r, l);
  s_.error_px = in_front ? r : Vec2::Zero();
  s_.centred = in_front && r.norm() < params_.centre_tolerance * params_.head.image_width;
  if (!s_.active) ++s_.activations;
  s_.active = true;
  robot::HeadCommand cmd{};
  for (std::size_t i = 0; i < body::kHeadDof; ++i) {
    double a = command_[static_cast<Eigen::Index>(i)];
    if (i == body::kHeadDof - 1 || i == 2 || i == 3) a = 0.0;  // eyelids open, neck and head roll level
    cmd.joints[i] = robot::JointCommand{a, params_.head_stiffness, 0.0, robot::JointMode::angle};
  }
  head_.write(cmd);
  status_.write(s_);
}

}  // namespace domo::skills

#include "domo/sim/robot_script.hpp"

#include <algorithm>
#include <cmath>

#include "domo/body/joints.hpp"
#include "domo/sim/sim_robot.hpp"
#include "person_model.hpp"

namespace domo::sim {

using actuation::JointCommand;
using actuation::JointMode;
using body::Joint;

RobotScript::RobotScript(const SimRobot& robot, std::vector<RobotAction> actions, const RobotScriptParams& params)
    : params_(params), actions_(std::move(actions)) {
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const double q = robot.measurements()[j].angle;
    const Joint joint = static_cast<Joint>(j);
    from_[j] = target_[j] = q;
    double kps = params_.head_stiffness;
    if (body::isArm(joint)) kps = params_.arm_stiffness;
    if (body::isHand(joint)) kps = params_.hand_stiffness;
    commands_[j] = JointCommand{q, kps, 0.0, JointMode::angle};
  }
}

std::string RobotScript::currentAction() const {
  return done() ? std::string("done") : toString(actions_[index_].type);
}

void RobotScript::lookAt(const Vec3& p) {
  // Neck pan toward the point; the elevation is shared between head pitch and eye tilt; the eye
  // pans converge on the point (the eyes are 0.1 m apart).
  const Vec3 neck(0.0, 0.0, 0.46);
  const Vec3 eyes(0.095, 0.0, 0.66);
  const double pan = std::atan2(p.y() - neck.y(), p.x() - neck.x());
  const double horizontal = std::hypot(p.x() - neck.x(), p.y() - neck.y());
  const double elevation = std::atan2(p.z() - eyes.z(), std::max(0.05, horizontal - eyes.x()));
  const double head_pitch = std::clamp(-0.5 * elevation, -0.6, 0.6);  // +pitch tilts the head down
  const double eye_tilt = std::clamp(-elevation - head_pitch, -0.6, 0.6);
  const double dist = std::max(0.2, (p - eyes).norm());
  const double verge = std::atan2(0.05, dist);
  target_[body::index(Joint::neck_pan)] = std::clamp(pan, -1.4, 1.4);
  target_[body::index(Joint::head_pitch)] = head_pitch;
  target_[body::index(Joint::eye_tilt)] = eye_tilt;
  target_[body::index(Joint::right_eye_pan)] = verge;
  target_[body::index(Joint::left_eye_pan)] = -verge;
  for (Joint j : {Joint::neck_pan, Joint::head_pitch, Joint::eye_tilt, Joint::right_eye_pan, Joint::left_eye_pan}) {
    // The DSP's speed limit shapes the motion; the command jumps to the target.
    commands_[body::index(j)].angle = target_[body::index(j)];
    from_[body::index(j)] = target_[body::index(j)];
  }
}

void RobotScript::start(SimRobot& robot, double t) {
  started_ = true;
  start_time_ = t;
  const RobotAction& a = actions_[index_];
  switch (a.type) {
    case RobotAction::Type::posture:
      for (std::size_t j = 0; j < body::kJointCount; ++j) from_[j] = commands_[j].angle;
      for (const auto& [name, angle] : a.joints) {
        const auto joint = body::jointFromName(name);
        if (!joint) continue;
        target_[body::index(*joint)] = angle;
        commands_[body::index(*joint)].stiffness = a.stiffness;
      }
      break;
    case RobotAction::Type::hand: {
      const body::Side side = a.side == "left" ? body::Side::left : body::Side::right;
      const std::size_t b = body::handBegin(side);
      const bool close = a.grip == "close";
      for (std::size_t k = 0; k < 3; ++k) {
        // Closing: drive the knuckles toward their limit with a bias torque (a power grasp).
        commands_[b + k] =
            JointCommand{close ? 1.4 : 0.0, params_.hand_stiffness, close ? a.torque : 0.0, JointMode::angle};
        from_[b + k] = target_[b + k] = commands_[b + k].angle;
      }
      break;
    }
    case RobotAction::Type::look_at: lookAt(a.position); break;
    default: break;
  }
  (void)robot;
}

void RobotScript::update(SimRobot& robot) {
  const double t = robot.time();
  while (!done()) {
    const RobotAction& a = actions_[index_];
    if (!started_) {
      if (a.at && t < *a.at) break;
      start(robot, t);
    }
    const double ta = t - start_time_;
    bool finished = false;
    switch (a.type) {
      case RobotAction::Type::posture: {
        const double s = detail::minimumJerk(a.duration > 0 ? ta / a.duration : 1.0);
        for (const auto& [name, angle] : a.joints) {
          const auto joint = body::jointFromName(name);
          if (!joint) continue;
          const std::size_t j = body::index(*joint);
          commands_[j].angle = from_[j] + s * (target_[j] - from_[j]);
          commands_[j].mode = JointMode::angle;
        }
        finished = ta >= a.duration;
        break;
      }
      case RobotAction::Type::hand:
      case RobotAction::Type::look_at: finished = true; break;
      case RobotAction::Type::wait: finished = ta >= a.duration; break;
      case RobotAction::Type::wait_grasp: {
        const body::Side side = a.side == "left" ? body::Side::left : body::Side::right;
        const Vec3 g = robot.graspPoint(side);
        for (const ObjectSpec& o : robot.scenario().objects) {
          const Vec3 p = robot.objectPose(o.name).translation();
          if ((p - g).norm() < params_.grasp_distance && robot.objectVelocity(o.name).norm() < params_.grasp_speed) {
            finished = true;
          }
        }
        if (!finished && ta >= a.timeout) {
          finished = true;
          ++timeouts_;
        }
        break;
      }
    }
    if (!finished) break;
    ++index_;
    started_ = false;
  }
  robot.setCommands(commands_);
}

}  // namespace domo::sim

// PersonTouch (thesis §5.3.1, Fig. 5-3) with scripted perception; see person_touch_demo.hpp.
#include "domo/robot/person_touch_demo.hpp"

#include <algorithm>
#include <cmath>

namespace domo::robot::demo {

namespace {

using body::Joint;
using slate::Fsa;
using slate::Module;
using slate::Process;
using slate::Reader;
using slate::Stage;
using slate::StageResult;
using slate::Writer;

constexpr double kQuantum = 0.01;  // s: every thread below runs each 10 ms quantum

double stepToward(double from, double to, double max_step) noexcept {
  return from + std::clamp(to - from, -max_step, max_step);
}

JointCommand angleCommand(double angle, double stiffness) noexcept {
  JointCommand c;
  c.angle = angle;
  c.stiffness = stiffness;
  c.mode = JointMode::angle;
  return c;
}

/// Sees the scripted person when the gaze (neck pan) is within the field of view.
class PersonDetect final : public Module {
 public:
  PersonDetect(Process& p, RobotBridge& bridge, slate::Wire<Face>& face, const PersonScript& person,
               const PersonTouchParams& params)
      : Module(p, "PersonDetect"), bridge_(bridge), face_(writes(face)), person_(person), params_(params) {
    addThread("detect", 30, [this] {  // ~30 Hz, the rate of face detection (§8.1.2)
      const double gaze = bridge_.state().angle[static_cast<Eigen::Index>(body::index(Joint::neck_pan))];
      const bool visible =
          person_.visitAt(now()) != nullptr && std::abs(gaze - person_.azimuth) <= params_.fov_half_angle;
      face_.write(Face{visible, visible ? person_.azimuth : 0.0});
    });
  }

 private:
  RobotBridge& bridge_;
  Writer<Face> face_;
  PersonScript person_;
  PersonTouchParams params_;
};

/// Commands the neck pan toward a target at a bounded speed; the other head joints stay at zero.
HeadCommand headToward(double current_pan, double target_pan, double speed) noexcept {
  HeadCommand h;
  for (auto& j : h.joints) j = angleCommand(0.0, 1.0);
  h.joints[0].angle = stepToward(current_pan, target_pan, speed * kQuantum);  // neck_pan is the first head joint
  return h;
}

/// Tracks a detected face, otherwise scans the room (§8.1.3).
class PersonSeek final : public Module {
 public:
  PersonSeek(Process& p, RobotBridge& bridge, slate::Wire<Face>& face, const PersonTouchParams& params)
      : Module(p, "PersonSeek"),
        bridge_(bridge),
        face_(reads(face)),
        params_(params),
        head_(bridge.claimHead(*this, 1.0)) {
    addThread("gaze", 10, [this] {
      const double target = face_->present
                                ? face_->azimuth
                                : params_.scan_amplitude * std::sin(2.0 * kPi * params_.scan_frequency * now());
      const double pan = bridge_.state().angle[static_cast<Eigen::Index>(body::index(Joint::neck_pan))];
      head_.write(headToward(pan, target, params_.head_speed));
    });
  }

 private:
  RobotBridge& bridge_;
  Reader<Face> face_;
  PersonTouchParams params_;
  Writer<HeadCommand> head_;
};

/// Looks straight ahead; owns the head unless PersonSeek's priority is raised.
class IdleGaze final : public Module {
 public:
  IdleGaze(Process& p, RobotBridge& bridge, const PersonTouchParams& params)
      : Module(p, "IdleGaze"), bridge_(bridge), params_(params), head_(bridge.claimHead(*this, 1.5)) {
    addThread("ahead", 10, [this] {
      const double pan = bridge_.state().angle[static_cast<Eigen::Index>(body::index(Joint::neck_pan))];
      head_.write(headToward(pan, 0.0, params_.head_speed));
    });
  }

 private:
  RobotBridge& bridge_;
  PersonTouchParams params_;
  Writer<HeadCommand> head_;
};

/// Contact when the right shoulder pitch SEA senses more than the threshold torque.
class ContactDetect final : public Module {
 public:
  ContactDetect(Process& p, RobotBridge& bridge, slate::Wire<bool>& contact, const PersonTouchParams& params)
      : Module(p, "ContactDetect"), bridge_(bridge), contact_(writes(contact)), params_(params) {
    addThread("detect", 10, [this] {
      const double tau = bridge_.state().torque[static_cast<Eigen::Index>(body::index(Joint::right_shoulder_pitch))];
      contact_.write(std::abs(tau) > params_.contact_torque);
    });
  }

 private:
  RobotBridge& bridge_;
  Writer<bool> contact_;
  PersonTouchParams params_;
};

ArmCommand armToward(const RobotState& s, const std::array<double, 6>& target, double speed,
                     double stiffness) noexcept {
  ArmCommand a;
  for (std::size_t k = 0; k < 6; ++k) {
    const double current = s.angle[static_cast<Eigen::Index>(body::armBegin(body::Side::right) + k)];
    a.joints[k] = angleCommand(stepToward(current, target[k], speed * kQuantum), stiffness);
  }
  return a;
}

bool armAt(const RobotState& s, const std::array<double, 6>& target, double tolerance) noexcept {
  for (std::size_t k = 0; k < 6; ++k) {
    if (std::abs(s.angle[static_cast<Eigen::Index>(body::armBegin(body::Side::right) + k)] - target[k]) > tolerance) {
      return false;
    }
  }
  return true;
}

/// Holds the right arm at its side (RetractArm's posture); the next-highest arm module.
class ArmRest final : public Module {
 public:
  ArmRest(Process& p, RobotBridge& bridge, const PersonTouchParams& params)
      : Module(p, "ArmRest"), bridge_(bridge), params_(params), arm_(bridge.claimArm(*this, body::Side::right, 1.0)) {
    addThread("hold", 10,
              [this] { arm_.write(armToward(bridge_.state(), params_.rest_posture, params_.reach_speed, 0.6)); });
  }

 private:
  RobotBridge& bridge_;
  PersonTouchParams params_;
  Writer<ArmCommand> arm_;
};

slate::ManualSkillParams touchSkillParams(const PersonTouchParams& p) {
  slate::ManualSkillParams s;
  // "If ContactDetect is not signalled, the module reverts"
  s.timeout_ms[static_cast<std::size_t>(Stage::success)] = p.contact_timeout_ms;
  return s;
}

/// The manual skill of Fig. 5-3.
class PersonTouch final : public slate::ManualSkill {
 public:
  PersonTouch(Process& p, RobotBridge& bridge, slate::Wire<Face>& face, slate::Wire<bool>& contact, const Module& seek,
              const PersonTouchParams& params)
      : ManualSkill(p, "PersonTouch", touchSkillParams(params)),
        bridge_(bridge),
        face_(reads(face)),
        contact_(reads(contact)),
        seek_(raises(bridge.arbitrator(Resource::head), seek, params.seek_boost, "keep the person in view")),
        params_(params),
        arm_(writes(bridge.armWire(body::Side::right))) {
    needs(bridge.arbitrator(Resource::right_arm), 2.0);
    // Step 2 of §5.3.1, kept up while the skill is active: PersonSeek keeps the person in view.
    addThread("activate", 10, [this] {
      if (stage() != Stage::wait) seek_.raise();
    });
  }

  bool activated() override { return !finished_; }
  bool ready() override { return face_->present; }  // step 1: only act when PersonDetect signals a person

  StageResult detect() override {
    target_ = params_.reach_posture;
    target_[2] = std::clamp(face_->azimuth, -0.8, 0.8);  // shoulder yaw toward the person
    return StageResult::done();
  }
  StageResult control() override {  // PersonReach: steps 3-4, the action goes to the arm's wire
    arm_.write(armToward(bridge_.state(), target_, params_.reach_speed, params_.reach_stiffness));
    return armAt(bridge_.state(), target_, params_.reach_tolerance) ? StageResult::done() : StageResult::running();
  }
  StageResult success() override {  // ContactDetect, then RetractArm
    if (*contact_) touched_ = true;
    if (!touched_) {
      arm_.write(armToward(bridge_.state(), target_, params_.reach_speed, params_.reach_stiffness));
      return StageResult::running();
    }
    arm_.write(armToward(bridge_.state(), params_.rest_posture, params_.reach_speed, 0.6));
    return armAt(bridge_.state(), params_.rest_posture, params_.reach_tolerance) ? StageResult::done()
                                                                                 : StageResult::running();
  }
  void onEnter(Stage s) override {
    if (s == Stage::ready) touched_ = false;
  }
  void onFinished(bool succeeded) override { finished_ = succeeded; }

 private:
  RobotBridge& bridge_;
  Reader<Face> face_;
  Reader<bool> contact_;
  slate::Raise seek_;  // PersonSeek on the head
  PersonTouchParams params_;
  Writer<ArmCommand> arm_;
  std::array<double, 6> target_{};
  bool touched_ = false;
  bool finished_ = false;
};

}  // namespace

PersonTouchDemo PersonTouchDemo::declare(slate::Process& p, RobotBridge& bridge, const PersonScript& person,
                                         const PersonTouchParams& params) {
  slate::Wire<Face>& face = p.wire<Face>("PersonDetect:Face");
  slate::Wire<bool>& contact = p.wire<bool>("ContactDetect:Contact", false);
  Module& detect = p.add<PersonDetect>(bridge, face, person, params);
  Module& seek = p.add<PersonSeek>(bridge, face, params);
  Module& idle = p.add<IdleGaze>(bridge, params);
  Module& contact_detect = p.add<ContactDetect>(bridge, contact, params);
  Module& rest = p.add<ArmRest>(bridge, params);
  auto& touch = p.add<PersonTouch>(bridge, face, contact, seek, params);
  return PersonTouchDemo{face, contact, detect, seek, idle, contact_detect, rest, touch};
}

void TouchTorque::operator()(double t, const RobotState& state, JointVector& torque) noexcept {
  const auto pitch = static_cast<Eigen::Index>(body::index(Joint::right_shoulder_pitch));
  const bool held_out = state.angle[pitch] < 0.5 * params_.reach_posture[0];
  const PersonScript::Visit* v = person_.visitAt(t);
  if (!held_out || !v) {
    held_out_since_ = -1.0;
    return;
  }
  if (held_out_since_ < 0.0) held_out_since_ = t;
  if (v->touches && t - held_out_since_ >= person_.touch_delay) torque[pitch] += 2.0 * params_.contact_torque;
}

}  // namespace domo::robot::demo

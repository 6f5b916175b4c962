// BimanualServo on both arms as a Slate module (bimanual_servo_module.hpp).
#include "domo/skills/bimanual_servo_module.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "domo/control/arm_command.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/surface_test.hpp"  // withinLimits

namespace domo::skills {

const char* toString(BimanualPhase p) noexcept {
  switch (p) {
    case BimanualPhase::idle: return "idle";
    case BimanualPhase::squeezing: return "squeezing";
    case BimanualPhase::holding: return "holding";
    case BimanualPhase::lost: return "lost";
    case BimanualPhase::opening: return "opening";
    case BimanualPhase::failed: return "failed";
  }
  return "unknown";
}

void BimanualServoModuleParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("BimanualServoModuleParams.") + f + ": " + why);
  };
  if (!(wrist_stiffness >= 0.0 && wrist_stiffness <= 1.0)) bad("wrist_stiffness", "must be in [0, 1]");
  if (!(stiffness_priority > 0.0) || !std::isfinite(stiffness_priority)) bad("stiffness_priority", "must be > 0");
  if (!(max_heading_rate > 0.0) || !std::isfinite(max_heading_rate)) bad("max_heading_rate", "must be > 0");
  if (!(min_box_width > 0.0) || !(lost_closing > 0.0) || !(steady_band > 0.0) || !(open_width >= 0.0))
    bad("min_box_width/lost_closing/steady_band/open_width", "must be > 0 (open_width >= 0)");
  if (!(steady_time >= 0.0) || !(lost_time >= 0.0)) bad("steady_time/lost_time", "must be >= 0");
  if (period_ms <= 0) bad("period_ms", "must be > 0");
}

BimanualServoModule::BimanualServoModule(slate::Process& p, const BodyModules& body, slate::Wire<PersonState>& person,
                                         const BimanualServoModuleParams& params)
    : Module(p, "BimanualServo"),
      params_(params),
      bridge_(body.bridge),
      kit_(body.kit),
      servo_(body.kit.model(), body.kit.arm(body::Side::right).ik(), body.kit.arm(body::Side::left).ik(),
             body.kit.arm(body::Side::right).postures(), body.kit.arm(body::Side::left).postures(), params.servo) {
  params_.validate();
  right_ = bridge_.claimArm(*this, body::Side::right, 0.0);
  left_ = bridge_.claimArm(*this, body::Side::left, 0.0);
  right_stiffness_ =
      control::ArmStiffnessRequest(*this, body.stiffness_wires, body::Side::right, params_.stiffness_priority);
  left_stiffness_ =
      control::ArmStiffnessRequest(*this, body.stiffness_wires, body::Side::left, params_.stiffness_priority);
  person_ = reads(person);
  goal_wire_ = &p.wire<BimanualGoal>(name() + ".Goal");
  goal_ = reads(*goal_wire_);
  status_wire_ = &p.wire<BimanualServoStatus>(name() + ".Status");
  status_out_ = writes(*status_wire_);
  addThread("servo", params_.period_ms, [this] { update(); });
}

void BimanualServoModule::setPhase(BimanualPhase p, double t) noexcept {
  if (s_.phase != p) {
    s_.phase = p;
    s_.since = t;
  }
}

void BimanualServoModule::update() noexcept {
  const double t = now();
  const double dt = params_.period_ms * 1e-3;
  const body::ArmModel& ra = kit_.arm(body::Side::right).arm();
  const body::ArmModel& la = kit_.arm(body::Side::left).arm();
  const ArmVec q_r = measuredArm(bridge_, body::Side::right);
  const ArmVec q_l = measuredArm(bridge_, body::Side::left);
  const bool owns_both =
      owns(bridge_.arbitrator(robot::Resource::right_arm)) && owns(bridge_.arbitrator(robot::Resource::left_arm));
  const bool finite = q_r.allFinite() && q_l.allFinite();
  // θ_p from the face in the SES (§10.2.1: "When PersonDetect detects a person at x_S ..."), rate-limited
  const PersonState& person = *person_;
  s_.person = person.present() && person.face_W.allFinite();
  if (s_.person) {
    const double want = std::atan2(person.face_W.y(), person.face_W.x());
    const double step = params_.max_heading_rate * dt;
    heading_ += std::clamp(want - heading_, -step, step);
  }
  if (!owns_both || !finite) {
    // Writing is the request for the arms (only the owner's command is forwarded): hold where they are.
    if (finite) {
      right_.write(withinLimits(control::makeArmCommand(q_r, params_.servo.stiffness, ArmVec::Zero()), ra));
      left_.write(withinLimits(control::makeArmCommand(q_l, params_.servo.stiffness, ArmVec::Zero()), la));
    }
    right_stiffness_.release();
    left_stiffness_.release();
    if (owned_ || !finite) servo_.reset();
    owned_ = false;
    steady_since_ = lost_since_ = -1.0;
    open_width_ = 0.0;
    setPhase(finite ? BimanualPhase::idle : BimanualPhase::failed, t);
    status_out_.write(s_);
    return;
  }
  const bool taken = !owned_;
  owned_ = true;
  const BimanualGoal& g = *goal_;
  const bool goal_ok = g.valid && std::isfinite(g.height);
  control::BimanualInput in;
  in.heading = heading_;
  in.height = goal_ok ? g.height : params_.servo.height;
  const double width_now =
      (ra.handPose(q_r) * servo_.palmPoint(body::Side::right) - la.handPose(q_l) * servo_.palmPoint(body::Side::left))
          .norm();
  if (goal_ok && g.open) {
    // Let go: the palms move apart from the width they held, without the squeeze.
    if (open_width_ <= 0.0) open_width_ = std::max(s_.held_width, width_now) + 2.0 * params_.open_width;
    in.width = open_width_;
    in.squeeze = false;
  } else if (s_.phase == BimanualPhase::lost) {
    // Nothing between the palms: stop the squeeze and hold them at the width they held, so that they do
    // not close on each other before the skill lets go of the servo (ours).
    open_width_ = 0.0;
    in.width = std::max(s_.held_width, params_.min_box_width);
    in.squeeze = false;
  } else {
    open_width_ = 0.0;
  }
  last_ = servo_.step(q_r, q_l, in, dt);
  if (!last_.ok()) {
    setPhase(BimanualPhase::failed, t);
    status_out_.write(s_);
    return;  // no command from garbage: the bridge keeps the last one
  }
  right_stiffness_.request(params_.servo.stiffness, params_.wrist_stiffness);
  left_stiffness_.request(params_.servo.stiffness, params_.wrist_stiffness);
  robot::ArmCommand cr = last_.right.command, cl = last_.left.command;
  for (std::size_t i = 4; i < body::kArmDof; ++i) {
    cr.joints[i].stiffness = params_.wrist_stiffness;
    cl.joints[i].stiffness = params_.wrist_stiffness;
  }
  right_.write(withinLimits(cr, ra));
  left_.write(withinLimits(cl, la));

  // The measured box and the springs' wrench (Williams & Khatib; §10.2.1).
  s_.width = width_now;
  s_.heading = last_.targets.heading;
  s_.box_W = 0.5 * (last_.right.palm + last_.left.palm);
  s_.target_W = last_.targets.box;
  s_.error = (s_.box_W - s_.target_W).norm();
  s_.resultant = last_.wrench.resultant.norm();
  s_.interaction = last_.wrench.interaction.norm();
  s_.moment = last_.wrench.moment.norm();
  s_.reached = last_.right.reached && last_.left.reached;

  if (goal_ok && g.open) {
    setPhase(BimanualPhase::opening, t);
  } else {
    if (taken || s_.phase == BimanualPhase::opening || s_.phase == BimanualPhase::idle ||
        s_.phase == BimanualPhase::failed) {
      setPhase(BimanualPhase::squeezing, t);
      steady_since_ = lost_since_ = -1.0;
    }
    // Lost: nothing between the palms resists the squeeze — they close past the box, or below any box.
    const bool closing = s_.phase == BimanualPhase::holding ? width_now < s_.held_width - params_.lost_closing : false;
    const bool lost_now = closing || width_now < params_.min_box_width;
    if (s_.phase == BimanualPhase::lost) {
      // stays lost until the servo is let go of (a new grasp starts when it is raised again)
    } else if (lost_now) {
      if (lost_since_ < 0.0) lost_since_ = t;
      if (t - lost_since_ >= params_.lost_time) setPhase(BimanualPhase::lost, t);
    } else {
      lost_since_ = -1.0;
    }
    if (s_.phase == BimanualPhase::squeezing) {
      // Steady: the width stays within steady_band of where it was steady_time ago (the measured
      // joints are noisy, a finite difference is not).
      if (steady_since_ < 0.0 || std::abs(width_now - steady_width_) > params_.steady_band || lost_now) {
        steady_since_ = t;
        steady_width_ = width_now;
      } else {
        if (t - steady_since_ >= params_.steady_time) {
          s_.held_width = width_now;
          setPhase(BimanualPhase::holding, t);
        }
      }
    }
  }
  status_out_.write(s_);
}

}  // namespace domo::skills

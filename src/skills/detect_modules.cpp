// ContactDetect and GraspDetect as Slate modules.
#include "domo/skills/detect_modules.hpp"

#include <string>

namespace domo::skills {

namespace {
std::string suffix(body::Side s) { return std::string(body::sideName(s)); }
}  // namespace

ContactDetect::ContactDetect(slate::Process& p, robot::RobotBridge& bridge, body::Side side,
                             learning::ContactDetect detector, slate::Wire<control::JointStiffness>& stiffness,
                             const ContactDetectModuleParams& params)
    : Module(p, "ContactDetect." + suffix(side)),
      bridge_(bridge),
      side_(side),
      detector_(std::move(detector)),
      params_(params),
      stiffness_(reads(stiffness)) {
  tare_arb_ = &p.arbitrator(name() + ".TareRequests");
  tare_wire_ = &p.wire<std::uint32_t>(name() + ".Tare", *tare_arb_, 0u);
  tare_ = reads(*tare_wire_);
  output_ = &p.wire<ContactState>(name() + ".Contact");
  writer_ = writes(*output_);
  addThread("detect", params_.period_ms, [this] { update(); });
}

void ContactDetect::update() noexcept {
  const robot::RobotState& s = bridge_.state();
  const auto b = static_cast<Eigen::Index>(body::armBegin(side_));
  const learning::ArmVec q = s.angle.segment<6>(b), qd = s.velocity.segment<6>(b), tau = s.torque.segment<6>(b);
  // The stiffness StiffnessAdapt transmits to the arm (its shoulder and elbow group), §7.2.
  const double kps = (*stiffness_)[body::armBegin(side_)];
  const learning::ContactResult r = detector_.update(q, qd, tau, kps, now());
  const std::uint32_t tare = *tare_;
  if (tare != served_tare_ && r.force.status == Status::ok) {
    detector_.tare();
    served_tare_ = tare;
  }
  ContactState c;
  c.status = r.status;
  c.source = r.source;
  c.hand_speed = r.motion.speed;
  c.speed_excess = r.motion.excess;
  c.torque_error = r.force.error;
  c.stiffness = kps;
  c.tare_sequence = served_tare_;
  agreeing_ = r.contact ? agreeing_ + 1 : 0;
  c.contact = agreeing_ >= params_.min_cycles;
  if (c.contact && since_ < 0.0) {
    since_ = now();
    ++contacts_;
  }
  if (!c.contact) since_ = -1.0;
  c.since = since_;
  writer_.write(c);
}

GraspDetect::GraspDetect(slate::Process& p, robot::RobotBridge& bridge, body::Side side, learning::GraspDetect detector,
                         const GraspDetectModuleParams& params)
    : Module(p, "GraspDetect." + suffix(side)),
      bridge_(bridge),
      side_(side),
      detector_(std::move(detector)),
      params_(params) {
  output_ = &p.wire<GraspPercept>(name() + ".Grasp");
  writer_ = writes(*output_);
  addThread("detect", params_.period_ms, [this] { update(); });
}

void GraspDetect::update() noexcept {
  const robot::RobotState& s = bridge_.state();
  const auto b = static_cast<Eigen::Index>(body::handBegin(side_));
  const learning::HandVec q = s.angle.segment<4>(b), qd = s.velocity.segment<4>(b), tau = s.torque.segment<4>(b);
  const Stamped<learning::GraspState> g = detector_.update(q, qd, tau, now());
  GraspPercept out;
  out.status = g.status;
  out.grasped = g.ok() && g.value.grasped;
  out.aperture = g.value.aperture;
  out.net_torque = g.value.net_torque;
  out.net_speed = g.value.net_speed;
  if (out.grasped && since_ < 0.0) since_ = now();
  if (!out.grasped) since_ = -1.0;
  out.since = since_;
  out.fingers_open = q[0] < params_.open_angle && q[1] < params_.open_angle && q[2] < params_.open_angle;
  writer_.write(out);
}

}  // namespace domo::skills

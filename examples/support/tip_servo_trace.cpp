#include "support/tip_servo_trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace domo::examples {

/// Writes a TipTarget on a tip-control module's target wire every 10 ms (what the skill raising it does).
class TipServoRig::TargetWriter final : public slate::Module {
 public:
  TargetWriter(slate::Process& p, std::string name, slate::Wire<skills::TipTarget>& wire) : Module(p, std::move(name)) {
    w_ = writes(wire);
    addThread("write", 10, [this] { w_.write(target); });
  }
  skills::TipTarget target;

 private:
  slate::Writer<skills::TipTarget> w_;
};

/// While `on`, gives WristWiggle x̂_t (TipEstimate's output) as its x_q, so that the wiggle before
/// TipServo's lap keeps to ±30° and 2 px of predicted tip motion per frame (WristWiggle's prior mode).
class TipServoRig::PriorFeed final : public slate::Module {
 public:
  PriorFeed(slate::Process& p, slate::Wire<skills::ObjectTip>& estimate, slate::Wire<skills::ObjectTip>& prior)
      : Module(p, "TipServoPriorFeed") {
    estimate_ = reads(estimate);
    prior_ = writes(prior);
    addThread("feed", 10, [this] {
      skills::ObjectTip o = *estimate_;
      if (!on) o.tip_H.status = Status::no_estimate;
      prior_.write(o);
    });
  }
  bool on = false;

 private:
  slate::Reader<skills::ObjectTip> estimate_;
  slate::Writer<skills::ObjectTip> prior_;
};

TipServoRig::TipServoRig(const TipServoTraceSetup& setup) : setup_(setup) {
  ToolWiggleSetup w = setup.wiggle;
  w.add_modules = [this](ToolWiggleRig& rig, const skills::BodyModules& body, const skills::ArmPrimitives&) {
    build(rig, body);
  };
  rig_ = std::make_unique<ToolWiggleRig>(w);
  if (setup.rigid_grasp) rig_->robot.fixObjectToPalm("tool", body::Side::right, true);
  eyes_ = std::make_unique<skills::HandEye>(rig_->robot.robotModel(), body::Side::right, robot::Eye::right);
  // The continuous detections (§9.2.2 step 1: "whenever the wrist rotates"): a second TipPerception
  // that always collects and never estimates (TipPerception detects only while a request says collect).
  skills::TipPerceptionParams sp = setup.wiggle.perception;
  sp.detections = std::numeric_limits<int>::max();
  sp.detections_with_prior = std::numeric_limits<int>::max();
  stream_ = std::make_unique<skills::TipPerception>(rig_->robot, rig_->robot.robotModel(), body::Side::right,
                                                    stream_requests_, stream_results_, sp, &fresh_);
  tracker_ = std::make_unique<skills::TipTracker>(rig_->robot, rig_->robot.robotModel(), body::Side::right,
                                                  servo_->feedback(), &fresh_, servo_sightings_, setup.tracker);
  const vision::CameraIntrinsics k = rig_->robot.eyeIntrinsics();
  const double h = 0.5 * setup.side_px;
  corners_ = {Vec2(k.uc - h, k.vc - h), Vec2(k.uc + h, k.vc - h), Vec2(k.uc + h, k.vc + h), Vec2(k.uc - h, k.vc + h)};
  const int steps = std::max(1, static_cast<int>(std::lround(setup.side_px / setup.step_px)));
  for (int c = 0; c < 4; ++c)
    for (int i = 1; i <= steps; ++i)
      waypoints_.push_back(corners_[c] + (corners_[(c + 1) % 4] - corners_[c]) * (double(i) / steps));
}

TipServoRig::~TipServoRig() = default;

void TipServoRig::build(ToolWiggleRig& rig, const skills::BodyModules& body) {
  slate::Process& p = *rig.process;
  slate::Wire<skills::ObjectTip>& tip = rig.estimate->output();
  pose_ = &p.add<skills::TipPoseModule>(body, body::Side::right, tip, setup_.pose);
  servo_ = &p.add<skills::TipServo>(body, body::Side::right, &tip, servo_sightings_, rig.robot.eyeIntrinsics(),
                                    setup_.servo);
  slate::Arbitrator& arm = rig.bridge->arbitrator(robot::Resource::right_arm);
  pose_request_ = &p.add<skills::TaskRequest>("PoseRequest", arm, *pose_);
  servo_request_ = &p.add<skills::TaskRequest>("ServoRequest", arm, *servo_);
  pose_target_ = &p.add<TargetWriter>("PoseTarget", pose_->target());
  servo_target_ = &p.add<TargetWriter>("ServoTarget", servo_->target());
  prior_feed_ = &p.add<PriorFeed>(tip, rig.wiggle->priorWire());
}

bool TipServoRig::estimate() {
  rig_->wiggleUntilEstimated(setup_.estimate_timeout);
  return rig_->estimate->latest().tip_H.ok();
}

Iso3 TipServoRig::eyePose() {
  robot::RobotState s;
  rig_->robot.readState(s);
  eyes_->update(s.angle);
  return eyes_->T_W_C();
}

Vec2 TipServoRig::trueTipPixel() const {
  const vision::PinholeCamera truth(rig_->robot.trueEyeIntrinsics(robot::Eye::right));
  return truth.project(rig_->robot.cameraPose(robot::Eye::right), rig_->robot.objectFeaturePoint("tool"))
      .value_or(Vec2(1e9, 1e9));
}

double TipServoRig::squareError(const Vec2& px) const {
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 4; ++c) {
    const Vec2 a = corners_[c], b = corners_[(c + 1) % 4];
    const double s = std::clamp((px - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (px - (a + s * (b - a))).norm());
  }
  return best;
}

skills::TipTarget TipServoRig::targetAt(const Vec2& px) {
  skills::TipTarget t;
  t.valid = true;
  // The point at the fixed depth seen at the pixel, through the eye pose of the measured head joints.
  t.tip_W = skills::pixelDepthTarget(rig_->robot.eyeIntrinsics(), eyePose(), px, setup_.depth);
  return t;
}

void TipServoRig::step(bool servo_perception) {
  rig_->process->runCycles(1);
  if (servo_perception) {
    stream_->poll();
    tracker_->poll();
    const std::int64_t f = rig_->robot.latestFrameIndex(robot::Eye::right);
    if (!true_px_.count(f)) true_px_[f] = trueTipPixel();  // scoring only
  }
  if (setup_.verbose && active_ != nullptr && ++cycles_ % 25 == 0) {
    const skills::TipControlStatus& st = active_->lastStatus();
    const vision::PinholeCamera cam(rig_->robot.eyeIntrinsics());
    const Vec2 c = cam.project(eyePose(), st.tip_W).value_or(Vec2(1e9, 1e9));
    const Vec2 t = trueTipPixel();
    const skills::TipTrackerStats& ts = tracker_->stats();
    std::fprintf(stderr,
                 "t %.2f %s %s err %.1f mm ctl %.1f %.1f true %.1f %.1f | used %llu rej %llu | trk %d %.1f %.1f "
                 "reinit %lld owner %s\n",
                 rig_->robot.time(), skills::toString(st.phase), skills::toString(st.source), 1000 * st.tip_error,
                 c.x(), c.y(), t.x(), t.y(), (unsigned long long)st.sightings_used,
                 (unsigned long long)st.sightings_rejected, int(ts.tracking), ts.pixel.x(), ts.pixel.y(),
                 (long long)ts.reinitialised,
                 rig_->bridge->owner(robot::Resource::right_arm) == slate::kNoModule
                     ? "none"
                     : rig_->process->moduleName(rig_->bridge->owner(robot::Resource::right_arm)).c_str());
  }
}

void TipServoRig::run(double seconds, bool servo_perception) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) step(servo_perception);
}

TraceResult TipServoRig::lap(skills::TipControlModule& module, skills::TaskRequest& request, TargetWriter& target,
                             bool servo) {
  TraceResult out;
  active_ = &module;
  request.set(true);
  skills::TipRequest rq;  // the continuous detections' request
  rq.prior = Stamped<Vec3>{0.0, Status::no_estimate, Vec3::Zero()};
  rq.sequence = 1;
  auto detect = [&](bool on) {
    rq.collect = on;
    rq.since = rig_->robot.time();
    stream_requests_.write(rq);
  };
  if (servo) detect(true);
  // x̂_t to the start point.
  target.target = targetAt(corners_[0]);
  run(setup_.approach_time, servo);
  if (servo) {
    // §9.2.3: "Spoon motion was generated at the wrist for a period of 5 seconds in order to create an
    // initial estimate of y_t"; then back to the start point, now with y_t.
    prior_feed_->on = true;
    run(0.05, servo);
    rig_->fixture->wiggle = true;
    run(setup_.servo_wiggle_time, servo);
    rig_->fixture->wiggle = false;
    prior_feed_->on = false;
    if (!setup_.lap_detections) detect(false);
    run(setup_.approach_time, servo);
  }
  out.start_square_error = (trueTipPixel() - corners_[0]).norm();
  const vision::PinholeCamera model_camera(rig_->robot.eyeIntrinsics());
  const int cycles = std::max(1, static_cast<int>(std::lround(setup_.step_time * 100)));
  std::int64_t last_frame = rig_->robot.latestFrameIndex(robot::Eye::right);
  for (const Vec2& w : waypoints_) {
    target.target = targetAt(w);
    for (int i = 0; i < cycles; ++i) {
      step(servo);
      const std::int64_t f = rig_->robot.latestFrameIndex(robot::Eye::right);
      if (f == last_frame) continue;
      last_frame = f;
      TraceSample s;
      s.t = rig_->robot.time();
      s.desired = w;
      s.true_px = trueTipPixel();
      s.square_error = squareError(s.true_px);
      s.desired_error = (s.true_px - w).norm();
      const skills::TipControlStatus& st = module.lastStatus();
      s.online = st.source == skills::TipSource::online;
      s.controlled_px = model_camera.project(eyePose(), st.tip_W).value_or(Vec2(1e9, 1e9));
      out.samples.push_back(s);
    }
  }
  request.set(false);
  out.status = module.lastStatus();
  if (servo) {
    out.tracker = tracker_->stats();
    out.fresh_detections = static_cast<std::int64_t>(fresh_.written());
    for (const skills::TipDetectionRecord& d : stream_->detections()) {
      const auto it = true_px_.find(d.frame);
      if (it == true_px_.end()) continue;
      const bool near = (d.observation.pixel - it->second).norm() < out.near_px;
      const bool admitted = servo_->onlineTip().shouldReinitialiseTracker(d.observation.pixel, d.observation.T_C_H);
      ++out.gate_detections;
      out.gate_near_tip += near;
      out.gate_admitted += admitted;
      out.gate_admitted_near_tip += near && admitted;
    }
    detect(false);
  }
  run(0.05, false);
  out.in_hand = rig_->robot.objectInHand("tool", body::Side::right);
  return out;
}

TraceResult TipServoRig::tracePose() { return lap(*pose_, *pose_request_, *pose_target_, false); }
TraceResult TipServoRig::traceServo() { return lap(*servo_, *servo_request_, *servo_target_, true); }

}  // namespace domo::examples

// ContainerPlace (thesis §10.3.1, Fig. 10-11): container_place.hpp.
#include "domo/skills/container_place.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(ContainerPlaceOutcome o) noexcept {
  switch (o) {
    case ContainerPlaceOutcome::none: return "none";
    case ContainerPlaceOutcome::placed: return "placed";
    case ContainerPlaceOutcome::no_surface: return "no_surface";
    case ContainerPlaceOutcome::no_opening: return "no_opening";
    case ContainerPlaceOutcome::timeout: return "timeout";
  }
  return "unknown";
}

void ContainerPlaceParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("ContainerPlaceParams.") + f + ": " + why);
  };
  for (double b : {move_boost, lower_boost, watch_boost, grasp_boost, release_boost})
    if (!(b > 0.0) || !std::isfinite(b)) bad("*_boost", "must be finite and > 0");
  if (!opening_H.allFinite()) bad("opening_H", "must be finite");
  if (!(opening_radius > 0.0) || !std::isfinite(opening_radius)) bad("opening_radius", "must be finite and > 0");
  if (min_sightings < 1) bad("min_sightings", "must be >= 1");
  if (!(agree > 0.0) || !(sighting_age > 0.0)) bad("agree/sighting_age", "must be > 0");
  if (!(opening_gain > 0.0 && opening_gain <= 1.0)) bad("opening_gain", "must be in (0, 1]");
  if (!(settle_time >= 0.0) || !(hold_time >= 0.0) || !(grasp_grace >= 0.0) || !(stall_time > 0.0) ||
      !(align_time >= 0.0))
    bad("times", "must be >= 0 (stall_time > 0)");
  if (!(lower_timeout > 0.0) || !(centre_timeout > 0.0) || !(look_timeout > 0.0) || !(release_timeout > 0.0))
    bad("timeouts", "must be > 0");
  if (!(stall_speed > 0.0)) bad("stall_speed", "must be > 0");
}

ContainerPlace::ContainerPlace(slate::Process& p, const ContainerPlaceModules& modules,
                               const ContainerPlaceParams& params)
    : ManualSkill(p, "ContainerPlace." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  grasp_ = reads(m_.arm.grasp.output());
  contact_ = reads(m_.arm.contact.output());
  competes(m_.arm.contact.tareArbitrator(), 1.0);
  tare_ = writes(m_.arm.contact.tareWire());
  tare_now_ = reads(m_.arm.contact.tareWire());
  lower_status_ = reads(m_.lower.lowerStatus());
  watch_status_ = reads(m_.watch.status());
  release_status_ = reads(m_.arm.release.status());
  move_goal_ = writes(m_.move.goal());
  watch_point_ = writes(m_.watch.pointWire());
  out_wire_ = &p.wire<ObjectTip>(name() + ".Opening");
  out_w_ = writes(*out_wire_);
  move_raise_ =
      raises(m_.arm.armArbitrator(), m_.move, params_.move_boost, "Precondition-Success: hold it on the table");
  lower_raise_ = raises(m_.arm.armArbitrator(), m_.lower, params_.lower_boost, "Compensatory: lower onto the table");
  watch_raise_ = raises(m_.arm.bridge.arbitrator(robot::Resource::head), m_.watch, params_.watch_boost,
                        "Precondition-Detect: the gaze near the opening");
  grasp_raise_ = raises(m_.arm.handArbitrator(), m_.arm.power_grasp, params_.grasp_boost, "keep holding the container");
  release_raise_ = raises(m_.arm.handArbitrator(), m_.arm.release, params_.release_boost, "Success: let go (release)");
}

bool ContainerPlace::activated() {
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool ContainerPlace::ready() {
  if (released_) return true;  // the hand opens by design
  if (grasp_->grasped) grasped_at_ = now();
  return grasped_at_ >= 0.0 && now() - grasped_at_ <= params_.grasp_grace;
}

Iso3 ContainerPlace::handPose() const noexcept {
  return m_.arm.kit.arm().handPose(measuredArm(m_.arm.bridge, m_.arm.side));
}

void ContainerPlace::hold() noexcept {
  move_goal_.write(posture_);
  move_raise_.raise();
}

void ContainerPlace::requestTare() noexcept {
  if (contact_->tare_sequence == requested_tare_) {
    release(m_.arm.contact.tareArbitrator());
  } else {
    tare_.write(requested_tare_);
  }
}

void ContainerPlace::onEnter(Stage s) {
  if (s != Stage::compensatory) release(m_.arm.contact.tareArbitrator());
  if (s == Stage::ready) {
    outcome_ = ContainerPlaceOutcome::none;
    found_ = false;
    released_ = false;
    contact_time_ = -1.0;
  }
  since_ = -1.0;
  stall_since_ = -1.0;
  contact_since_ = -1.0;
  if (s == Stage::compensatory) requested_tare_ = *tare_now_ + 1u;
  if (s == Stage::detect) {
    agreeing_ = 0;
    search_.valid = true;
    search_.centre_W = handPose() * params_.opening_H;
    search_.radius = params_.opening_radius;
    ++search_.sequence;
    m_.search.write(search_);
  }
}

StageResult ContainerPlace::compensatory() {
  // "Using CompliantLower and low arm stiffness, lower the object down onto a table, allowing it to align
  // with the surface": until ContactDetect (tared at the start) or the hand stalls (as SurfacePlace).
  grasp_raise_.raise();
  requestTare();
  lower_raise_.raise();
  const CompliantLowerStatus& ls = *lower_status_;
  const ContactState& c = *contact_;
  const bool settled = inStage() >= params_.settle_time;
  const bool felt = c.tare_sequence == requested_tare_ && c.contact && c.since >= stageStart() && settled;
  if (settled && ls.phase == control::CompliantLower::Phase::lowering &&
      std::abs(ls.hand_speed_z) < params_.stall_speed) {
    if (stall_since_ < 0.0) stall_since_ = now();
  } else {
    stall_since_ = -1.0;
  }
  if (contact_since_ < 0.0 && (felt || (stall_since_ >= 0.0 && now() - stall_since_ >= params_.stall_time)))
    contact_since_ = now();
  // "... allowing it to align with the surface": the lowering goes on for align_time after the contact.
  if (contact_since_ >= 0.0 && now() - contact_since_ >= params_.align_time) {
    contact_time_ = contact_since_;
    descent_ = ls.descent;
    posture_.valid = true;
    posture_.q = measuredArm(m_.arm.bridge, m_.arm.side);
    ++posture_.sequence;
    return StageResult::done();
  }
  if (ls.phase == control::CompliantLower::Phase::no_surface) {
    outcome_ = ContainerPlaceOutcome::no_surface;
    return StageResult::failed();
  }
  if (inStage() > params_.lower_timeout) {
    outcome_ = ContainerPlaceOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult ContainerPlace::precondition() {
  // "Using WatchHand, direct the eye gaze near to the container opening."
  grasp_raise_.raise();
  hold();
  watch_point_.write(Stamped<Vec3>{now(), Status::ok, params_.opening_H});
  watch_raise_.raise();
  if (watch_status_->centred) {
    if (since_ < 0.0) since_ = now();
    if (now() - since_ >= params_.settle_time) return StageResult::done();
  } else {
    since_ = -1.0;
  }
  return inStage() > params_.centre_timeout ? StageResult::done() : StageResult::running();
}

StageResult ContainerPlace::detect() {
  // "Using InterestRegions, visually detect the container opening near the location predicted by
  // TipPriors ... compute the likely opening location in the hand frame."
  grasp_raise_.raise();
  hold();
  watch_point_.write(Stamped<Vec3>{now(), Status::ok, params_.opening_H});
  watch_raise_.raise();
  OpeningSighting s;
  if (m_.openings.read(s) && s.status == Status::ok && s.frame != last_frame_ && s.centre_W.allFinite() &&
      s.prior_sequence == search_.sequence && now() - s.stamp <= params_.sighting_age && s.stamp >= stageStart()) {
    last_frame_ = s.frame;
    if (agreeing_ > 0 && (s.centre_W - candidate_W_).norm() <= params_.agree) {
      candidate_W_ += params_.opening_gain * (s.centre_W - candidate_W_);
      ++agreeing_;
    } else {
      candidate_W_ = s.centre_W;
      agreeing_ = 1;
    }
    if (agreeing_ >= params_.min_sightings) {
      found_ = true;
      opening_W_ = candidate_W_;
      out_.tip_H = Stamped<Vec3>{now(), Status::ok, handPose().inverse(Eigen::Isometry) * opening_W_};
      out_.radius = params_.opening_radius;
      out_.detections = agreeing_;
      out_.inliers = agreeing_;
      ++out_.sequence;
      out_w_.write(out_);
      return StageResult::done();
    }
  }
  if (inStage() > params_.look_timeout) {
    outcome_ = ContainerPlaceOutcome::no_opening;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult ContainerPlace::control() {
  // The container stays held on the table ("a stable support during insertion").
  grasp_raise_.raise();
  hold();
  return inStage() >= params_.hold_time ? StageResult::done() : StageResult::running();
}

StageResult ContainerPlace::success() {
  hold();
  if (!params_.release) {
    grasp_raise_.raise();
    outcome_ = ContainerPlaceOutcome::placed;
    return StageResult::done();
  }
  // Ours: let go and end once the fingers are open and GraspDetect is off.
  released_ = true;
  release_raise_.raise();
  const MotorStatus& r = *release_status_;
  if (r.owns && r.phase == MotorPhase::arrived && !grasp_->grasped) {
    outcome_ = ContainerPlaceOutcome::placed;
    return StageResult::done();
  }
  if (inStage() > params_.release_timeout) {
    outcome_ = ContainerPlaceOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

void ContainerPlace::onFinished(bool) {
  finished_ = true;
  released_ = false;
  release(m_.arm.contact.tareArbitrator());
}

}  // namespace domo::skills

// ContainerInsert (thesis §10.3, Fig. 10-10): container_insert.hpp.
#include "domo/skills/container_insert.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/skills/posture_search.hpp"

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(ContainerInsertOutcome o) noexcept {
  switch (o) {
    case ContainerInsertOutcome::none: return "none";
    case ContainerInsertOutcome::inserted: return "inserted";
    case ContainerInsertOutcome::no_opening: return "no_opening";
    case ContainerInsertOutcome::no_plan: return "no_plan";
    case ContainerInsertOutcome::missed: return "missed";
    case ContainerInsertOutcome::timeout: return "timeout";
  }
  return "unknown";
}

const char* toString(ContainerInsertRetry r) noexcept {
  switch (r) {
    case ContainerInsertRetry::none: return "none";
    case ContainerInsertRetry::opening_moved: return "opening_moved";
    case ContainerInsertRetry::rim_contact: return "rim_contact";
    case ContainerInsertRetry::no_contact: return "no_contact";
  }
  return "unknown";
}

void ContainerInsertParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("ContainerInsertParams.") + f + ": " + why);
  };
  for (double b : {move_boost, pose_boost, lower_boost, watch_boost, grasp_boost})
    if (!(b > 0.0) || !std::isfinite(b)) bad("*_boost", "must be finite and > 0");
  if (!opening_W.allFinite() || !palm_point_H.allFinite()) bad("opening_W/palm_point_H", "must be finite");
  if (!(opening_radius > 0.0) || !std::isfinite(opening_radius)) bad("opening_radius", "must be finite and > 0");
  if (!(tilt > 0.0 && tilt < 1.5)) bad("tilt", "must be in (0, 1.5) rad");
  if (!std::isfinite(heading)) bad("heading", "must be finite");
  if (!(above > 0.0) || !(approach_above >= above)) bad("above/approach_above", "need 0 < above <= approach_above");
  if (!(min_depth > 0.0) || !(retarget > 0.0)) bad("min_depth/retarget", "must be > 0");
  if (!(aim_offset >= 0.0 && aim_offset < 1.0)) bad("aim_offset", "must be in [0, 1)");
  if (min_sightings < 1) bad("min_sightings", "must be >= 1");
  if (!(sighting_age > 0.0)) bad("sighting_age", "must be > 0");
  if (!(opening_gain > 0.0 && opening_gain <= 1.0)) bad("opening_gain", "must be in (0, 1]");
  if (!(settle_time >= 0.0) || !(hold_time >= 0.0) || !(grasp_grace >= 0.0) || !(stall_time > 0.0))
    bad("times", "must be >= 0 (stall_time > 0)");
  if (!(look_timeout > 0.0) || !(move_timeout > 0.0) || !(servo_timeout > 0.0) || !(lower_timeout > 0.0))
    bad("timeouts", "must be > 0");
  if (!(servo_tolerance > 0.0) || !(stall_speed > 0.0)) bad("servo_tolerance/stall_speed", "must be > 0");
  if (max_attempts < 1) bad("max_attempts", "must be >= 1");
  if (max_estimates < 0) bad("max_estimates", "must be >= 0");
}

bool planTipPosture(const kinematics::ArmKit& kit, const Vec3& tip_H, const Vec3& centre_H, const Vec3& tip_W,
                    const Vec3& dir_W, ArmVec& q, double& error) noexcept {
  const Vec3 axis_H = tip_H - centre_H;
  if (!tip_H.allFinite() || !centre_H.allFinite() || !tip_W.allFinite() || !dir_W.allFinite() ||
      !(axis_H.norm() > 1e-6) || !(dir_W.norm() > 1e-6))
    return false;
  // TipPose's role (§10.3: "the TipPose module aligns the utensil at a 45 degree angle to the table"):
  // the axis along dir_W, x̂_t on tip_W.
  const auto cost = [&](const Iso3& T) { return posture_search::angleBetween(T.linear() * axis_H, dir_W); };
  const Vec3 x = tip_W - axis_H.norm() * dir_W.normalized();  // the wrist near the grasp (first guess)
  posture_search::SwivelSearch swivel;
  swivel.steps = 4;  // ours: the wrist's two angles alone rarely reach 45° over the table
  return posture_search::placePoint(kit, tip_H, tip_W, x, cost, q, error, swivel);
}

ContainerInsert::ContainerInsert(slate::Process& p, const ContainerInsertModules& modules,
                                 const ContainerInsertParams& params)
    : ManualSkill(p, "ContainerInsert." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  grasp_ = reads(m_.arm.grasp.output());
  contact_ = reads(m_.arm.contact.output());
  competes(m_.arm.contact.tareArbitrator(), 1.0);
  tare_ = writes(m_.arm.contact.tareWire());
  tare_now_ = reads(m_.arm.contact.tareWire());
  tip_ = reads(m_.tip);
  move_status_ = reads(m_.move.status());
  watch_status_ = reads(m_.watch.status());
  pose_status_ = reads(m_.pose.tipStatus());
  lower_status_ = reads(m_.lower.lowerStatus());
  move_goal_ = writes(m_.move.goal());
  pose_target_ = writes(m_.pose.target());
  lower_point_ = writes(m_.lower.pointWire());
  watch_point_ = writes(m_.watch.pointWire());
  move_raise_ = raises(m_.arm.armArbitrator(), m_.move, params_.move_boost, "Precondition: the 45° approach posture");
  wiggle_raise_ = raises(m_.arm.armArbitrator(), m_.wiggle, params_.wiggle_boost,
                         "Detect: wiggle the utensil above the opening for TipEstimate");
  pose_raise_ = raises(m_.arm.armArbitrator(), m_.pose, params_.pose_boost, "Control: x̂_t onto the opening's ray");
  lower_raise_ = raises(m_.arm.armArbitrator(), m_.lower, params_.lower_boost, "Control-Success: insert, hold");
  watch_raise_ = raises(m_.arm.bridge.arbitrator(robot::Resource::head), m_.watch, params_.watch_boost,
                        "Precondition-Control: the opening and the tip in view");
  grasp_raise_ = raises(m_.arm.handArbitrator(), m_.arm.power_grasp, params_.grasp_boost, "keep holding the utensil");
}

bool ContainerInsert::activated() {
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool ContainerInsert::ready() {
  // "Wait for GraspDetect to be signaled" (held through a drop-out shorter than grasp_grace, as TipUse),
  // and x̂_t from TipEstimate.
  if (grasp_->grasped) grasped_at_ = now();
  const bool holding = grasped_at_ >= 0.0 && now() - grasped_at_ <= params_.grasp_grace;
  const ObjectTip& t = *tip_;
  // After Detect the skill goes on with the x̂_t it took (a later wiggle without a tip does not undo it).
  const bool taken = (stage() == Stage::control || stage() == Stage::success) && tip_used_.tip_H.ok();
  return holding && (taken || (t.tip_H.ok() && t.tip_H.value.allFinite()));
}

Vec3 ContainerInsert::tipW() const noexcept {
  return m_.arm.kit.arm().handPose(measuredArm(m_.arm.bridge, m_.arm.side)) * tip_used_.tip_H.value;
}

Vec3 ContainerInsert::axisDirection() const noexcept {
  const double h = m_.arm.side == body::Side::right ? params_.heading : -params_.heading;
  return Vec3(std::cos(params_.tilt) * std::cos(h), std::cos(params_.tilt) * std::sin(h), -std::sin(params_.tilt));
}

void ContainerInsert::writeSearch(const Vec3& centre) noexcept {
  search_.valid = centre.allFinite();
  search_.centre_W = centre;
  search_.radius = params_.opening_radius;
  ++search_.sequence;
  m_.search.write(search_);
}

void ContainerInsert::gazeAt(const Vec3& p_W) noexcept {
  // WatchHand watches a point of {H}: the world point through the measured arm, every cycle.
  const Iso3 T = m_.arm.kit.arm().handPose(measuredArm(m_.arm.bridge, m_.arm.side));
  watch_point_.write(Stamped<Vec3>{now(), Status::ok, T.inverse(Eigen::Isometry) * p_W});
  watch_raise_.raise();
}

bool ContainerInsert::takeSightings() noexcept {
  OpeningSighting s;
  if (!m_.openings.read(s)) return false;
  if (s.status != Status::ok || s.frame == last_frame_ || !s.centre_W.allFinite() || !s.eye_W.allFinite()) return false;
  if (now() - s.stamp > params_.sighting_age || s.stamp < stageStart() - params_.sighting_age) return false;
  last_frame_ = s.frame;
  sighting_ = s;
  if (!found_) {
    // Looking: min_sightings sightings in a row within `retarget` of their running mean.
    if (agreeing_ > 0 && (s.centre_W - candidate_W_).norm() <= params_.retarget) {
      candidate_W_ += params_.opening_gain * (s.centre_W - candidate_W_);
      ++agreeing_;
    } else {
      candidate_W_ = s.centre_W;
      agreeing_ = 1;
    }
    if (agreeing_ >= params_.min_sightings) {
      found_ = true;
      opening_W_ = candidate_W_;
      elsewhere_ = 0;
      writeSearch(opening_W_);
    }
    return false;
  }
  if ((s.centre_W - opening_W_).norm() <= params_.retarget) {
    opening_W_ += params_.opening_gain * (s.centre_W - opening_W_);
    elsewhere_ = 0;
    return false;
  }
  // Away from the opening: it moved if min_sightings such sightings in a row agree with each other.
  if (elsewhere_ > 0 && (s.centre_W - candidate_W_).norm() <= params_.retarget) {
    candidate_W_ += params_.opening_gain * (s.centre_W - candidate_W_);
    ++elsewhere_;
  } else {
    candidate_W_ = s.centre_W;
    elsewhere_ = 1;
  }
  if (elsewhere_ < params_.min_sightings) return false;
  opening_W_ = candidate_W_;
  elsewhere_ = 0;
  ++refinds_;
  writeSearch(opening_W_);
  return true;
}

bool ContainerInsert::plan() noexcept {
  const Vec3 centre_H = params_.palm_point_H + 0.5 * grasp_->aperture * Vec3::UnitX();
  const Vec3 goal = opening_W_ + Vec3(0.0, 0.0, params_.approach_above);
  ArmVec q;
  if (!planTipPosture(m_.arm.kit, tip_used_.tip_H.value, centre_H, goal, axisDirection(), q, plan_error_)) return false;
  posture_.valid = true;
  posture_.q = q;
  ++posture_.sequence;
  return true;
}

Vec3 ContainerInsert::aimPoint() const noexcept {
  const Vec3 d = axisDirection();
  return opening_W_ + params_.aim_offset * params_.opening_radius * Vec3(d.x(), d.y(), 0.0).normalized();
}

void ContainerInsert::onEnter(Stage s) {
  if (s != Stage::control) release(m_.arm.contact.tareArbitrator());
  if (s != Stage::control && s != Stage::success)
    lower_point_.write(Stamped<Vec3>{now(), Status::no_estimate, Vec3::Zero()});
  if (s == Stage::ready) {
    outcome_ = ContainerInsertOutcome::none;
    last_retry_ = ContainerInsertRetry::none;
    attempts_ = 0;
    refinds_ = 0;
    estimates_ = 0;
    found_ = false;
  }
  if (s == Stage::detect) estimate_seen_ = tip_->sequence;
  since_ = -1.0;
  stall_since_ = -1.0;
  centred_since_ = -1.0;
  if (s == Stage::precondition) {
    ++attempts_;
    tip_used_ = *tip_;
    contact_time_ = -1.0;
    elsewhere_ = 0;
    agreeing_ = 0;
    // A re-found opening is approached at once; otherwise look for it at the prior.
    step_ = found_ ? Step::move : Step::look;
    if (!found_) writeSearch(params_.opening_W);
    if (found_ && !plan()) posture_.valid = false;
  }
  if (s == Stage::control) step_ = Step::servo;
}

StageResult ContainerInsert::retry(ContainerInsertRetry why) noexcept {
  last_retry_ = why;
  if (why != ContainerInsertRetry::opening_moved) {
    if (attempts_ >= params_.max_attempts) {
      outcome_ = ContainerInsertOutcome::missed;
      return StageResult::failed();
    }
    found_ = false;  // look again
  }
  return StageResult::backTo(Stage::precondition);
}

StageResult ContainerInsert::precondition() {
  grasp_raise_.raise();
  if (step_ == Step::look) {
    // "Fixate the gaze": at the prior, until the opening is found near it.
    gazeAt(params_.opening_W);
    // Sightings count once the gaze has been centred on the prior for settle_time (ours).
    if (watch_status_->centred) {
      if (centred_since_ < 0.0) centred_since_ = now();
    } else if (centred_since_ >= 0.0 && now() - centred_since_ < params_.settle_time) {
      centred_since_ = -1.0;
    }
    if (centred_since_ >= 0.0 && now() - centred_since_ >= params_.settle_time) {
      takeSightings();
    } else {
      OpeningSighting stale;
      m_.openings.read(stale);  // seen before the gaze arrived: not used
    }
    if (found_) {
      if (!plan()) {
        outcome_ = ContainerInsertOutcome::no_plan;
        return StageResult::failed();
      }
      step_ = Step::move;
      restartStageClock();
      return StageResult::running();
    }
    if (inStage() > params_.look_timeout) {
      outcome_ = ContainerInsertOutcome::no_opening;
      return StageResult::failed();
    }
    return StageResult::running();
  }
  if (!posture_.valid) {
    outcome_ = ContainerInsertOutcome::no_plan;
    return StageResult::failed();
  }
  // "Using TipPose, bring the tip of the utensil ... approximately above the container opening", the gaze
  // between the tip and the opening.
  gazeAt(0.5 * (tipW() + opening_W_));
  move_goal_.write(posture_);
  move_raise_.raise();
  if (takeSightings()) {
    // The opening moved: plan the approach to where it is now.
    last_retry_ = ContainerInsertRetry::opening_moved;
    if (!plan()) {
      outcome_ = ContainerInsertOutcome::no_plan;
      return StageResult::failed();
    }
    since_ = -1.0;
    restartStageClock();
    return StageResult::running();
  }
  if (move_status_->phase == MotorPhase::arrived) {
    if (since_ < 0.0) since_ = now();
    if (now() - since_ >= params_.settle_time) return StageResult::done();
  } else {
    since_ = -1.0;
  }
  if (inStage() > params_.move_timeout) {
    outcome_ = ContainerInsertOutcome::timeout;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult ContainerInsert::detect() {
  // "Using WristWiggle, assist tip detection by generating utensil motion. Estimate the location of the
  // utensil tip using TipEstimate" — above the opening, with the head where the opening was seen from (the
  // head is not raised: it holds the posture WatchHand left it in, as in TipUse).
  grasp_raise_.raise();
  if (params_.max_estimates == 0) return StageResult::done();
  const ObjectTip& e = *tip_;
  if (e.sequence != estimate_seen_) {
    estimate_seen_ = e.sequence;
    ++estimates_;
    if (e.tip_H.ok() && e.tip_H.value.allFinite()) {
      tip_used_ = e;
      return StageResult::done();
    }
    if (estimates_ >= params_.max_estimates) return StageResult::done();  // keep the x̂_t it had
    return StageResult::running();
  }
  wiggle_raise_.raise();
  return StageResult::running();
}

void ContainerInsert::requestTare() noexcept {
  // ContactDetect measures the torque error from the start of the descent (the utensil is not in the
  // body model), as SwitchHands.
  if (contact_->tare_sequence == requested_tare_) {
    release(m_.arm.contact.tareArbitrator());
  } else {
    tare_.write(requested_tare_);
  }
}

StageResult ContainerInsert::control() {
  grasp_raise_.raise();
  if (step_ == Step::servo) {
    // "Using TipServo, visually align the tip to the center of the opening ... the tip is kept on the
    // visual ray to the center of the container opening. The depth of the tip is then increased along
    // the ray until the tip is just above the insertion location": with the opening's centre in 3D (the
    // ray on the rim plane), the point `above` over it (ours: the ray's own point at that height lies
    // short of the centre, toward the eye, and a descent from there meets the near rim).
    target_W_ = aimPoint() + Vec3(0.0, 0.0, params_.above);
    TipTarget t;
    t.valid = target_W_.allFinite();
    t.tip_W = target_W_;
    pose_target_.write(t);
    pose_raise_.raise();
    const TipControlStatus& ps = *pose_status_;
    const bool there = ps.phase == TipControlPhase::arrived ||
                       (ps.phase == TipControlPhase::moving && ps.tip_error < params_.servo_tolerance);
    if (there) {
      if (since_ < 0.0) since_ = now();
      if (now() - since_ >= params_.settle_time) {
        step_ = Step::lower;
        since_ = -1.0;
        // CompliantLower lowers x̂_t, not the wrist (ours).
        lower_point_.write(Stamped<Vec3>{now(), Status::ok, tip_used_.tip_H.value});
        requested_tare_ = *tare_now_ + 1u;
        restartStageClock();
      }
    } else {
      since_ = -1.0;
    }
    if (inStage() > params_.servo_timeout) {
      outcome_ = ContainerInsertOutcome::timeout;
      return StageResult::failed();
    }
    return StageResult::running();
  }
  // "Using CompliantLower, insert the utensil into the container" until contact: ContactDetect (tared
  // at the start) or the hand stalled (as SurfacePlace).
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
  if (felt || (stall_since_ >= 0.0 && now() - stall_since_ >= params_.stall_time)) {
    contact_time_ = now();
    contact_tip_W_ = tipW();
    contact_depth_ = opening_W_.z() - contact_tip_W_.z();
    return StageResult::done();
  }
  if (ls.phase == control::CompliantLower::Phase::no_surface || inStage() > params_.lower_timeout)
    return retry(ContainerInsertRetry::no_contact);
  return StageResult::running();
}

StageResult ContainerInsert::success() {
  // "Detect contact between the utensil and the bottom of the container": the tip below the rim.
  grasp_raise_.raise();
  if (contact_depth_ < params_.min_depth) return retry(ContainerInsertRetry::rim_contact);
  lower_raise_.raise();  // the utensil stays pressed in (ours)
  if (inStage() >= params_.hold_time) {
    outcome_ = ContainerInsertOutcome::inserted;
    return StageResult::done();
  }
  return StageResult::running();
}

void ContainerInsert::onFinished(bool) {
  finished_ = true;
  release(m_.arm.contact.tareArbitrator());
}

}  // namespace domo::skills

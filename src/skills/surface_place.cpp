// SurfacePlace (thesis §7.5, Fig. 7-9) with SurfaceReach and the stability rule η = g_a/‖a‖.
#include "domo/skills/surface_place.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/control/arm_command.hpp"
#include "domo/skills/arm_modules.hpp"

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

const char* toString(Placement p) noexcept { return p == Placement::upright ? "upright" : "lying_down"; }

PlacementDecision choosePlacement(double g_a, const Vec3& a, const PlacementParams& p) noexcept {
  PlacementDecision d;
  const double len = a.norm();
  if (!std::isfinite(g_a) || !a.allFinite() || !(g_a > 0.0) || !(len > 1e-6)) return d;
  d.stability = g_a / len;  // η = g_a(Θ) / ‖a‖, §7.5
  d.aperture = g_a;
  d.axis_length = len;
  // "An object with η < 0.25 or g_a(Θ) < 30mm is first rotated so a is parallel to the surface" (§7.5).
  d.placement = (d.stability < p.min_stability || g_a < p.min_aperture) ? Placement::lying_down : Placement::upright;
  d.status = Status::ok;
  return d;
}

void SurfacePlaceParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("SurfacePlaceParams.") + f + ": " + why);
  };
  if (!(arm_priority > 1.0)) bad("arm_priority", "must exceed RetractArm's 1.0");
  if (!(release_boost > 0.0)) bad("release_boost", "must be > 0");
  if (!(reach_stiffness >= 0.0 && reach_stiffness <= 1.0) || !(wrist_stiffness >= 0.0 && wrist_stiffness <= 1.0)) {
    bad("reach_stiffness/wrist_stiffness", "must be in [0, 1]");
  }
  if (!palm_point_H.allFinite() || !std::isfinite(inset) || !(clearance >= 0.0))
    bad("palm_point_H/inset/clearance", "must be finite (clearance >= 0)");
  if (!(max_speed > 0.0) || !(still_speed > 0.0) || !(stall_speed > 0.0) || !(stall_time > 0.0))
    bad("speeds", "must be > 0");
  if (!(release_time > 0.0) || !(withdraw_time > 0.0) || !(reach_timeout > 0.0) || !(lower_timeout > 0.0))
    bad("times", "must be > 0");
  if (!(lower_speed > 0.0) || !(lower_arm_stiffness >= 0.0 && lower_arm_stiffness <= 1.0))
    bad("lower_speed/lower_arm_stiffness", "need speed > 0, Kps in [0, 1]");
  if (!(placement.min_stability > 0.0) || !(placement.min_aperture > 0.0)) bad("placement", "thresholds must be > 0");
}

SurfacePlace::SurfacePlace(slate::Process& p, const SurfaceModules& modules, slate::Wire<SurfaceModel>& surface,
                           const SurfacePlaceParams& params)
    : ManualSkill(p, "SurfacePlace." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params),
      arm_(modules.arm.kit.arm()),
      ik_(modules.arm.kit.ik()),
      postures_(modules.arm.kit.postures()),
      lower_(arm_, params.lower) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  needs(m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)), params_.arm_priority);
  arm_cmd_ = writes(m_.arm.bridge.armWire(m_.arm.side));
  surface_ = reads(surface);
  grasp_ = reads(m_.arm.grasp.output());
  contact_ = reads(m_.arm.contact.output());
  tip_wire_ = &p.wire<ObjectTip>(name() + ".Tip");
  tip_ = reads(*tip_wire_);
  release_status_ = reads(m_.arm.release.status());
  stiffness_ = control::ArmStiffnessRequest(*this, m_.arm.stiffness_wires, m_.arm.side, params_.stiffness_priority);
  release_raise_ = raises(m_.arm.handArbitrator(), m_.arm.release, params_.release_boost, "Control-Success: let go");
}

bool SurfacePlace::activated() {
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) finished_ = false;
  return raised && !finished_;
}

bool SurfacePlace::ready() {
  // "Wait until SurfaceTest detects a useable surface, GraspDetect signals a grasp on an object, and
  // TipEstimate find the alignment axis of the object." Control and Success change the grasp by design.
  if (stage() == Stage::control || stage() == Stage::success) return true;
  const SurfaceModel& s = *surface_;
  return s.height.ok() && s.outcome == SurfaceOutcome::found && grasp_->grasped && tip_->tip_H.ok();
}

void SurfacePlace::releaseStiffness() noexcept { stiffness_.release(); }

bool SurfacePlace::planReach() noexcept {
  // Precondition: "Estimate if the object is to be placed upright or lying down" (§7.5).
  const Vec3 a_t = tip_->tip_H.value - params_.palm_point_H;  // a = x_t − p_t (§7.5)
  decision_ = choosePlacement(grasp_->aperture, a_t, params_.placement);
  if (!decision_.ok()) return false;
  // Ours: the axis aligned is taken from the grasp centre, g_a/2 out of the palm (the power-grasped
  // object's axis passes there), so that a bottle held at its middle stands straight.
  const Vec3 grasp_centre_H = params_.palm_point_H + 0.5 * grasp_->aperture * Vec3::UnitX();
  const Vec3 a_H = tip_->tip_H.value - grasp_centre_H;
  const SurfaceModel& s = *surface_;
  // SurfaceReach: the wrist just above the surface, `inset` past the edge onto the board (ours).
  Vec3 n = Vec3::UnitZ().cross(s.edge_dir_W);
  n.z() = 0.0;
  if (!(n.norm() > 1e-6)) return false;
  n.normalize();
  if (n.dot(s.edge_mid_W - ik_.shoulder()) < 0.0) n = -n;
  Vec3 x = s.hand_contact_W + params_.inset * n;
  const Vec3 base_H = grasp_centre_H - a_H;  // the object's far end from the tip (ours: grasped near its middle)
  // TipPose's role with the 2-DOF wrist (ours): the wrist angles whose a is nearest the goal direction.
  const ArmVec lo = arm_.lowerLimits(), hi = arm_.upperLimits();
  double best = 1e9;
  ArmVec best_q = ArmVec::Zero();
  bool found = false;
  for (int pass = 0; pass < 2; ++pass) {
    const kinematics::CanonicalMatch match = postures_.nearest(x);
    if (!match.ok()) return false;
    const ArmVec& ref = postures_.postures()[static_cast<std::size_t>(match.index)].q;
    best = 1e9;
    found = false;
    for (int i = 0; i <= 16; ++i) {
      for (int j = 0; j <= 16; ++j) {
        const Vec2 w(lo[4] + (hi[4] - lo[4]) * i / 16.0, lo[5] + (hi[5] - lo[5]) * j / 16.0);
        const kinematics::IkSolution sol = ik_.solveWithinLimits(x, match.phi, w, ref);
        if (!sol.reachable() || !sol.withinLimits()) continue;
        const Vec3 a_W = arm_.handPose(sol.q).linear() * a_H;
        const double c = a_W.normalized().z();
        // Upright: a along the surface normal (tip up); lying down: a parallel to the surface.
        const double err = decision_.placement == Placement::upright ? std::acos(std::clamp(c, -1.0, 1.0))
                                                                     : std::asin(std::min(1.0, std::abs(c)));
        if (err < best) {
          best = err;
          best_q = sol.q;
          found = true;
        }
      }
    }
    if (!found) return false;
    // The wrist height that puts the object's base `clearance` above the surface.
    const Iso3 T = arm_.handPose(best_q);
    const double base_below = T.translation().z() - (T * base_H).z();
    const double lowest = decision_.placement == Placement::upright ? base_below : 0.5 * grasp_->aperture + 0.02;
    x.z() = s.height.value + params_.clearance + lowest;
  }
  const kinematics::CanonicalMatch match = postures_.nearest(x);
  const kinematics::IkSolution sol = ik_.solveWithinLimits(
      x, match.phi, best_q.tail<2>(), postures_.postures()[static_cast<std::size_t>(match.index)].q);
  if (!match.ok() || !sol.reachable() || !sol.withinLimits()) return false;
  goal_ = sol.q;
  alignment_error_ = best;
  return true;
}

void SurfacePlace::onEnter(Stage s) {
  still_since_ = -1.0;
  stall_since_ = -1.0;
  if (s == Stage::wait || s == Stage::ready) releaseStiffness();
  if (s == Stage::precondition) {
    planned_ = planReach();
    // SurfaceReach through SurfaceTest's approach posture (close to the body), so that the object does
    // not pass under the shelf's edge (ours).
    via_ = planned_ && surface_->approach_valid;
    if (planned_)
      trajectory_.start(measuredArm(m_.arm.bridge, m_.arm.side), via_ ? surface_->approach_posture : goal_, now(),
                        params_.max_speed, params_.min_duration);
  }
  if (s == Stage::control) {
    lower_start_q_ = measuredArm(m_.arm.bridge, m_.arm.side).cwiseMax(arm_.lowerLimits()).cwiseMin(arm_.upperLimits());
    lower_.start(lower_start_q_);
    lower_start_x_ = arm_.handPose(lower_start_q_).translation();
    last_hand_z_ = lower_start_x_.z();
  }
  if (s == Stage::success) {
    hold_q_ = measuredArm(m_.arm.bridge, m_.arm.side);
    withdrawing_ = false;
  }
}

StageResult SurfacePlace::precondition() {
  if (!planned_) return StageResult::failed();
  const double t = now();
  if (via_ && trajectory_.finished(t)) {
    trajectory_.start(surface_->approach_posture, goal_, t, params_.max_speed, params_.min_duration);
    via_ = false;
  }
  const bool above = !via_ && trajectory_.finished(t);
  // Compensatory (Fig. 7-9), once above the surface: "decrease the wrist stiffness, allowing the object
  // to self-align during contact" (StiffnessAdapt).
  const double wrist = above ? params_.wrist_stiffness : params_.reach_stiffness;
  stiffness_.request(params_.reach_stiffness, wrist);
  robot::ArmCommand c = control::makeArmCommand(trajectory_.at(t), params_.reach_stiffness, ArmVec::Zero());
  c.joints[4].stiffness = c.joints[5].stiffness = wrist;
  arm_cmd_.write(withinLimits(c, arm_));
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  const ArmVec qd = measuredArmRates(m_.arm.bridge, m_.arm.side);
  if (above && learning::handSpeed(arm_, q, qd) < params_.still_speed) {
    if (still_since_ < 0.0) still_since_ = t;
    if (t - still_since_ >= params_.still_time) return StageResult::done();
  } else {
    still_since_ = -1.0;
  }
  if (inStage() > params_.reach_timeout) return StageResult::failed();
  return StageResult::running();
}

StageResult SurfacePlace::control() {
  // "Use CompliantLower to lower the object on to the surface" (Kps = 0, τ_bias = Jᵀ[0,0,−f_z,0,0,0], §7.4).
  stiffness_.request(params_.lower_arm_stiffness, params_.wrist_stiffness);
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  const control::CompliantLower::Result r = lower_.step(q);
  if (!r.ok() || r.phase == control::CompliantLower::Phase::no_surface) return StageResult::failed();
  // Ours (docs/surface.md): with the object's weight unmodelled, Kps = 0 everywhere lets the arm swing and
  // the object tip over before it touches; the arm follows a target descending at lower_speed at low
  // stiffness, the wrist at the lowered wrist stiffness, with CompliantLower's bias Jᵀ[0,0,−f_z,0,0,0].
  const double drop = std::min(params_.lower_speed * inStage(), params_.lower.max_descent);
  robot::ArmCommand cmd = r.command;
  ArmVec goal = lower_start_q_;
  const Vec3 x = lower_start_x_ - Vec3(0.0, 0.0, drop);
  const kinematics::CanonicalMatch match = postures_.nearest(x);
  if (match.ok()) {
    const kinematics::IkSolution sol = ik_.solveWithinLimits(x, match.phi, lower_start_q_.tail<2>(), lower_start_q_);
    if (sol.reachable() && sol.withinLimits()) goal = sol.q;
  }
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    cmd.joints[i].mode = robot::JointMode::angle;
    cmd.joints[i].angle = goal[static_cast<Eigen::Index>(i)];
    cmd.joints[i].stiffness = i < 4 ? params_.lower_arm_stiffness : params_.wrist_stiffness;
  }
  arm_cmd_.write(withinLimits(cmd, arm_));
  const double vz = (r.hand.z() - last_hand_z_) / (params_.skill.period_ms * 1e-3);
  last_hand_z_ = r.hand.z();
  // Stalled on the surface: slow, and the descending target already below the hand (held up by the surface).
  const bool held_up = x.z() < r.hand.z() - params_.contact_lag;
  if (inStage() > params_.min_descent_time && std::abs(vz) < params_.stall_speed && held_up) {
    if (stall_since_ < 0.0) stall_since_ = now();
  } else {
    stall_since_ = -1.0;
  }
  const ContactState& c = *contact_;
  const bool felt = c.contact && c.since >= stageStart() + params_.settle_time;
  if (felt || (stall_since_ >= 0.0 && now() - stall_since_ >= params_.stall_time)) {
    contact_time_ = now();
    return StageResult::done();
  }
  if (inStage() > params_.lower_timeout) return StageResult::failed();
  return StageResult::running();
}

StageResult SurfacePlace::success() {
  // "When ContactDetect is signaled, release the grasp and relinquish control to RetractArm."
  const double t = now();
  stiffness_.request(params_.reach_stiffness, params_.reach_stiffness);
  if (!withdrawing_) {
    release_raise_.raise();
    arm_cmd_.write(withinLimits(control::makeArmCommand(hold_q_, params_.reach_stiffness, ArmVec::Zero()), arm_));
    const MotorStatus& r = *release_status_;
    if ((r.owns && r.phase == MotorPhase::arrived) || inStage() >= params_.release_time) {
      // The palm withdraws away from the object (−x_H, out of the palm is +x_H) and a little up (ours).
      const Iso3 T = arm_.handPose(hold_q_);
      const Vec3 x = T.translation() - params_.withdraw_distance * T.linear().col(0) + Vec3(0.0, 0.0, 0.02);
      const kinematics::CanonicalMatch match = postures_.nearest(x);
      ArmVec goal = hold_q_;
      if (match.ok()) {
        const kinematics::IkSolution sol = ik_.solveWithinLimits(x, match.phi, hold_q_.tail<2>(), hold_q_);
        if (sol.reachable() && sol.withinLimits()) goal = sol.q;
      }
      trajectory_.start(hold_q_, goal, t, params_.max_speed, params_.withdraw_time);
      withdrawing_ = true;
    }
    return StageResult::running();
  }
  release_raise_.raise();
  arm_cmd_.write(
      withinLimits(control::makeArmCommand(trajectory_.at(t), params_.reach_stiffness, ArmVec::Zero()), arm_));
  if (trajectory_.finished(t)) return StageResult::done();
  return StageResult::running();
}

void SurfacePlace::onFinished(bool succeeded) {
  finished_ = true;
  failed_in_ = succeeded ? Stage::wait : stage();
  releaseStiffness();
}

}  // namespace domo::skills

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
  if (!palm_point_H.allFinite()) bad("palm_point_H", "must be finite");
  if (!(reach_boost > 0.0)) bad("reach_boost", "must be > 0");
  if (!(max_speed > 0.0) || !(still_speed > 0.0) || !(stall_speed > 0.0) || !(stall_time > 0.0))
    bad("speeds", "must be > 0");
  if (!(release_time > 0.0) || !(withdraw_time > 0.0) || !(reach_timeout > 0.0) || !(lower_timeout > 0.0))
    bad("times", "must be > 0");
  if (!(min_descent >= 0.0) || !(min_descent_time >= 0.0)) bad("min_descent/min_descent_time", "must be >= 0");
  if (!(placement.min_stability > 0.0) || !(placement.min_aperture > 0.0)) bad("placement", "thresholds must be > 0");
}

SurfacePlace::SurfacePlace(slate::Process& p, const SurfaceModules& modules, slate::Wire<SurfaceModel>& surface,
                           SurfaceReach& reach, const SurfacePlaceParams& params)
    : ManualSkill(p, "SurfacePlace." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params),
      arm_(modules.arm.kit.arm()),
      ik_(modules.arm.kit.ik()),
      postures_(modules.arm.kit.postures()),
      lower_(arm_, params.lower) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  // The arm is competed for, not needed: SurfaceReach, raised above this skill in Precondition, drives it
  // there; from above the surface on the skill's own commands request it (and losing it fails the skill).
  arm_cmd_ = m_.arm.bridge.claimArm(*this, m_.arm.side, params_.arm_priority);
  surface_ = reads(surface);
  grasp_ = reads(m_.arm.grasp.output());
  contact_ = reads(m_.arm.contact.output());
  tip_wire_ = &p.wire<ObjectTip>(name() + ".Tip");
  tip_ = reads(*tip_wire_);
  release_status_ = reads(m_.arm.release.status());
  stiffness_ = control::ArmStiffnessRequest(*this, m_.arm.stiffness_wires, m_.arm.side, params_.stiffness_priority);
  release_raise_ = raises(m_.arm.handArbitrator(), m_.arm.release, params_.release_boost, "Control-Success: let go");
  reach_raise_ =
      raises(m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)), reach, params_.arm_priority + params_.reach_boost,
             "Precondition: above the surface, the object aligned");
  reach_goal_out_ = writes(reach.goal());
  reach_status_ = reads(reach.status());
  reach_plan_ = reads(reach.plan());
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

void SurfacePlace::releaseArm() noexcept {
  stiffness_.release();
  m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)).release(id());  // a competed, not needed, resource
}

bool SurfacePlace::requestReach() noexcept {
  // Precondition: "Estimate if the object is to be placed upright or lying down" (§7.5).
  const Vec3 a_t = tip_->tip_H.value - params_.palm_point_H;  // a = x_t − p_t (§7.5)
  decision_ = choosePlacement(grasp_->aperture, a_t, params_.placement);
  if (!decision_.ok()) return false;
  // Ours: the axis aligned is taken from the grasp centre, g_a/2 out of the palm (the power-grasped
  // object's axis passes there), so that a bottle held at its middle stands straight; its far end from
  // the tip is the base (grasped near its middle).
  const Vec3 grasp_centre_H = params_.palm_point_H + 0.5 * grasp_->aperture * Vec3::UnitX();
  const Vec3 a_H = tip_->tip_H.value - grasp_centre_H;
  reach_goal_.valid = true;
  reach_goal_.placement = decision_.placement;
  reach_goal_.axis_H = a_H;
  reach_goal_.base_H = grasp_centre_H - a_H;
  reach_goal_.half_width = 0.5 * grasp_->aperture;
  ++reach_goal_.sequence;
  reach_goal_out_.write(reach_goal_);
  return true;
}

void SurfacePlace::onEnter(Stage s) {
  still_since_ = -1.0;
  stall_since_ = -1.0;
  if (s == Stage::wait || s == Stage::ready) releaseArm();
  if (s == Stage::precondition) {
    planned_ = requestReach();
    above_ = false;
  }
  if (s == Stage::precondition) {
    load_sum_.setZero();
    load_samples_ = 0;
  }
  if (s == Stage::control) {
    lower_start_q_ = measuredArm(m_.arm.bridge, m_.arm.side).cwiseMax(arm_.lowerLimits()).cwiseMin(arm_.upperLimits());
    lower_.start(lower_start_q_);
    last_hand_z_ = arm_.handPose(lower_start_q_).translation().z();
    load_.setZero();
    if (params_.compensate_load && load_samples_ > 0) {
      const ArmVec mean = load_sum_ / load_samples_;
      if (mean.allFinite()) load_ = mean;
    }
  }
  if (s == Stage::success) {
    hold_q_ = measuredArm(m_.arm.bridge, m_.arm.side);
    withdrawing_ = false;
  }
}

StageResult SurfacePlace::precondition() {
  if (!planned_) return StageResult::failed();
  const double t = now();
  // SurfaceReach "positions the arm just above the shelf surface" (§7.5), raised until it arrives.
  if (!above_) {
    reach_raise_.raise();
    const MotorStatus& st = *reach_status_;
    const SurfaceReachPlan& plan = *reach_plan_;
    if (st.owns && plan.sequence == reach_goal_.sequence) {
      if (st.phase == MotorPhase::failed || !plan.planned) {
        planned_ = false;
        return StageResult::failed();
      }
      if (st.phase == MotorPhase::arrived) {
        above_ = true;
        hold_q_ = plan.goal;
      }
    }
    if (!above_) {
      if (inStage() > params_.reach_timeout) return StageResult::failed();
      return StageResult::running();
    }
  }
  // Above the surface the arm rests at the reach stiffness while the held load is measured; the wrist
  // stiffness is lowered ("Compensatory", Fig. 7-9) as the lowering starts, with that load fed forward
  // (ours: a limp wrist without it lets the object's weight turn the object over in free air).
  stiffness_.request(params_.reach_stiffness);
  arm_cmd_.write(withinLimits(control::makeArmCommand(hold_q_, params_.reach_stiffness, ArmVec::Zero()), arm_));
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  const ArmVec qd = measuredArmRates(m_.arm.bridge, m_.arm.side);
  const bool holding = owns(m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)));
  if (holding && learning::handSpeed(arm_, q, qd) < params_.still_speed) {
    if (still_since_ < 0.0) {
      still_since_ = t;
      load_sum_.setZero();
      load_samples_ = 0;
    }
    // At rest the SEAs hold the arm and the object: τ_measured − G(Θ) is the object's load (ours).
    const ArmVec tau = m_.arm.bridge.state().torque.segment<6>(static_cast<Eigen::Index>(body::armBegin(m_.arm.side)));
    const ArmVec load = tau - arm_.gravityTorques(q);
    if (load.allFinite()) {
      load_sum_ += load;
      ++load_samples_;
    }
    if (t - still_since_ >= params_.still_time) return StageResult::done();
  } else {
    still_since_ = -1.0;
  }
  if (inStage() > params_.reach_timeout) return StageResult::failed();
  return StageResult::running();
}

bool SurfacePlace::lostArm() const noexcept {
  // Writing the command is the request; ownership follows in the next cycle.
  return inStage() > 0.05 && !owns(m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)));
}

StageResult SurfacePlace::control() {
  // "Use CompliantLower to lower the object on to the surface": Kps = 0 and τ_bias = Jᵀ[0,0,−f_z,0,0,0]ᵀ
  // (Eq. 4.4, §7.4), the wrist at the lowered wrist stiffness (Fig. 7-10), plus (ours) the held load.
  stiffness_.request(0.0, params_.wrist_stiffness);
  if (lostArm()) return StageResult::failed();
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  const control::CompliantLower::Result r = lower_.step(q, measuredArmRates(m_.arm.bridge, m_.arm.side));
  if (!r.ok() || r.phase == control::CompliantLower::Phase::no_surface) return StageResult::failed();
  robot::ArmCommand cmd = r.command;
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    cmd.joints[i].bias_torque += load_[k];
    if (i >= 4) {  // the wrist holds the angles it had above the surface, at the wrist stiffness
      cmd.joints[i].angle = lower_start_q_[k];
      cmd.joints[i].stiffness = params_.wrist_stiffness;
    }
  }
  arm_cmd_.write(withinLimits(cmd, arm_));
  const double vz = (r.hand.z() - last_hand_z_) / (params_.skill.period_ms * 1e-3);
  last_hand_z_ = r.hand.z();
  // Stalled on the surface (ours): slow, after it came down min_descent.
  if (inStage() > params_.min_descent_time && r.descent > params_.min_descent && std::abs(vz) < params_.stall_speed) {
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
  if (lostArm()) return StageResult::failed();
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
  releaseArm();
}

}  // namespace domo::skills

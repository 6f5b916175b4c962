// SurfaceReach: to just above the surface SurfaceTest touched (surface_reach.hpp; thesis §7.5, App. A 28).
#include "domo/skills/surface_reach.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

const char* toString(Placement p) noexcept { return p == Placement::upright ? "upright" : "lying_down"; }

void SurfaceReachParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("SurfaceReachParams.") + f + ": " + why);
  };
  if (!(stiffness >= 0.0 && stiffness <= 1.0)) bad("stiffness", "must be in [0, 1]");
  if (!(clearance >= 0.0) || !std::isfinite(clearance) || !std::isfinite(inset))
    bad("clearance/inset", "must be finite, clearance >= 0");
  if (!(lying_margin >= 0.0) || !std::isfinite(lying_margin)) bad("lying_margin", "must be finite and >= 0");
  if (wrist_steps < 1) bad("wrist_steps", "must be >= 1");
  if (!(max_speed > 0.0) || !(min_duration >= 0.0)) bad("max_speed/min_duration", "must be > 0 / >= 0");
  if (period_ms <= 0) bad("period_ms", "must be > 0");
}

SurfaceReach::SurfaceReach(slate::Process& p, const BodyModules& body, body::Side side,
                           slate::Wire<SurfaceModel>& surface, const SurfaceReachParams& params)
    : ArmMotorModule(p, "SurfaceReach", body, side, params.fixed_priority, params.stiffness_priority),
      params_(params),
      kit_(body.kit.arm(side)) {
  params_.validate();
  surface_ = reads(surface);
  goal_wire_ = &p.wire<SurfaceReachGoal>(name() + ".Goal");
  goal_ = reads(*goal_wire_);
  plan_wire_ = &p.wire<SurfaceReachPlan>(name() + ".Plan");
  plan_out_ = writes(*plan_wire_);
  addThread("reach", params_.period_ms, [this] { update(); });
}

bool SurfaceReach::planFor(const SurfaceReachGoal& g, const SurfaceModel& s) noexcept {
  plan_ = SurfaceReachPlan{};
  plan_.sequence = g.sequence;
  if (!g.valid || !g.axis_H.allFinite() || !g.base_H.allFinite() || !std::isfinite(g.half_width) ||
      !(g.axis_H.norm() > 1e-6) || !s.height.ok() || s.outcome != SurfaceOutcome::found ||
      !std::isfinite(s.height.value) || !s.hand_contact_W.allFinite() || !s.edge_dir_W.allFinite())
    return false;
  const body::ArmModel& arm = kit_.arm();
  const kinematics::SwivelIK& ik = kit_.ik();
  const kinematics::CanonicalPostures& postures = kit_.postures();
  // Above the point where SurfaceTest touched, `inset` further onto the board (away from the shoulder).
  Vec3 n = Vec3::UnitZ().cross(s.edge_dir_W);
  n.z() = 0.0;
  if (!(n.norm() > 1e-6)) return false;
  n.normalize();
  if (n.dot(s.edge_mid_W - ik.shoulder()) < 0.0) n = -n;
  Vec3 x = s.hand_contact_W + params_.inset * n;
  // TipPose's role with the 2-DOF wrist (ours): the wrist angles whose axis is nearest the goal direction.
  const ArmVec lo = arm.lowerLimits(), hi = arm.upperLimits();
  const int steps = params_.wrist_steps;
  double best = 1e9;
  ArmVec best_q = ArmVec::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    const kinematics::CanonicalMatch match = postures.nearest(x);
    if (!match.ok()) return false;
    const ArmVec& ref = postures.postures()[static_cast<std::size_t>(match.index)].q;
    best = 1e9;
    bool found = false;
    for (int i = 0; i <= steps; ++i) {
      for (int j = 0; j <= steps; ++j) {
        const Vec2 w(lo[4] + (hi[4] - lo[4]) * i / steps, lo[5] + (hi[5] - lo[5]) * j / steps);
        const kinematics::IkSolution sol = ik.solveWithinLimits(x, match.phi, w, ref);
        if (!sol.reachable() || !sol.withinLimits()) continue;
        const double c = (arm.handPose(sol.q).linear() * g.axis_H).normalized().z();
        // Upright: the axis along the surface normal (tip up); lying down: parallel to the surface.
        const double err = g.placement == Placement::upright ? std::acos(std::clamp(c, -1.0, 1.0))
                                                             : std::asin(std::min(1.0, std::abs(c)));
        if (err < best) {
          best = err;
          best_q = sol.q;
          found = true;
        }
      }
    }
    if (!found) return false;
    // The wrist height that puts the object's lowest point `clearance` above the surface.
    const Iso3 T = arm.handPose(best_q);
    const double below = g.placement == Placement::upright ? T.translation().z() - (T * g.base_H).z()
                                                           : g.half_width + params_.lying_margin;
    x.z() = s.height.value + params_.clearance + below;
  }
  const kinematics::CanonicalMatch match = postures.nearest(x);
  if (!match.ok()) return false;
  const kinematics::IkSolution sol = ik.solveWithinLimits(x, match.phi, best_q.tail<2>(),
                                                          postures.postures()[static_cast<std::size_t>(match.index)].q);
  if (!sol.reachable() || !sol.withinLimits()) return false;
  plan_.planned = true;
  plan_.goal = sol.q;
  plan_.alignment_error = best;
  plan_.hand_W = arm.handPose(sol.q).translation();
  plan_.via_approach = s.approach_valid && s.approach_posture.allFinite();
  return true;
}

void SurfaceReach::update() noexcept {
  const double t = now();
  const bool owns_arm = ownsArm();
  const bool taken = takes(owns_arm);
  const ArmVec q = measuredArm(bridge_, side_);
  ArmVec desired = q;
  if (owns_arm) {
    const SurfaceReachGoal& g = *goal_;
    const SurfaceModel& s = *surface_;
    if (taken || !have_plan_ || g.sequence != plan_.sequence) {
      have_plan_ = true;
      to_goal_ = false;
      if (planFor(g, s)) {
        to_goal_ = !plan_.via_approach;
        trajectory_.start(q, to_goal_ ? plan_.goal : s.approach_posture, t, params_.max_speed, params_.min_duration);
      } else {
        trajectory_.stop();
      }
      plan_out_.write(plan_);
    }
    stiffness_.request(params_.stiffness);
    if (plan_.planned) {
      if (!to_goal_ && trajectory_.finished(t)) {
        trajectory_.start(s.approach_posture, plan_.goal, t, params_.max_speed, params_.min_duration);
        to_goal_ = true;
      }
      desired = trajectory_.at(t);
      // Arrived at the end of the move (the skill waits for the arm to come to rest itself).
      setPhase(to_goal_ && trajectory_.finished(t) ? MotorPhase::arrived : MotorPhase::moving, t);
    } else {
      setPhase(MotorPhase::failed, t);  // no usable goal or surface, or no posture: hold where it is
    }
  } else {
    have_plan_ = false;
    idle(t);
  }
  command(desired);
  publish();
}

}  // namespace domo::skills

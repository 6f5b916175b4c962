// SurfaceTest (thesis §7.4, Fig. 7-6) and ShelfSeek (VisualSearch + VisualFixate, Appendix A 35-36).
#include "domo/skills/surface_test.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/control/arm_command.hpp"
#include "domo/skills/arm_modules.hpp"

namespace domo::skills {

using slate::Stage;
using slate::StageResult;

namespace {
kinematics::HeadVec headAngles(const robot::RobotState& s) noexcept {
  return s.angle.segment<9>(static_cast<Eigen::Index>(body::kHeadBegin));
}
}  // namespace

robot::ArmCommand withinLimits(robot::ArmCommand c, const body::ArmModel& arm) noexcept {
  // The measured posture may sit a hair outside the limits; the robot interface rejects such angles.
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    c.joints[i].angle = std::clamp(c.joints[i].angle, arm.lowerLimits()[k], arm.upperLimits()[k]);
  }
  return c;
}

const char* toString(SurfaceOutcome o) noexcept {
  switch (o) {
    case SurfaceOutcome::none: return "none";
    case SurfaceOutcome::found: return "found";
    case SurfaceOutcome::out_of_reach: return "out_of_reach";
    case SurfaceOutcome::unreachable: return "unreachable";
    case SurfaceOutcome::lost: return "lost";
  }
  return "?";
}

// --- ShelfSeek --------------------------------------------------------------------------------------

void ShelfSeekParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("ShelfSeekParams.") + f + ": " + why);
  };
  if (period_ms <= 0) bad("period_ms", "must be > 0");
  if (!(search_period > 0.0) || !(search_distance > 0.2))
    bad("search_period/search_distance", "must be > 0 (distance > 0.2 m)");
  if (!(scan_phi_max > scan_phi_min) || !(scan_theta >= 0.0)) bad("scan_*", "need phi_max > phi_min and theta >= 0");
  if (!(centre_tolerance > 0.0 && centre_tolerance < 0.5)) bad("centre_tolerance", "must be in (0, 0.5)");
  if (!(head_stiffness >= 0.0 && head_stiffness <= 1.0)) bad("head_stiffness", "must be in [0, 1]");
  if (!origin_W.allFinite() || !std::isfinite(fixate_height)) bad("origin_W/fixate_height", "must be finite");
}

ShelfSeek::ShelfSeek(slate::Process& p, robot::RobotBridge& bridge, slate::Wire<ShelfState>& shelf,
                     const body::RobotModel& model, const ShelfSeekParams& params)
    : Module(p, (params.validate(), "ShelfSeek")),
      params_(params),
      bridge_(bridge),
      shelf_(reads(shelf)),
      head_(bridge.claimHead(*this, params.fixed_priority)),
      controller_(model, params.head),
      rng_(params.seed) {
  status_wire_ = &p.wire<ShelfSeekStatus>("ShelfSeek.Status");
  status_ = writes(*status_wire_);
  hold_wire_ = &p.wire<bool>("ShelfSeek.Hold");
  hold_ = reads(*hold_wire_);
  addThread("gaze", params_.period_ms, [this] { update(); });
}

Iso3 ShelfSeek::cameraPose(const robot::RobotState& s) noexcept {
  return controller_.cameraPose(headAngles(s), body::Side::right);
}

void ShelfSeek::update() noexcept {
  const double t = now();
  const robot::RobotState& state = bridge_.state();
  const kinematics::HeadVec q = headAngles(state);
  const ShelfState& shelf = *shelf_;
  const bool hold = *hold_ && owns(bridge_.arbitrator(robot::Resource::head));
  kinematics::HeadVec desired = q;
  if (hold) {
    // The camera held fixed while the arm uses it as the reference of CameraReach (§7.4).
    if (!holding_) held_ = q;
    holding_ = true;
    desired = held_;
    s_.mode = ShelfSeekMode::hold;
  } else {
    holding_ = false;
    if (shelf.present()) {
      // VisualFixate: servo x_S, a fixed height above the edge midpoint, into the image centre (§7.4).
      s_.mode = ShelfSeekMode::fixate;
      s_.target_W = shelf.edge_mid.value + Vec3(0.0, 0.0, params_.fixate_height);
    } else if (s_.mode != ShelfSeekMode::search || t >= next_search_) {
      // VisualSearch: "scan the gaze around a room" until ShelfDetect is signaled (§7.4, App. A 36).
      const double th = rng_.uniform(-params_.scan_theta, params_.scan_theta);
      const double ph = rng_.uniform(params_.scan_phi_min, params_.scan_phi_max);
      s_.target_W = params_.origin_W + params_.search_distance *
                                           Vec3(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th), std::sin(ph));
      next_search_ = t + params_.search_period;
      s_.mode = ShelfSeekMode::search;
    }
    const kinematics::GazeCommand g = controller_.step(q, s_.target_W, params_.period_ms * 1e-3);
    for (std::size_t i = 0; i < body::kHeadDof; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if (g.ok() && g.commanded[i]) desired[k] = g.angle[k];
    }
  }
  // Centred: the target's pixel in the right eye near the image centre.
  Vec2 r, l;
  const bool centred = s_.mode != ShelfSeekMode::search && controller_.project(q, s_.target_W, r, l) &&
                       r.norm() < params_.centre_tolerance * params_.head.image_width;
  if (centred && !s_.centred) s_.centred_since = t;
  s_.centred = centred;
  robot::HeadCommand cmd{};
  for (std::size_t i = 0; i < body::kHeadDof; ++i) {
    double a = desired[static_cast<Eigen::Index>(i)];
    if (i == body::kHeadDof - 1 || i == 2 || i == 3) a = 0.0;  // eyelids open, neck and head roll level
    cmd.joints[i] = robot::JointCommand{a, params_.head_stiffness, 0.0, robot::JointMode::angle};
  }
  head_.write(cmd);
  status_.write(s_);
}

// --- the hand's geometry --------------------------------------------------------------------------------

HandGeometry::HandGeometry(const body::RobotModel& model, body::Side side)
    : model_(&model), data_(model), q_(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))) {
  const std::string prefix = side == body::Side::right ? "right_" : "left_";
  for (int i = 0; i < static_cast<int>(model.links().size()); ++i) {
    const body::LinkInfo& L = model.link(i);
    const bool hand = L.name.rfind(prefix, 0) == 0 &&
                      (L.name.find("palm") != std::string::npos || L.name.find("finger") != std::string::npos);
    if (hand && !L.collisions.empty()) links_.push_back(i);
  }
  if (links_.empty())
    throw std::invalid_argument("HandGeometry: the model has no " + prefix + "palm/finger collision shapes");
}

double HandGeometry::lowestPoint(const robot::JointVector& q) noexcept {
  q_ = q;
  body::forwardKinematics(*model_, data_, q_);
  double z = 1e9;
  for (int i : links_) {
    const Iso3& T = body::linkPose(data_, i);
    for (const body::CollisionShape& c : model_->link(i).collisions) {
      const Iso3 S = T * c.origin;
      switch (c.type) {
        case body::CollisionShape::Type::sphere: z = std::min(z, S.translation().z() - c.size.x()); break;
        case body::CollisionShape::Type::cylinder: {
          // Lowest point of a cylinder: the lower end's rim.
          const Vec3 axis = S.linear().col(2);
          const double rim = c.size.x() * std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z()));
          z = std::min(z, S.translation().z() - 0.5 * c.size.y() * std::abs(axis.z()) - rim);
          break;
        }
        case body::CollisionShape::Type::box: {
          const Vec3 h = 0.5 * c.size;
          double dz = 0.0;
          for (int k = 0; k < 3; ++k) dz += std::abs(S.linear()(2, k)) * h[k];
          z = std::min(z, S.translation().z() - dz);
          break;
        }
      }
    }
  }
  return z;
}

// --- SurfaceTest ----------------------------------------------------------------------------------------

void SurfaceTestParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("SurfaceTestParams.") + f + ": " + why);
  };
  if (!(arm_priority > 1.0)) bad("arm_priority", "must exceed RetractArm's 1.0");
  if (!(contact_error > 0.0) || !(still_speed > 0.0) || !(stall_speed > 0.0))
    bad("contact_error/still_speed/stall_speed", "must be > 0");
  if (!(settle_time >= 0.0) || !(still_time >= 0.0) || !(stall_time > 0.0) || !(min_descent_time >= 0.0))
    bad("times", "must be >= 0");
  if (!(reach_timeout > 0.0) || !(lower_timeout > 0.0)) bad("timeouts", "must be > 0");
  if (!(reapproach_lift >= 0.0) || !(reapproach_past >= 0.0) || reapproach_attempts < 0)
    bad("reapproach_lift/reapproach_past/reapproach_attempts", "must be >= 0");
}

SurfaceTest::SurfaceTest(slate::Process& p, const SurfaceModules& modules, const SurfaceTestParams& params)
    : ManualSkill(p, "SurfaceTest." + std::string(body::sideName(modules.arm.side)), params.skill),
      m_(modules),
      params_(params),
      arm_(modules.arm.kit.arm()),
      ik_(modules.arm.kit.ik()),
      postures_(modules.arm.kit.postures()),
      reach_(ik_, postures_, params.reach),
      lower_(arm_, params.lower),
      hand_(modules.arm.kit.model(), modules.arm.side) {
  params_.validate();
  needs(m_.arm.task, params_.task_priority);
  needs(m_.arm.bridge.arbitrator(robot::arm(m_.arm.side)), params_.arm_priority);
  arm_cmd_ = writes(m_.arm.bridge.armWire(m_.arm.side));
  shelf_ = reads(m_.shelf);
  seek_ = reads(m_.seek.status());
  contact_ = reads(m_.arm.contact.output());
  hold_ = writes(m_.seek.holdWire());
  stiffness_ = control::ArmStiffnessRequest(*this, m_.arm.stiffness_wires, m_.arm.side, params_.stiffness_priority);
  if (params_.seek_boost > 0.0) {
    seek_raise_ = raises(m_.arm.bridge.arbitrator(robot::Resource::head), m_.seek, params_.seek_boost,
                         "Ready-Control: find and fixate the shelf edge");
  }
  output_wire_ = &p.wire<SurfaceModel>(name() + ".Surface");
  output_ = writes(*output_wire_);
}

bool SurfaceTest::activated() {
  const bool raised = m_.arm.task.wasRaised(id());
  if (!raised) finished_ = false;
  output_.write(model_);
  return raised && !finished_;
}

bool SurfaceTest::ready() {
  // "Wait until VisualSearch, ShelfDetect, and VisualFixate find and center a candidate shelf edge."
  // From Precondition on the head is held and the arm may occlude the stickers: readiness is kept.
  if (stage() == Stage::precondition || stage() == Stage::detect || stage() == Stage::control ||
      stage() == Stage::success)
    return true;
  const ShelfSeekStatus& s = *seek_;
  return shelf_->present() && s.centred && s.mode == ShelfSeekMode::fixate &&
         now() - s.centred_since >= params_.centred_time;
}

void SurfaceTest::seekReadiness() {
  seek_raise_.raise();
  hold_.write(false);
  releaseStiffness();
}

void SurfaceTest::releaseStiffness() noexcept { stiffness_.release(); }

bool SurfaceTest::contactSince(double t0) const noexcept {
  const ContactState& c = *contact_;
  return c.contact && c.since >= t0 + params_.settle_time;
}

void SurfaceTest::onEnter(Stage s) {
  still_since_ = -1.0;
  stall_since_ = -1.0;
  if (s == Stage::wait || s == Stage::ready) {
    hold_.write(false);
    releaseStiffness();
  }
  if (s == Stage::precondition) {
    // The fixation target x_S and the camera fixed at this instant: the reach ray runs through x_S.
    ++model_.trials;
    model_.premature_contact = false;
    model_.reapproaches = 0;
    retracted_ = false;
    tracking_ = false;
    rejoining_ = false;
    const robot::RobotState& st = m_.arm.bridge.state();
    const Iso3 T_W_C = m_.seek.cameraPose(st);
    target_S_ = seek_->target_W;
    model_.edge_mid_W = shelf_->edge_mid.value;
    model_.edge_dir_W = shelf_->edge_dir_W;
    T_W_C_ = T_W_C;
    ray_C_ = (T_W_C.inverse() * target_S_).normalized();
    start_q_ = measuredArm(m_.arm.bridge, m_.arm.side).cwiseMax(arm_.lowerLimits()).cwiseMin(arm_.upperLimits());
    reach_.start(T_W_C_, start_q_, ray_C_);
    // Ours: the hand first comes in close to the body (approach_offset from the shoulder), so that the
    // joint move to [0, 0, z_start] does not sweep the fingers under the shelf (§7.4.1: "the arm can get
    // trapped under the shelf").
    approaching_ = false;
    approach_valid_ = false;
    model_.approach_valid = false;
    const Vec3 x = ik_.shoulder() + params_.approach_offset;
    const kinematics::CanonicalMatch match = postures_.nearest(x);
    if (match.ok() && params_.approach_time > 0.0) {
      const kinematics::IkSolution sol = ik_.solveWithinLimits(
          x, match.phi, start_q_.tail<2>(), postures_.postures()[static_cast<std::size_t>(match.index)].q);
      if (sol.reachable() && sol.withinLimits()) {
        approach_q_ = sol.q;
        model_.approach_posture = sol.q;
        model_.approach_valid = true;
        approach_.start(measuredArm(m_.arm.bridge, m_.arm.side), sol.q, now(), 0.8, params_.approach_time);
        approaching_ = true;
        approach_valid_ = true;
      }
    }
  }
  if (s == Stage::success) withdraw_step_ = 0;
  if (s == Stage::control) {
    // "the joint posture of the arm prior to CompliantLower is recorded" (§7.4).
    model_.above_posture = measuredArm(m_.arm.bridge, m_.arm.side);
    model_.hand_above_W = arm_.handPose(model_.above_posture).translation();
    model_.reach_depth = reach_.depth();
    lower_.start(model_.above_posture);
    last_hand_z_ = model_.hand_above_W.z();
  }
}

StageResult SurfaceTest::precondition() {
  // CameraReach along the ray at low stiffness (§7.4).
  seek_raise_.raise();
  hold_.write(true);
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  if (approaching_) {
    stiffness_.request(params_.approach_stiffness);
    arm_cmd_.write(
        withinLimits(control::makeArmCommand(approach_.at(now()), params_.approach_stiffness, ArmVec::Zero()), arm_));
    if (approach_.finished(now())) {
      approaching_ = false;
      reach_.start(T_W_C_, start_q_, ray_C_);
      restartStageClock();
      reach_since_ = now();
    }
    return StageResult::running();
  }
  const control::CameraReach::Result r = reach_.step(params_.skill.period_ms * 1e-3);
  last_reach_ = r;
  if (!r.ok()) {
    model_.outcome = SurfaceOutcome::unreachable;
    return StageResult::failed();
  }
  stiffness_.request(params_.reach.stiffness);
  arm_cmd_.write(withinLimits(r.command, arm_));
  const Vec3 hand = arm_.handPose(q).translation();
  // "If ContactDetect is signaled prior to reaching z_end, the arm posture is adjusted by retracting a
  // fixed distance from the contact posture" (§7.4).
  const double lag_now = (hand - r.target).norm();
  last_lag_ = lag_now;
  // "the hand is brought to a defined location [0, 0, z_start] in the camera frame" before it extends:
  // the reach starts again at z_start until the hand has joined the ray.
  if (!tracking_ && lag_now < 0.5 * params_.contact_error) {
    tracking_ = true;
    reach_since_ = now();
  }
  if (!tracking_) reach_.start(T_W_C_, start_q_, ray_C_);
  // Ours: after a retraction the hand rises to the raised ray, then the reach extends again past the
  // contact depth (CameraReach::reapproach); the contact checks resume once it extends.
  if (rejoining_ && lag_now < 0.5 * params_.contact_error && reach_.resume() == Status::ok) {
    rejoining_ = false;
    reach_since_ = now();
  }
  if (!retracted_ && tracking_ && now() - reach_since_ > params_.settle_time &&
      r.phase == control::CameraReach::Phase::reaching) {
    const bool lag = lag_now > params_.contact_error;
    if (contactSince(reach_since_) || lag) {
      reach_.retract();
      retracted_ = true;
      model_.premature_contact = true;
    }
  }
  const bool moving_done = tracking_ && !rejoining_ && r.phase != control::CameraReach::Phase::reaching;
  const ArmVec qd = measuredArmRates(m_.arm.bridge, m_.arm.side);
  const bool still = learning::handSpeed(arm_, q, qd) < params_.still_speed;
  if (moving_done && still) {
    if (still_since_ < 0.0) still_since_ = now();
    if (now() - still_since_ >= params_.still_time) {
      const bool again = retracted_ && model_.reapproaches < static_cast<std::uint32_t>(params_.reapproach_attempts);
      if (!again || reach_.reapproach(params_.reapproach_lift, params_.reapproach_past) != Status::ok)
        return StageResult::done();
      ++model_.reapproaches;
      retracted_ = false;
      rejoining_ = true;
      still_since_ = -1.0;
    }
  } else {
    still_since_ = -1.0;
  }
  if (inStage() > params_.reach_timeout * (1.0 + model_.reapproaches)) {
    model_.outcome = SurfaceOutcome::unreachable;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult SurfaceTest::control() {
  // CompliantLower: Kps = 0, τ_bias = Jᵀ[0, 0, −f_z, 0, 0, 0]ᵀ (Eq. 4.4, §7.4).
  seek_raise_.raise();
  hold_.write(true);
  stiffness_.request(0.0);
  const ArmVec q = measuredArm(m_.arm.bridge, m_.arm.side);
  const control::CompliantLower::Result r = lower_.step(q);
  if (!r.ok()) {
    model_.outcome = SurfaceOutcome::lost;
    return StageResult::failed();
  }
  arm_cmd_.write(withinLimits(r.command, arm_));
  last_descent_ = r.descent;
  if (r.phase == control::CompliantLower::Phase::no_surface) {
    // "If a large hand displacement is detected, SurfaceTest assumes that either the shelf is out of reach
    // or the feature detection was erroneous" (§7.4).
    model_.outcome = SurfaceOutcome::out_of_reach;
    return StageResult::failed();
  }
  const double dt = params_.skill.period_ms * 1e-3;
  const double vz = (r.hand.z() - last_hand_z_) / dt;
  last_hand_z_ = r.hand.z();
  const bool stalled = inStage() > params_.min_descent_time && std::abs(vz) < params_.stall_speed;
  if (stalled) {
    if (stall_since_ < 0.0) stall_since_ = now();
  } else {
    stall_since_ = -1.0;
  }
  if (contactSince(stageStart()) || (stall_since_ >= 0.0 && now() - stall_since_ >= params_.stall_time)) {
    model_.contact_posture = q;
    model_.hand_contact_W = r.hand;
    model_.height = Stamped<double>{now(), Status::ok, hand_.lowestPoint(m_.arm.bridge.state().angle)};
    model_.outcome = SurfaceOutcome::found;
    hold_cmd_ = control::makeArmCommand(q, params_.reach.stiffness, ArmVec::Zero());
    return StageResult::done();
  }
  if (inStage() > params_.lower_timeout) {
    model_.outcome = SurfaceOutcome::out_of_reach;
    return StageResult::failed();
  }
  return StageResult::running();
}

StageResult SurfaceTest::success() {
  // The surface is recorded; before RetractArm brings the arm back (Fig. 7-6), the hand goes back up to
  // the recorded posture above the surface and in along the ray to the approach posture, so that the
  // fingers do not catch on the shelf's edge (ours).
  output_.write(model_);
  const double t = now();
  if (withdraw_step_ == 0) {
    approach_.start(measuredArm(m_.arm.bridge, m_.arm.side), model_.above_posture, t, 0.8, params_.withdraw_time);
    withdraw_step_ = 1;
  } else if (withdraw_step_ == 1 && approach_.finished(t)) {
    if (!approach_valid_) return StageResult::done();
    approach_.start(measuredArm(m_.arm.bridge, m_.arm.side), approach_q_, t, 0.8, params_.approach_time);
    withdraw_step_ = 2;
  } else if (withdraw_step_ == 2 && approach_.finished(t)) {
    return StageResult::done();
  }
  stiffness_.request(params_.approach_stiffness);
  arm_cmd_.write(
      withinLimits(control::makeArmCommand(approach_.at(t), params_.approach_stiffness, ArmVec::Zero()), arm_));
  return StageResult::running();
}

void SurfaceTest::onFinished(bool /*succeeded*/) {
  finished_ = true;
  hold_.write(false);
  releaseStiffness();
  output_.write(model_);
}

}  // namespace domo::skills

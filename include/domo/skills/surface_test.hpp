#pragma once
// SurfaceTest (thesis §7.4, Fig. 7-6; Appendix A 26: "Reaches out to a surface to confirm its
// existence") and the head module it uses, ShelfSeek (VisualSearch, Appendix A 36: "Randomly scans
// the gaze around a room", and VisualFixate, Appendix A 35: "Servos a visual feature to the center of
// the image"). Fig. 7-6:
//
//   Ready         Wait until VisualSearch, ShelfDetect, and VisualFixate find and center a candidate
//                 shelf edge in the image.
//   Precondition  Use CameraReach to extend the arm along a ray from the camera to a fixed depth above
//                 the shelf edge. If premature contact with the shelf is signaled by ContactDetect,
//                 reduce the reach depth.
//   Control       Use the compliant force control of CompliantLower to move the hand down and make
//                 contact with the surface.
//   Success       If ContactDetect signals contact with the shelf, record the posture, prior to
//                 descent, that led to success. Allow RetractArm to bring the arm back down.
//
// "If a large hand displacement is detected, SurfaceTest assumes that either the shelf is out of reach
// or the feature detection was erroneous": CompliantLower's no_surface phase fails the skill with the
// outcome out_of_reach. The skill's "internal model of a surface is simply the joint angles that bring
// the hand above the surface" (SurfaceModel::above_posture), plus (ours) the surface height: the lowest
// point of the hand's collision shapes (body model) at the contact posture.
//
// Contact (ours): ContactDetect's signal, or — because in CompliantLower's zero-gravity mode (Kps = 0)
// the SEA torques follow the bias whether the hand rests or not — the hand stalling (vertical speed
// below stall_speed for stall_time) after it started to descend; during CameraReach also the hand
// lagging its target by more than contact_error (the low-stiffness arm stopped by the shelf).
//
// Activation: like the chapter 8 skills, requested while some module raises the skill's priority on
// its arm's task arbitrator ("<Side>ArmTask"; TaskRequest in tests). After a success or a failure it
// waits until the request is withdrawn and made again. The skill drives the arm itself (CameraReach
// and CompliantLower are controllers, control/), at arm_priority above RetractArm's 1.0; the head is
// driven by ShelfSeek, which the skill raises. Ticks never allocate.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "domo/body/arm_model.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/control/camera_reach.hpp"
#include "domo/control/compliant_lower.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

using ArmVec = body::ArmModel::ArmVec;

// --- ShelfSeek: VisualSearch + VisualFixate on the head ------------------------------------------------

enum class ShelfSeekMode : std::uint8_t { search, fixate, hold };

struct ShelfSeekStatus {
  ShelfSeekMode mode = ShelfSeekMode::search;
  bool centred = false;          // the fixation target projects within centre_tolerance of the image centre
  Vec3 target_W = Vec3::Zero();  // the fixation target x_S ({W})
  double centred_since = -1.0;   // process time it became centred, s
};

struct ShelfSeekParams {
  int period_ms = 10;            // ms
  double fixed_priority = 0.5;   // on the Head arbitrator: below PersonSeek's 1.0, acts while raised by a skill (ours)
  double fixate_height = 0.10;   // m: "an image target at a fixed height above the edge midpoint" (§7.4; ours)
  double search_period = 2.0;    // s between VisualSearch's gaze points (ours)
  double search_distance = 0.9;  // m: search points at this distance from the eyes' midpoint (ours)
  double scan_theta = 0.8;       // rad: azimuth range ±this (ours)
  double scan_phi_min = -0.9;    // rad: elevation range (down toward tables and shelves; ours)
  double scan_phi_max = -0.2;
  double centre_tolerance = 0.08;       // of the image width: "centred" (ours: 12.8 px at 160×120)
  double head_stiffness = 1.0;          // Kps of the head joints
  std::uint64_t seed = 5;               // VisualSearch's random scan
  Vec3 origin_W = Vec3(0.0, 0.0, 0.6);  // eyes' midpoint with the head straight ({W}; egoSphereOrigin(model))
  kinematics::HeadControllerParams head{};

  void validate() const;
};

class ShelfSeek final : public slate::Module {
 public:
  ShelfSeek(slate::Process& p, robot::RobotBridge& bridge, slate::Wire<ShelfState>& shelf,
            const body::RobotModel& model, const ShelfSeekParams& params = {});
  slate::Wire<ShelfSeekStatus>& status() noexcept { return *status_wire_; }
  /// While true (written by the skill that uses the camera as a reference), the head holds still (§7.4:
  /// "the camera is held fixed so that visual occlusions of the shelf do not effect the arm controller").
  slate::Wire<bool>& holdWire() noexcept { return *hold_wire_; }
  /// The right camera pose at the current head posture (model).
  Iso3 cameraPose(const robot::RobotState& s) noexcept;
  const ShelfSeekParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;

  ShelfSeekParams params_;
  robot::RobotBridge& bridge_;
  slate::Reader<ShelfState> shelf_;
  slate::Reader<bool> hold_;
  slate::Writer<robot::HeadCommand> head_;
  slate::Wire<ShelfSeekStatus>* status_wire_ = nullptr;
  slate::Wire<bool>* hold_wire_ = nullptr;
  slate::Writer<ShelfSeekStatus> status_;
  kinematics::HeadController controller_;
  Rng rng_;
  ShelfSeekStatus s_;
  double next_search_ = 0.0;
  kinematics::HeadVec held_ = kinematics::HeadVec::Zero();
  bool holding_ = false;
};

// --- SurfaceTest -----------------------------------------------------------------------------------------

/// The command with every arm angle clamped to the arm's joint limits.
robot::ArmCommand withinLimits(robot::ArmCommand c, const body::ArmModel& arm) noexcept;

enum class SurfaceOutcome : std::uint8_t { none, found, out_of_reach, unreachable, lost };
const char* toString(SurfaceOutcome o) noexcept;

/// SurfaceTest's model of the surface ("SurfaceTest.<side>.Surface").
struct SurfaceModel {
  Stamped<double> height;  // ok once a surface was touched: its height in {W}, m
  SurfaceOutcome outcome = SurfaceOutcome::none;
  ArmVec above_posture = ArmVec::Zero();     // "the joint posture of the arm prior to CompliantLower" (§7.4)
  ArmVec contact_posture = ArmVec::Zero();   // the posture at contact
  ArmVec approach_posture = ArmVec::Zero();  // the posture close to the body the reach started from (ours)
  bool approach_valid = false;
  Vec3 hand_above_W = Vec3::Zero();    // {H} origin at above_posture
  Vec3 hand_contact_W = Vec3::Zero();  // {H} origin at contact
  Vec3 edge_mid_W = Vec3::Zero();      // the shelf edge ShelfDetect saw
  Vec3 edge_dir_W = Vec3::UnitY();
  bool premature_contact = false;  // the reach was stopped by contact and retracted (Fig. 7-7 B)
  std::uint32_t reapproaches = 0;  // times the reach was raised and extended again after a retraction
  double reach_depth = 0.0;        // m along the ray where the reach ended
  std::uint32_t trials = 0;        // tests run
};

/// The modules SurfaceTest and SurfacePlace coordinate, for one arm (references: never missing).
struct SurfaceModules {
  ArmPrimitives arm;               // the arm's primitives and task arbitrator
  slate::Wire<ShelfState>& shelf;  // ShelfDetect's output
  ShelfSeek& seek;
};

struct SurfaceTestParams {
  double task_priority = 1.0;             // fixed priority on the task arbitrator
  double arm_priority = 2.0;              // on the arm arbitrator: above RetractArm's 1.0
  double seek_boost = 1.0;                // raise of ShelfSeek on the head (above PersonSeek's 1.0 with its 0.5)
  double stiffness_priority = 2.0;        // on the arm's stiffness arbitrators
  double centred_time = 0.3;              // s the target must stay centred before the reach (ours)
  control::CameraReachParams reach{};     // z_start, z_end, speed, "low stiffness" (§7.4)
  control::CompliantLowerParams lower{};  // f_z, max_descent (§7.4)
  // m from the shoulder centre ({W}): the hand comes in close first (ours)
  Vec3 approach_offset = Vec3(0.18, 0.0, -0.02);
  double approach_time = 1.5;       // s of that joint move (0: none; ours)
  double approach_stiffness = 0.6;  // Kps of that move (ours)
  double withdraw_time = 0.8;       // s: after contact, back up to the posture above the surface (ours)
  double contact_error = 0.05;      // m: the hand lagging the reach target this much is contact (ours)
  // After a premature contact and the retraction: the ray raised this much and the reach extended again
  // to this far past the contact depth, at most this many times (ours; 0 attempts: lower from the
  // retracted posture, as the thesis)
  double reapproach_lift = 0.08;  // m
  double reapproach_past = 0.06;  // m
  int reapproach_attempts = 1;
  double settle_time = 0.4;       // s after a stage starts before a contact counts (ours)
  double still_speed = 0.02;      // m/s: the arm is at rest below this hand speed (ours)
  double still_time = 0.3;        // s at rest ending the reach (ours)
  double stall_speed = 0.01;      // m/s: the descending hand stalled on a surface (ours)
  double stall_time = 0.25;       // s (ours)
  double min_descent_time = 0.3;  // s of lowering before a stall counts (ours)
  double reach_timeout = 12.0;    // s: the reach never settled → fail (ours)
  double lower_timeout = 6.0;     // s: no contact and no large displacement → fail (ours)
  slate::ManualSkillParams skill{};

  void validate() const;
};

/// The lowest point ({W} z) of a hand's collision shapes at the full posture q (body model).
class HandGeometry {
 public:
  HandGeometry(const body::RobotModel& model, body::Side side);
  /// Allocation-free after construction.
  double lowestPoint(const robot::JointVector& q) noexcept;

 private:
  const body::RobotModel* model_;
  body::RobotData data_;
  VecX q_;
  std::vector<int> links_;
};

class SurfaceTest final : public slate::ManualSkill {
 public:
  SurfaceTest(slate::Process& p, const SurfaceModules& modules, const SurfaceTestParams& params = {});
  slate::Wire<SurfaceModel>& output() noexcept { return *output_wire_; }
  const SurfaceModel& model() const noexcept { return model_; }
  const SurfaceTestParams& params() const noexcept { return params_; }
  /// The posture close to the body that the reach starts from and the withdrawal ends at.
  const ArmVec& approachPosture() const noexcept { return approach_q_; }
  /// The reach's last controller result (for logs).
  const control::CameraReach::Result& lastReach() const noexcept { return last_reach_; }
  double lastDescent() const noexcept { return last_descent_; }
  /// Distance of the hand from the reach target in the last Precondition cycle (m).
  double lastLag() const noexcept { return last_lag_; }

 protected:
  bool activated() override;
  bool ready() override;
  void seekReadiness() override;
  slate::StageResult precondition() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

 private:
  void releaseStiffness() noexcept;
  bool contactSince(double t0) const noexcept;

  SurfaceModules m_;
  SurfaceTestParams params_;
  const body::ArmModel& arm_;  // the kit's
  const kinematics::SwivelIK& ik_;
  const kinematics::CanonicalPostures& postures_;
  control::CameraReach reach_;
  control::CompliantLower lower_;
  HandGeometry hand_;
  slate::Reader<ShelfState> shelf_;
  slate::Reader<ShelfSeekStatus> seek_;
  slate::Reader<ContactState> contact_;
  slate::Writer<bool> hold_;
  slate::Writer<robot::ArmCommand> arm_cmd_;
  control::ArmStiffnessRequest stiffness_;
  slate::Raise seek_raise_;  // ShelfSeek on the head
  slate::Wire<SurfaceModel>* output_wire_ = nullptr;
  slate::Writer<SurfaceModel> output_;
  SurfaceModel model_;
  double still_since_ = -1.0;
  double stall_since_ = -1.0;
  double last_hand_z_ = 0.0;
  double last_descent_ = 0.0;
  bool finished_ = false;
  bool retracted_ = false;
  bool tracking_ = false;
  bool rejoining_ = false;    // after reapproach(): the hand rising to the raised ray
  double reach_since_ = 0.0;  // process time the reach last started extending
  double last_lag_ = 0.0;
  Iso3 T_W_C_ = Iso3::Identity();
  Vec3 ray_C_ = Vec3::UnitZ();
  ArmVec start_q_ = ArmVec::Zero();
  JointTrajectory approach_;
  bool approaching_ = false;
  bool approach_valid_ = false;
  ArmVec approach_q_ = ArmVec::Zero();
  int withdraw_step_ = 0;
  Vec3 target_S_ = Vec3::Zero();
  control::CameraReach::Result last_reach_;
  robot::ArmCommand hold_cmd_{};
};

}  // namespace domo::skills

#pragma once
// TipPose, TipServo and PalmServo as Slate modules on one arm (thesis §9.2.1, §9.2.2, §9.6.1;
// Appendix A 17 "PalmServo: Visually servos the contact surface of the palm", 33 "TipServo: Uses
// visual feedback to control the tip of a grasped object"; docs/tip.md "The tip-control modules").
//
//   TipPose.<side>    the virtual-spring controller control::TipPose (Eq. 9.8-9.10) at 100 Hz: the
//                     tip x̂_t of the grasped object (an ObjectTip wire, in {H}) to a target x_d in
//                     {W}, optionally with the direction of the object's axis (palm p_t → tip) as a
//                     second spring on the palm; from the measured joint angles only.
//   TipServo.<side>   the same with y_t for x̂_t (§9.2.2): the newest TipSighting from a perception
//                     front end outside the tick (a LatestValue) goes through tip::OnlineTip; fresh
//                     detections are gated by p(d | x̂_t, c) > ε and the decision is handed back to
//                     the front end (feedback()), so it can (re)initialise its tracker there;
//                     tracked pixels update y_t. Falls back to x̂_t when y_t is stale.
//   PalmServo.<side>  TipServo whose tip is the palm's contact point p_t (fixed in {H}), with the
//                     open hand's palm normal turned toward the camera (§9.6.1); its sightings
//                     come from a PalmDetector (palm_detector.hpp).
//
// Activation (ours): each module competes on the arm's arbitrator at a fixed priority below
// RetractArm's, like PersonReach, and drives the arm only while a skill raises it there; what it
// drives to is its target wire "<name>.Target" (TipTarget). Its state is on "<name>.Status"
// (MotorStatus, as the other arm primitives) and "<name>.Tip" (TipControlStatus). The ticks never
// allocate; invalid input (a NaN target, tip or sighting) never becomes a motor command: the arm is
// held where it is and the status says invalid_input.
#include <cstdint>
#include <string>

#include "domo/control/virtual_spring.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/motor_module.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/tip/online_tip.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

/// Where a tip-control module should bring its tip (written by the skill that raises it).
struct TipTarget {
  bool valid = false;                 // false: hold the arm where it is
  Vec3 tip_W = Vec3::Zero();          // x_d, m in {W}
  bool orient = false;                // also servo the direction of the object's axis
  Vec3 direction_W = -Vec3::UnitZ();  // desired unit direction of (tip − axis point) in {W}
                                      // (−z: the tool hangs "aligned with gravity", Fig. 9-9)
};

enum class TipControlPhase : std::uint8_t { idle, moving, arrived, invalid_input };
const char* toString(TipControlPhase p) noexcept;

/// Which tip the controller used this cycle.
enum class TipSource : std::uint8_t { none, estimate, online, fixed };
const char* toString(TipSource s) noexcept;

struct TipControlStatus {
  TipControlPhase phase = TipControlPhase::idle;
  double since = 0.0;  // process time the phase began, s
  TipSource source = TipSource::none;
  Vec3 tip_H = Vec3::Zero();             // the tip controlled (x̂_t, y_t or the fixed point), {H}
  Vec3 tip_W = Vec3::Zero();             // the same through the forward kinematics of the measured arm
  double tip_error = 0.0;                // ‖x_d − tip‖, m
  double direction_error = 0.0;          // angle between the axis and the desired direction, rad (0 if not oriented)
  std::uint64_t invalid_inputs = 0;      // cycles whose target or tip was not finite (no command built)
  std::uint64_t sightings_used = 0;      // TipServo: sightings that updated y_t
  std::uint64_t sightings_rejected = 0;  // TipServo: sightings gated out or not finite
};

/// TipServo → perception front end: the x̂_t it gates with and its decision on the newest fresh
/// detection (§9.2.2 steps 2-3: re-initialise the tracker there when p(d | x̂_t, c) > ε).
struct TipServoFeedback {
  Stamped<Vec3> x_hat_H;      // x̂_t in {H} the gate uses
  std::int64_t frame = -1;    // the detection's frame
  Vec2 pixel = Vec2::Zero();  // its pixel
  bool reinitialise = false;  // true: (re)initialise the tracker at `pixel` of `frame`
};

struct TipPoseModuleParams {
  static control::TipPoseParams defaultController() noexcept {
    control::TipPoseParams c;
    // rad/(N m) (ours: at 0.005 the simulated arm's lag makes the accumulated command oscillate; TipUse's
    // servo uses less, tipUseServoParams())
    c.sigma = 0.003;
    return c;
  }
  std::string name = "TipPose";  // module "<name>.<side>"
  double fixed_priority = 0.5;   // on the arm arbitrator: below RetractArm, active only when raised (ours)
  double stiffness = 0.8;        // Kps requested while servoing (ours)
  double stiffness_priority = 1.0;
  // K_t, K_p, σ, max_step (Eq. 9.8-9.10); σ lowered for the simulated arm's lag (ours, docs/tip.md)
  control::TipPoseParams controller = defaultController();
  // p_t: the second spring's point in {H}, the palm centre (SurfacePlaceParams::palm_point_H); the
  // axis that TipTarget::direction_W orients is tip − p_t
  Vec3 axis_point_H = Vec3(0.015, 0.0, 0.05);
  double max_lead = 0.08;          // rad: the commanded angles stay this close to the measured ones (ours: anti-windup)
  double arrived_error = 0.004;    // m: arrived when the tip is this close to x_d ... (ours)
  double arrived_direction = 0.1;  // rad: ... the axis this close to the direction (when oriented) ...
  double still_speed = 0.05;       // rad/s: ... and every joint slower than this (ours)
  int period_ms = 10;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What TipPose, TipServo and PalmServo share: the arm, the springs, the target and status wires.
class TipControlModule : public ArmMotorModule {
 public:
  slate::Wire<TipTarget>& target() noexcept { return *target_wire_; }
  slate::Wire<TipControlStatus>& tipStatus() noexcept { return *tip_status_wire_; }
  const TipControlStatus& lastStatus() const noexcept { return ts_; }
  const TipPoseModuleParams& params() const noexcept { return params_; }
  const body::ArmModel& arm() const noexcept { return kit_.arm(); }
  /// The joint angles commanded in the last cycle (rad, arm order).
  const ArmVec& commanded() const noexcept { return commanded_; }

 protected:
  TipControlModule(slate::Process& p, const BodyModules& body, body::Side side, const TipPoseModuleParams& params);
  /// The tip to control this cycle, in {H}; false if there is none (the arm is held).
  virtual bool tipForControl(double t, Vec3& tip_H, TipSource& source) noexcept = 0;
  /// Called first in every cycle (TipServo takes its sightings here).
  virtual void beforeControl(double /*t*/) noexcept {}

  TipControlStatus ts_;

 private:
  void update() noexcept;
  void setTipPhase(TipControlPhase p, double t) noexcept;

  TipPoseModuleParams params_;
  const kinematics::ArmKit& kit_;
  control::TipPose oriented_;  // tip and palm springs
  control::TipPose position_;  // the tip spring alone (K_p = 0)
  slate::Wire<TipTarget>* target_wire_ = nullptr;
  slate::Reader<TipTarget> target_;
  slate::Wire<TipControlStatus>* tip_status_wire_ = nullptr;
  slate::Writer<TipControlStatus> tip_status_;
  ArmVec commanded_ = ArmVec::Zero();
};

/// TipPose (§9.2.1): the tip x̂_t from an ObjectTip wire (TipEstimate's output in the full system).
class TipPoseModule final : public TipControlModule {
 public:
  TipPoseModule(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<ObjectTip>& tip,
                const TipPoseModuleParams& params = {});

 private:
  bool tipForControl(double t, Vec3& tip_H, TipSource& source) noexcept override;
  slate::Reader<ObjectTip> tip_;
};

struct TipServoParams {
  TipPoseModuleParams pose{"TipServo"};  // the TipPose part (name "TipServo")
  tip::OnlineTipParams online{};         // ε, max_age of y_t (§9.2.2)
  // m: a tracked pixel whose ray passes farther than this from x̂_t is not the tip (ours: the
  // tracker drifted onto something else; 5 cm is 2.5× the 2 cm error TipServo is tested against)
  double max_ray_distance = 0.05;
  // Use this fixed tip instead of an ObjectTip wire (PalmServo: the palm point)
  bool fixed_tip = false;
  Vec3 fixed_tip_H = Vec3::Zero();

  void validate() const;
};

/// TipServo (§9.2.2). `tip` is the ObjectTip wire (nullptr with params.fixed_tip); `sightings` is
/// filled by the perception front end outside the tick; `camera` the eye's intrinsics.
class TipServo : public TipControlModule {
 public:
  TipServo(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<ObjectTip>* tip,
           LatestValue<TipSighting>& sightings, const vision::CameraIntrinsics& camera,
           const TipServoParams& params = {});

  /// The gate's x̂_t and its decision on the newest fresh detection, for the front end's tracker.
  LatestValue<TipServoFeedback>& feedback() noexcept { return feedback_; }
  const tip::OnlineTip& onlineTip() const noexcept { return online_; }
  const TipServoParams& servoParams() const noexcept { return sp_; }

 private:
  void beforeControl(double t) noexcept override;
  bool tipForControl(double t, Vec3& tip_H, TipSource& source) noexcept override;

  TipServoParams sp_;
  LatestValue<TipSighting>& sightings_;
  LatestValue<TipServoFeedback> feedback_;
  vision::PinholeCamera camera_;
  slate::Reader<ObjectTip> tip_;
  bool has_tip_wire_ = false;
  tip::OnlineTip online_;
  bool have_estimate_ = false;
  std::uint32_t estimate_sequence_ = 0;
  TipSighting sighting_;
};

/// PalmServo's parameters (§9.6.1): TipServo with the palm point as the tip and the palm normal
/// (+x_H) as the axis to orient toward the camera.
TipServoParams palmServoParams(const Vec3& palm_point_H = Vec3(0.015, 0.0, 0.05));

/// PalmServo (§9.6.1): TipServo on the palm's contact point; its target's direction_W should point
/// from the target to the camera (facingCamera, pixel_target.hpp).
class PalmServo final : public TipServo {
 public:
  PalmServo(slate::Process& p, const BodyModules& body, body::Side side, LatestValue<TipSighting>& sightings,
            const vision::CameraIntrinsics& camera, const TipServoParams& params = palmServoParams())
      : TipServo(p, body, side, nullptr, sightings, camera, params) {}
};

}  // namespace domo::skills

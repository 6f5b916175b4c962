#pragma once
// WristWiggle (thesis §9.5.3; Appendix A: "Generates rotations at the wrist so TipEstimate can localize
// the tip"): while it owns the arm, the shoulder and elbow hold the posture the arm had when it took
// it and the two wrist joints are ramped smoothly to random positions about the wrist's starting
// angles:
//   * no tip prediction x_q: "the 2 DOF of the wrist are ramped smoothly to random positions in the
//     range of ±60 degrees";
//   * with x_q (on the prior wire, e.g. from TipPriors): "small ±30° explorations about this pose", and
//     the ramp is slowed so that the predicted tip moves in the image at most max_tip_speed,
//     "‖T_c2(x_q) − T_c1(x_q)‖ / t" (§9.5.3), so it stays inside the motion model's search window.
// The camera for that prediction is the eye's pose from the forward kinematics of the measured head
// joints when the wiggle started (the head holds still while the wrist moves, §9.5.4).
//
// Activation (ours): it competes on the arm arbitrator at fixed priority 0 and acts while a skill
// (TipUse, a test) raises it; the status wire "WristWiggle.<side>.Status" says whether it is wiggling
// and since when, which TipEstimate uses to collect detections. The tick never allocates.
#include <cstdint>

#include "domo/core/random.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/hand_eye.hpp"
#include "domo/skills/motor_module.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

struct WristWiggleParams {
  double fixed_priority = 0.0;   // on the arm arbitrator: acts only when raised (ours)
  double range_free = 1.0472;    // rad: ±60° without x_q (§9.5.3)
  double range_prior = 0.5236;   // rad: ±30° with x_q (§9.5.4)
  double segment_time = 0.5;     // s: the shortest ramp between two wrist positions (ours, docs/tip.md)
  double max_wrist_speed = 3.0;  // rad/s: ramps are at least this slow (ours)
  double max_tip_speed = 60.0;   // px/s: the predicted tip's image speed with x_q (ours: 2 px per 30 Hz frame)
  double arm_stiffness = 0.8;    // Kps of the shoulder and elbow while holding (ours)
  double wrist_stiffness = 0.8;  // Kps of the wrist (ours)
  double stiffness_priority = 2.0;
  robot::Eye eye = robot::Eye::right;  // the eye the tip is predicted in
  vision::CameraIntrinsics camera{};   // that eye's intrinsics (nominal)
  std::uint64_t seed = 0x3199;         // the random wrist positions
  int period_ms = 10;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What WristWiggle publishes every cycle on "WristWiggle.<side>.Status".
struct WiggleStatus {
  bool wiggling = false;             // owns the arm and moves the wrist
  double since = -1.0;               // process time the current wiggle began, s (−1: never)
  std::uint32_t wiggles = 0;         // wiggles begun so far
  std::uint32_t segments = 0;        // ramps begun in the current wiggle
  bool with_prior = false;           // x_q was known when the wiggle began
  ArmVec hold = ArmVec::Zero();      // the held posture (its wrist angles are the centre of the exploration)
  double predicted_tip_speed = 0.0;  // px/s of the current ramp (0 without x_q)
};

class WristWiggle final : public ArmMotorModule {
 public:
  /// `prior`: the wire x_q comes on (TipPriors' output); null: the module's own "<name>.Prior".
  WristWiggle(slate::Process& p, const BodyModules& body, body::Side side, const WristWiggleParams& params = {},
              slate::Wire<ObjectTip>* prior = nullptr);

  /// x_q, the predicted tip in {H} (TipPriors' output); a status other than ok means none.
  slate::Wire<ObjectTip>& priorWire() noexcept { return *prior_wire_; }
  slate::Wire<WiggleStatus>& wiggleStatus() noexcept { return *wiggle_wire_; }
  const WristWiggleParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;
  void nextSegment(const ArmVec& from, double t) noexcept;

  WristWiggleParams params_;
  const body::ArmModel& arm_;
  HandEye hand_eye_;
  vision::PinholeCamera camera_;
  Rng rng_;
  slate::Wire<ObjectTip>* prior_wire_ = nullptr;
  slate::Reader<ObjectTip> prior_;
  slate::Wire<WiggleStatus>* wiggle_wire_ = nullptr;
  slate::Writer<WiggleStatus> wiggle_;
  WiggleStatus w_;
  Iso3 T_C_W_ = Iso3::Identity();  // the eye at the start of the wiggle
  Vec3 x_q_ = Vec3::Zero();
};

}  // namespace domo::skills

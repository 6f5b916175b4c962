#pragma once
// GraspTipPrior: SurfacePlace's object tip (TipEstimate's output in the full system, thesis ch. 9)
// from what the robot measured itself plus one item of prior knowledge, until TipEstimate exists:
//
//   * the grasp: GraspDetect's g_a(Θ) (GraspAperture, §7.3) puts the held object's axis g_a/2 out of
//     the palm centre p_t along the palm normal x_H (the power grasp wraps the object there);
//   * the prior: "the object is a bottle of length L, held at its middle along the grasp axis, its top
//     on the end of the axis that is higher when the grasp forms", so the tip x_t lies L/2 from that
//     axis point along the grasp axis y_H, on the end that pointed up (in {W}, from the forward
//     kinematics of the measured arm joints) when GraspDetect first signalled the grasp.
//
// It never looks at the simulator: the object's length is the caller's prior (PuttingStuffAway's, the
// example's), everything else is the robot's own sensing. What it cannot know is the hand-over's orientation error (the person
// matches the hand's orientation to about 9°, §8.3.1) and a grasp off the object's middle.
#include "domo/core/types.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/surface_place.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct GraspTipPriorParams {
  double object_length = 0.18;  // m: the prior "a bottle of length L"
  // p_t: the palm centre in {H} (SurfacePlace's)
  Vec3 palm_point_H = SurfacePlaceParams{}.palm_point_H;
  double forget_time = 0.5;  // s: the top end is kept through a shorter drop-out of GraspDetect (ours)
  int period_ms = 10;

  void validate() const;
};

/// "GraspTipPrior.<side>": writes a tip wire every period — the prior tip while GraspDetect signals a
/// grasp, an invalid tip (Status::no_estimate) otherwise.
class GraspTipPrior final : public slate::Module {
 public:
  /// On SurfacePlace's tip wire.
  GraspTipPrior(slate::Process& p, const ArmPrimitives& arm, SurfacePlace& place,
                const GraspTipPriorParams& params = {});
  /// On `out` (nullptr: its own wire "GraspTipPrior.<side>.Tip"); with `from`, the top end taken from that
  /// prior's tip when the grasp forms (the receiving hand of SwitchHands). Throws on bad params or a `from`
  /// on the same arm.
  GraspTipPrior(slate::Process& p, const ArmPrimitives& arm, slate::Wire<ObjectTip>* out,
                const GraspTipPriorParams& params = {}, const GraspTipPrior* from = nullptr);

  slate::Wire<ObjectTip>& output() noexcept { return *out_; }
  body::Side side() const noexcept { return side_; }
  /// The last tip written with Status::ok (zero before the first grasp).
  const Vec3& tipH() const noexcept { return tip_H_; }
  /// +1 or −1: the end of y_H taken as the top for the current grasp (0 once nothing is held for forget_time).
  int axisSign() const noexcept { return sign_; }

 private:
  void update() noexcept;
  /// The top end for a grasp that just formed (±1).
  int topEnd() noexcept;

  GraspTipPriorParams params_;
  robot::RobotBridge& bridge_;
  body::Side side_;
  const body::ArmModel& arm_;
  const GraspTipPrior* from_ = nullptr;
  slate::Wire<ObjectTip>* out_ = nullptr;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<ObjectTip> from_tip_;
  slate::Writer<ObjectTip> tip_;
  Vec3 tip_H_ = Vec3::Zero();
  double off_since_ = -1.0;
  int sign_ = 0;
};

}  // namespace domo::skills

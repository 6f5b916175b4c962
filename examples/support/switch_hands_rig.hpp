#pragma once
// SwitchHands (thesis §10.1) on the simulated Domo, the set-up shared by its tests, domo_switch_hands
// and domo_switch_hands_experiment: a tool put into the right hand by the ToolWiggleRig fixture, the
// left arm's primitives, PostureMove on both arms, PalmServo and CompliantLower on the left, WatchHand,
// and SwitchHands on a tip wire. The tip wire is TipEstimate's (the wiggle's x̂_t) or, with `fixed_tip`,
// a FixedTip module's: the open-loop controller's assumed tip (Fig. 10-3), or a test's deliberately wrong
// one. The simulator's truth is only read by the scoring helpers (SwitchHandsScore).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/palm_detector.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/switch_hands.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/watch_hand.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

/// Writes a given x̂_t on a wire in place of TipEstimate: the open-loop controller's fixed tip of a
/// known object at a known grasp (§10.1.1), or a test's wrong tip.
class FixedTip final : public slate::Module {
 public:
  FixedTip(slate::Process& p, slate::Wire<skills::ObjectTip>& wire);
  skills::ObjectTip tip;  // written each cycle while tip.tip_H is ok

 private:
  slate::Writer<skills::ObjectTip> w_;
};

/// The tool set-up of SwitchHands' runs: the mixing spoon with its handle made 26 mm thick (GraspDetect
/// signals a grasp above 20 mm of aperture, §7.3), held 8 cm off its middle, with the realistic
/// calibration error of `seed`, wiggled at the holder's canonical wrist position with the wrist angles
/// that point a spoon held this way across the body (the hand-over's own move of the holder is then
/// small: a long move turns a light tool in the grasp, which no estimate made before it can know).
ToolWiggleSetup switchHandsToolSetup(std::uint64_t seed);

/// An object of the SwitchHands runs and how it is held (§10.1.1: the hose of Fig. 10-3 in its five poses,
/// and the thesis's "water bottles ..., paint brushes, and a mixing spoon").
struct SwitchHandsObject {
  const char* name;  // "hose_A".."hose_D" (bent 60°, turned about the grasped segment by 0/90/180/270°),
                     // "hose_E" (straight), "bottle", "paint_brush", "mixing_spoon"
  const char* kind;  // scenario catalogue kind
  double diameter;   // m (> 0: replaces the kind's handle diameter)
  double bend;       // degrees for the hose (< 0: not a hose)
  double roll;       // degrees about the object's own axis in the grasp
  double shift;      // m: the grasp's offset from the object's middle toward the handle end
};
const std::vector<SwitchHandsObject>& switchHandsObjects();
/// The object named `name` of switchHandsObjects(); throws std::invalid_argument listing the names.
const SwitchHandsObject& switchHandsObject(const std::string& name);
/// switchHandsToolSetup(seed) with `object` held, its grasp turned by `tilt` (rad, about the palm normal)
/// and shifted by `shift_error` (m) from its nominal shift.
ToolWiggleSetup switchHandsToolSetup(const SwitchHandsObject& object, std::uint64_t seed, double tilt = 0.0,
                                     double shift_error = 0.0);

/// The open-loop controller's x̂_t (§10.1.1, Fig. 10-3): the straight hose's tip in {H} at the nominal grasp
/// (no tilt, nominal shift), measured once on the fixture with perfect calibration — the thesis's "ideal
/// fixed tip location of a cylinder". The same for every trial; no trial's truth enters it.
Vec3 openLoopTip();

struct SwitchHandsSetup {
  ToolWiggleSetup tool = switchHandsToolSetup(1);
  skills::SwitchHandsParams params;
  skills::CompliantLowerModuleParams lower;
  bool fixed_tip = false;  // SwitchHands reads FixedTip's wire instead of TipEstimate's
};

/// Where the object ended (the simulator's truth: scoring only).
struct SwitchHandsScore {
  bool in_left = false;   // in the left (receiving) hand
  bool in_right = false;  // still in the right hand
  bool dropped() const noexcept { return !in_left && !in_right; }
  bool transferred() const noexcept { return in_left && !in_right; }
};

class SwitchHandsRig {
 public:
  explicit SwitchHandsRig(const SwitchHandsSetup& setup);

  /// The fixture's wiggle until TipEstimate publishes x̂_t; true if it did.
  bool estimateTip(double seconds = 25.0);
  /// Requests SwitchHands and waits at most `seconds` for it to start (Precondition); once it has, the
  /// fixture lets go of the hand and the head. False: not started (the fixture still holds the object).
  bool request(double seconds = 2.0);
  /// PalmServo's sightings from a PalmDetector on the right eye's frames (outside the tick).
  void detectPalm();
  /// One 10 ms cycle with the perception front ends, then `after_cycle` if set.
  void cycle();
  /// Cycles until done() or `seconds`; true if done() became true.
  bool runUntil(double seconds, const std::function<bool()>& done);
  /// Cycles until SwitchHands reports an outcome or `seconds`.
  bool runToOutcome(double seconds) {
    return runUntil(seconds, [this] { return sw->outcome() != skills::SwitchHandsOutcome::none; });
  }
  /// The module that owns resource r ("none").
  std::string owner(robot::Resource r) const;
  SwitchHandsScore score() const;

  SwitchHandsSetup setup;
  std::function<void()> after_cycle;
  FixedTip* fixed_tip = nullptr;                            // with setup.fixed_tip
  skills::LatestValue<skills::TipSighting> palm_sightings;  // empty without detectPalm(): p_t by the kinematics
  std::unique_ptr<skills::PalmDetector> palm_detector;
  std::unique_ptr<skills::PalmPerceptionRunner> palm_runner;
  std::optional<skills::ArmPrimitives> left;
  skills::PostureMove* holder_move = nullptr;
  skills::PostureMove* receiver_move = nullptr;
  skills::PalmServo* palm = nullptr;
  skills::WatchHand* watch = nullptr;
  skills::CompliantLowerModule* lower = nullptr;
  skills::SwitchHands* sw = nullptr;
  skills::TaskRequest* request_module = nullptr;
  slate::Wire<skills::GraspPercept>* right_grasp = nullptr;
  slate::Wire<skills::ContactState>* right_contact = nullptr;
  ToolWiggleRig rig;

 private:
  ToolWiggleSetup withModules(const SwitchHandsSetup& s);
};

}  // namespace domo::examples

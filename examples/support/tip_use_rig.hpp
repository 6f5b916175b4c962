#pragma once
// TipUse (thesis §9.5.4, Fig. 9-15) on the simulated Domo with the modules it coordinates: the set-up
// shared by the TipUse tests and domo_tip_use. A mixing spoon with a 22 mm handle (GraspDetect's 20 mm
// aperture rule of §7.3 does not see the catalogue's 12 mm one) is put into the right hand by the fixture
// of ToolWiggleRig, the hand 25 cm from the presentation posture and the head level; TipUse, PostureMove,
// WatchHand, WristWiggle, TipEstimate (with its perception front end) and TipServo then run on the
// measured joints and the rendered frames. The true tip (SimRobot::objectFeaturePoint) only scores.
#include <cstdint>
#include <functional>
#include <string>

#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_use.hpp"
#include "domo/skills/watch_hand.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

/// What a task using the tool writes on TipUse's goal wire, every 10 ms.
class GoalWriter final : public slate::Module {
 public:
  GoalWriter(slate::Process& p, slate::Wire<skills::TipUseGoal>& wire);
  skills::TipUseGoal goal;

 private:
  slate::Writer<skills::TipUseGoal> w_;
};

struct TipUseSetup {
  std::uint64_t calibration_seed = 1;
  bool perfect_calibration = false;
  int image_width = 0;         // the eyes' width (160 or 320); 0: SimParams' default, 320×240
  std::string prior_category;  // "": the free wiggle (no task prior)
  skills::TipUseParams params{};
  skills::TipServoParams servo = skills::tipUseServoParams();
};

class TipUseRig {
 public:
  explicit TipUseRig(const TipUseSetup& setup = {});

  /// One 10 ms cycle and the perception front end, then `after_cycle` (a log or a trace) if set.
  void cycle() {
    rig.cycle();
    if (after_cycle) after_cycle();
  }
  /// Cycles until `done()` or `seconds`; true if done.
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  /// Cycles until TipUse is in Control; false after `seconds`.
  bool untilControl(double seconds);
  /// TipUse's x̂_t in {W} through the forward kinematics of the measured arm.
  Vec3 estimatedTipW() const;
  /// Writes the goal TipUse's task asks for.
  void setGoal(const Vec3& tip_W, bool final);
  /// The module driving the right arm ("none").
  std::string armOwner() const;
  /// The true tip in {W} (scoring).
  Vec3 trueTipW() const { return rig.robot.objectFeaturePoint("tool"); }

  std::function<void()> after_cycle;  // called after every cycle (outside the tick)
  skills::TipUseParams params;
  skills::TipServoParams servo_params;
  skills::LatestValue<skills::TipSighting> sightings;  // no tracker: TipServo controls x̂_t
  slate::Wire<skills::ObjectTip>* prior = nullptr;
  skills::PostureMove* present = nullptr;
  skills::WatchHand* watch = nullptr;
  skills::TipServo* servo = nullptr;
  skills::TipUse* use = nullptr;
  skills::TaskRequest* request = nullptr;
  GoalWriter* goal = nullptr;
  slate::Wire<skills::GraspPercept>* grasp = nullptr;
  ToolWiggleRig rig;

 private:
  ToolWiggleSetup wiggleSetup(const TipUseSetup& s);
};

}  // namespace domo::examples

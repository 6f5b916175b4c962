#pragma once
// ContainerInsert (thesis §10.3, Fig. 10-10) on the simulated Domo with the modules it coordinates: the
// set-up shared by the container tests and domo_container_insert. A utensil (the mixing spoon, its
// handle 26 mm thick so that GraspDetect's 20 mm aperture rule of §7.3 sees the grasp) is put into the
// right hand by the fixture of ToolWiggleRig and its tip estimated by TipEstimate from the fixture's
// wiggle; a container stands on the table (placed by the scenario). PostureMove, TipPose, WatchHand,
// CompliantLower and ContainerInsert then run on the measured joints, with the opening found by
// OpeningDetector on the right eye's rendered frames (outside the tick). The simulator's truth (the
// container's pose, the true tip) only scores.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/container_insert.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/opening_detector.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/watch_hand.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

/// A table (its top at table_z), the utensil "tool" of `kind` (handle `diameter`, m) and the container
/// "container" of `container_kind` standing on the table with its axis at container_xy; a cluttered
/// background.
sim::Scenario containerScenario(const std::string& kind, double diameter, const std::string& container_kind,
                                const Vec2& container_xy, double table_z, double container_mass = 0.0);

struct ContainerSetup {
  // m: the table's top (ours: higher than the scenario default's −0.15 so that the right arm can hold the
  // spoon at 45° with its tip inside a cup standing on it), its near edge at x = 0.36
  double table_z = -0.05;
  std::uint64_t calibration_seed = 1;
  bool perfect_calibration = false;
  std::string kind = "mixing_spoon";
  double diameter = 0.026;
  std::string container = "paper_cup";
  Vec2 container_xy = Vec2(0.41, -0.12);
  double container_mass = 0.15;                // kg (ours: the catalogue's 12 g paper cup is pushed over by the spoon)
  Vec3 prior_error = Vec3(0.02, -0.015, 0.0);  // m: the opening's prior this far from the true centre
  double shift = 0.08;                         // m: the grasp along the utensil (ToolWiggleSetup::shift)
  double tilt = 0.0;                           // rad: the grasp turned about the palm normal (ToolWiggleSetup::tilt)
  skills::ContainerInsertParams params{};
  skills::CompliantLowerModuleParams lower = defaultLower();
  skills::OpeningDetectorParams detector{};
  skills::TipPoseModuleParams pose = defaultPose();

  static skills::TipPoseModuleParams defaultPose() noexcept {
    skills::TipPoseModuleParams p;
    p.controller.sigma = 0.002;  // rad/(N m), as tipUseServoParams(): the default 0.003 oscillates here
    return p;
  }

  static skills::CompliantLowerModuleParams defaultLower() noexcept {
    skills::CompliantLowerModuleParams p;
    p.arm_stiffness = 0.7;       // Kps (ours: at the module's 0.4 the hand drifts 7 cm toward the body while lowering)
    p.wrist_stiffness = 0.5;     // "the manipulator's wrist stiffness is kept low" (§10.3; below TipPose's 0.8)
    p.lower.force = 1.5;         // N (ours: at the default 4 N the hand drops ahead of the target)
    p.speed = 0.03;              // m/s (ours)
    p.lower.max_descent = 0.15;  // m: the tip starts 4 cm over the rim of a ~10 cm deep container (ours)
    return p;
  }
};

class ContainerRig {
 public:
  explicit ContainerRig(const ContainerSetup& setup = {});

  /// One 10 ms cycle, the tip's and the opening's perception, then `after_cycle` (a log or a trace).
  void cycle();
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  /// The fixture's wiggle until TipEstimate publishes x̂_t; true if it is ok.
  bool estimateTip(double seconds = 25.0);
  /// Requests ContainerInsert; the fixture lets go of the hand and the head once the skill runs.
  bool request();
  /// Runs until the skill has an outcome (at most `seconds`); true if it has one.
  bool untilOutcome(double seconds);

  /// x̂_t in {W} through the forward kinematics of the measured arm.
  Vec3 estimatedTipW() const;
  /// Scoring (truth): the true tip, the container's rim centre and axis, the tip inside the opening.
  Vec3 trueTipW() const { return rig.robot.objectFeaturePoint("tool"); }
  Vec3 trueOpeningW() const { return rig.robot.objectFeaturePoint("container"); }
  /// The true tip's depth below the rim (m, positive below) and its distance from the container's axis (m).
  double tipDepth() const;
  double tipFromAxis() const;
  /// The container's axis from vertical (rad; it stands upright at 0).
  double containerTilt() const;
  /// Fixture: moves the container on the table by `d` ({W}, m).
  void moveContainer(const Vec2& d);
  std::string armOwner() const;

  std::function<void()> after_cycle;
  ContainerSetup setup;
  skills::LatestValue<skills::OpeningSighting> openings;
  skills::LatestValue<skills::OpeningPrior> search;
  std::unique_ptr<skills::OpeningDetector> detector;
  std::unique_ptr<skills::OpeningPerceptionRunner> opening_runner;
  skills::PostureMove* move = nullptr;
  skills::TipPoseModule* pose = nullptr;
  skills::WatchHand* watch = nullptr;
  skills::CompliantLowerModule* lower = nullptr;
  skills::ContainerInsert* insert = nullptr;
  skills::TaskRequest* request_module = nullptr;
  slate::Wire<skills::GraspPercept>* grasp = nullptr;
  ToolWiggleRig rig;

 private:
  ToolWiggleSetup wiggleSetup(const ContainerSetup& s);
};

}  // namespace domo::examples

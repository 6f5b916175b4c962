#pragma once
// ContainerPlace (thesis §10.3.1, Fig. 10-11) on the simulated Domo: the set-up shared by the container
// tests. A paper cup is put upright into the right hand by the fixture of ToolWiggleRig (the wrist angles
// that turn the palm's grasp axis vertical, searched on the simulator's posture — a fixture), 10-15 cm
// above the table; PostureMove, CompliantLower, WatchHand and ContainerPlace then run on the measured
// joints, with OpeningDetector on the right eye's rendered frames (outside the tick). The prior x_q of the
// opening in {H} is the fixture's: the true rim centre in the true {H} right after the grasp, plus
// prior_error (a stand-in for TipPriors, which has no container category). The truth only scores.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/container_place.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/opening_detector.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/watch_hand.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

struct ContainerPlaceSetup {
  std::uint64_t calibration_seed = 1;
  bool perfect_calibration = false;
  std::string container = "paper_cup";
  double container_mass = 0.15;                // kg (as ContainerSetup)
  double table_z = -0.05;                      // m (as ContainerSetup)
  Vec3 wrist_W = Vec3(0.42, -0.16, 0.12);      // m: the hand over the table
  Vec3 prior_error = Vec3(0.01, -0.015, 0.0);  // m, in {H}: x_q this far from the true rim centre
  skills::ContainerPlaceParams params{};
  skills::CompliantLowerModuleParams lower = defaultLower();
  skills::OpeningDetectorParams detector{};

  static skills::CompliantLowerModuleParams defaultLower() noexcept {
    skills::CompliantLowerModuleParams p;
    p.arm_stiffness = 0.3;  // "low arm stiffness" (§10.3.1)
    p.wrist_stiffness = 0.3;
    p.speed = 0.03;  // m/s (ours)
    return p;
  }
};

class ContainerPlaceRig {
 public:
  explicit ContainerPlaceRig(const ContainerPlaceSetup& setup = {});

  void cycle();
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  /// Requests ContainerPlace; the fixture lets go of the hand and the head once the skill runs.
  bool request();
  bool untilOutcome(double seconds);

  /// Scoring (truth): the rim centre, the cup's tilt from vertical, its bottom's height above the table.
  Vec3 trueOpeningW() const { return rig.robot.objectFeaturePoint("tool"); }
  double containerTilt() const;
  double heightAboveTable() const;
  std::string armOwner() const;

  std::function<void()> after_cycle;
  ContainerPlaceSetup setup;
  skills::LatestValue<skills::OpeningSighting> openings;
  skills::LatestValue<skills::OpeningPrior> search;
  std::unique_ptr<skills::OpeningDetector> detector;
  std::unique_ptr<skills::OpeningPerceptionRunner> opening_runner;
  skills::PostureMove* move = nullptr;
  skills::WatchHand* watch = nullptr;
  skills::CompliantLowerModule* lower = nullptr;
  skills::ContainerPlace* place = nullptr;
  skills::TaskRequest* request_module = nullptr;
  slate::Wire<skills::GraspPercept>* grasp = nullptr;
  ToolWiggleRig rig;

 private:
  ToolWiggleSetup wiggleSetup(const ContainerPlaceSetup& s);
};

}  // namespace domo::examples

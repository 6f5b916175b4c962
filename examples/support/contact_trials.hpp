#pragma once
// The trials of ContactDetect's experiment (thesis §7.2) on the simulated right arm, one SimRobot
// each: scripted pushes and grabs while the arm is still or reaching (detection and latency of the
// motion detector, the force detector and ContactDetect), free reaching (false alarms per minute),
// and single moves of the ramp experiment at a fixed stiffness (the maximum hand speed g_v models,
// Fig. 7-1). domo_contact_experiment runs them in parallel and writes one record per trial; the
// tests run a few of them.
//
// What is simulated: the person. A push is a scripted external force on the forearm or the palm,
// ramped up and down over 0.2 s (as the simulated person's push_arm); a grab is a spring-damper on
// the wrist (the person's grab_arm: 300 N/m, 2√k N s/m) whose anchor the person may pull away. The
// labels (when a push or a grab acts) come from the simulation; the detectors see only what the
// DSPs measure (joint angles, rates, SEA spring torques) and the commanded Kps.
#include <cstdint>
#include <string>

#include "domo/body/arm_model.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/sim/sim_params.hpp"

namespace domo::examples {

/// The right arm's model, swivel IK and canonical postures (what the trials need; one per thread).
struct ContactArm {
  body::ArmModel arm;
  kinematics::SwivelIK ik;
  kinematics::CanonicalPostures postures;
  learning::ContactMotionDetector motion;   // the shipped g_v (data/learning/contact_gv.json)
  learning::ContactForceModel force_model;  // the shipped histograms (data/learning/contact_force.json)
  explicit ContactArm(const body::RobotModel& model);
  /// A fresh ContactDetect on the shipped models (default parameters, as the Slate module runs it).
  learning::ContactDetect detector() const;
  /// Joint angles that put the wrist at x (at the nearest canonical posture's swivel angle); false when
  /// no solution is within the joint limits.
  bool solve(const Vec3& x, body::ArmModel::ArmVec& q) const;
};

/// Two wrist targets 0.5 m apart for the ramp experiment (§7.2.1: "the hand was servoed between two
/// targets 0.5 meters apart every 3 seconds"), in {W}.
struct RampPair {
  const char* name;
  Vec3 a, b;
};
/// The thesis's single pair (lateral, in front of the shoulder) first, then three more across the
/// workspace (ours: g_v must bound the arm's own speed wherever it reaches, not on one move only).
inline constexpr int kRampPairs = 4;
RampPair rampPair(int index);

enum class ContactAction : std::uint8_t { push, grab };
enum class ArmCondition : std::uint8_t { still, reaching };

const char* toString(ContactAction a) noexcept;
const char* toString(ArmCondition c) noexcept;

/// The six push and pull directions: ±x, ±y, ±z of {W} (x forward, y left, z up).
inline constexpr int kContactDirections = 6;
Vec3 contactDirection(int index);
const char* contactDirectionName(int index) noexcept;

struct ContactTrialSpec {
  ContactAction action = ContactAction::push;
  ArmCondition condition = ArmCondition::still;
  double kps = 0.2;         // the arm's commanded stiffness
  bool on_palm = true;      // push: on the palm (the hand) or on the forearm's middle; a grab holds the wrist
  double force = 10.0;      // push: peak force [N]
  double pull = 0.0;        // grab: how far the person pulls the grabbed wrist [m] (0: holds it where it is)
  int direction = 0;        // push or pull direction (contactDirection)
  int reach = 0;            // which reach (canonical posture pair) the trial starts from / makes
  double duration = 0.8;    // s, the push or grab (ramps included)
  sim::SimParams params{};  // the simulated robot (the default: physics only)
};

/// What one detector did in a trial: the first signal (after the Slate module's two agreeing cycles).
struct DetectorOutcome {
  bool before = false;    // signalled before the push or grab began (a false alarm of the trial's reach)
  bool detected = false;  // signalled between the onset and 0.3 s after the end
  double latency = -1.0;  // s from the onset to the first signal (−1: none)
};

struct ContactTrialRecord {
  ContactTrialSpec spec;
  DetectorOutcome motion, force, combined;
  double peak_speed = 0.0;    // max ‖JΘ̇‖ in the window, m/s
  double peak_excess = 0.0;   // max ‖JΘ̇‖ − g_v(Kps), m/s
  double peak_error = 0.0;    // max |e| of shoulder pitch and yaw (the signalling joints), N m
  double peak_force = 0.0;    // max applied force, N (truth, for scoring)
  double displacement = 0.0;  // max distance of the wrist from its position at the onset, m (truth)
  bool stable = true;         // the physics stayed stable
};

/// Runs one push or grab trial on a fresh SimRobot with the shipped ContactDetect models.
ContactTrialRecord runContactTrial(const ContactArm& arm, const ContactTrialSpec& spec);

struct FreeReachSpec {
  double kps = 0.5;
  double seconds = 20.0;   // of reaching: a new canonical-posture target every 2 s
  std::uint64_t seed = 1;  // the targets
  sim::SimParams params{};
};

struct FreeReachRecord {
  FreeReachSpec spec;
  int moves = 0;
  double seconds = 0.0;  // scored time (after the first 0.5 s)
  // Signals (rising edges after two agreeing cycles) with no contact in the simulation: false alarms.
  int motion_alarms = 0, force_alarms = 0, combined_alarms = 0;
  // Signals while (or up to 0.3 s after) the arm touched the body: the simulation's contact label.
  int motion_contact = 0, force_contact = 0, combined_contact = 0;
  double contact_seconds = 0.0;  // time the arm touched something (its own body: the world is empty)
  double motion_alarm_seconds = 0.0, force_alarm_seconds = 0.0;  // time spent signalling
  double peak_speed = 0.0, peak_excess = 0.0, peak_error = 0.0;
  bool stable = true;
};

/// Free reaching between canonical postures at a fixed stiffness, scored for false alarms.
FreeReachRecord runFreeReach(const ContactArm& arm, const FreeReachSpec& spec);

struct RampMoveSpec {
  double kps = 0.5;
  int pair = 0;  // rampPair
  sim::SimParams params{};
  std::string variant = "shipped";  // a label for the report (e.g. "no HIC speed limit")
};

struct RampMoveRecord {
  RampMoveSpec spec;
  double vmax_ab = 0.0, vmax_ba = 0.0;  // max ‖JΘ̇‖ of the move A → B and back, m/s (3 s each, §7.2.1)
  double reach_ab = 0.0;                // distance the wrist covered toward B in the first move, m
  double reference_speed = 0.0;         // max speed of the DSP's rate-limited reference at the wrist, m/s
};

/// The ramp experiment's two moves at one fixed stiffness, from rest at the pair's A.
RampMoveRecord runRampMove(const ContactArm& arm, const RampMoveSpec& spec);

}  // namespace domo::examples

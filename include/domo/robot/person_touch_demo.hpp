#pragma once
// PersonTouch (thesis §5.3.1, Fig. 5-3) on the robot interface, with scripted perception: a
// demonstration of module coordination and of the manual-skill template (§5.3.3), not the skills
// layer's PersonSeek / PersonDetect (chapter 8). It runs on the KinematicRobot test double
// (examples/person_touch.cpp, tests/robot/person_touch_test.cpp).
//
// "PersonTouch works as follows: 1. Compute internal readiness based on a desired perceptual state
// (... only act when module PersonDetect signals a person is present); 2. Increase priority of
// modules that may cause readiness (... PersonSeek ... will scan the room for a person); 3.
// Constantly compute a desired action ... (a joint trajectory that will reach to the person); 4.
// Output the readiness value and the computed action to a Slate wire. Allow Slate to decide if the
// action is executed." When the person hides, readiness is lost and PersonTouch relinquishes the
// arm to the next-highest module, while PersonSeek (still raised) scans again. PersonDetect and
// PersonTouch communicate "through the world": PersonSeek turns the head, which lets PersonDetect
// see the person.
//
//   module         resources (fixed priority)   does
//   PersonDetect   —                             sees the person when the head points within the field of view
//   PersonSeek     Head (1.0)                    fixates a detected face, else scans at 0.25 Hz (§8.1.3)
//   IdleGaze       Head (1.5)                    looks straight ahead: owns the head unless PersonSeek is raised
//   ContactDetect  —                             contact when the shoulder-pitch SEA torque exceeds a threshold
//   ArmRest        RightArm (1.0)                holds the right arm at its side: the next-highest arm module
//   PersonTouch    RightArm (2.0)                the manual skill: Ready → Detect → Control (PersonReach) →
//                                                Success (ContactDetect, then RetractArm)
#include <array>
#include <vector>

#include "domo/robot/robot_bridge.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::robot::demo {

/// The scripted person: where and when a person stands in front of the robot.
struct PersonScript {
  struct Visit {
    double from = 0.0;    // arrives, s
    double to = 1e9;      // leaves, s
    bool touches = true;  // touches the offered hand
  };
  std::vector<Visit> visits{{2.0, 3.0, false}, {5.0, 1e9, true}};  // hides during the first reach
  double azimuth = -0.6;                                           // direction of the person, as a neck pan angle, rad
  double touch_delay = 0.5;                                        // the person touches a hand held out this long, s

  /// The visit in progress at time t (nullptr: nobody there).
  const Visit* visitAt(double t) const noexcept {
    for (const Visit& v : visits) {
      if (t >= v.from - 1e-9 && t < v.to - 1e-9) return &v;
    }
    return nullptr;
  }
};

struct PersonTouchParams {
  double fov_half_angle = 0.35;   // PersonDetect sees a person within this angle of the gaze, rad (ours)
  double scan_amplitude = 1.2;    // PersonSeek scan amplitude of the neck pan, rad (ours)
  double scan_frequency = 0.25;   // PersonSeek scan frequency, Hz (§8.1.3: gaze redirected at 0.25 Hz)
  double head_speed = 2.0;        // largest neck pan speed commanded, rad/s (ours)
  double seek_boost = 1.0;        // PersonTouch's increment to PersonSeek's head priority (§5.3.1 step 2)
  double reach_speed = 1.0;       // PersonReach joint speed, rad/s (ours)
  double reach_stiffness = 0.4;   // Kps while reaching: lowered for a safe touch (§8.2)
  double reach_tolerance = 0.02;  // reach complete when every arm joint is this close, rad
  double contact_torque = 1.5;    // ContactDetect threshold on |τ| of the shoulder pitch SEA, N m (ours)
  int contact_timeout_ms = 4000;  // Success stage: no contact within this time fails the skill (ours)
  std::array<double, 6> reach_posture{-1.0, 0.0, 0.0,
                                      0.5,  0.0, 0.0};  // right arm held out; yaw set from the person, rad
  std::array<double, 6> rest_posture{};                 // right arm at the side, rad
};

/// What PersonDetect reports.
struct Face {
  bool present = false;
  double azimuth = 0.0;  // rad, neck pan angle that centres the face
};

/// The process-level wiring of the demonstration (resources from a RobotBridge).
struct PersonTouchDemo {
  slate::Wire<Face>& face;
  slate::Wire<bool>& contact;
  slate::Module& person_detect;
  slate::Module& person_seek;
  slate::Module& idle_gaze;
  slate::Module& contact_detect;
  slate::Module& arm_rest;
  slate::ManualSkill& person_touch;

  static PersonTouchDemo declare(slate::Process& p, RobotBridge& bridge, const PersonScript& person,
                                 const PersonTouchParams& params = {});
};

/// The KinematicRobot torque script of the scripted person: a touch on the right hand held out
/// (shoulder pitch below the reach posture's halfway point for touch_delay) is felt as a torque on
/// the right shoulder pitch SEA.
class TouchTorque {
 public:
  TouchTorque(const PersonScript& person, const PersonTouchParams& params) : person_(person), params_(params) {}
  void operator()(double t, const RobotState& state, JointVector& torque) noexcept;

 private:
  PersonScript person_;
  PersonTouchParams params_;
  double held_out_since_ = -1.0;
};

}  // namespace domo::robot::demo

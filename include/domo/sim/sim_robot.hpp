#pragma once
// SimRobot: the simulated Domo (docs/sim.md), the default robot of libdomo.
//
// Layers (thesis §5.1, Fig. 5-1):
//  * physical layer — MuJoCo 2.2.2 links and contacts generated from data/domo.urdf; for each of
//    the 22 SEAs a motor state integrated in code whose spring torque Ks r² (θ_motor − θ) drives
//    the MuJoCo joint (sea_physics); hand SEAs with the rigidly coupled second knuckle and the
//    spring-loaded fingertip; compliant finger and palm surfaces; two eye cameras on the head
//    chain rendered offscreen (OSMesa) at 30 Hz;
//  * DSP layer — libdomo's actuation::JointController (Eq. 4.2, Eq. 4.4) and safety::SafetyMonitor,
//    run at 1 kHz inside step(), exactly where Domo's DSPs ran them.
// Above the DSP seam a caller writes per-joint commands {angle, Kps, τ_bias, mode} and reads the
// joint state, camera frames (with T_W_C at capture), the gyro and the microphone.
//
// Inside, one step is a pipeline of stages, each owning its state (docs/sim.md "Pipeline"): world
// scripting (forces, the shelf, the person), physics + DSP, the sensors (microphone, eyes); the JSON
// state log is written on demand.
//
// Time: step() advances 1 ms; advance(t, dt) (domo::Steppable) advances dt in 1 ms steps, so a
// SteppedClock can drive the robot from a Slate scheduler, deterministically and faster than real
// time. step() does not allocate (proved in tests/sim with AllocationCounter).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/clock.hpp"
#include "domo/core/types.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/safety/invariant_monitor.hpp"
#include "domo/sim/calibration.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"
#include "domo/sim/sim_person.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::sim {

using robot::CameraFrame;
using robot::Eye;

/// Something the robot said through its speaker (robot::Robot::say).
struct RobotSpeech {
  double time = 0.0;  // [s]
  std::string text;
};

/// Full per-joint state of the simulation (physical layer and DSP outputs).
struct SimJointState {
  double angle = 0.0;           // θ [rad]
  double velocity = 0.0;        // θ̇ [rad/s]
  double spring_torque = 0.0;   // SEA spring torque [N m] (0 for stiff joints)
  double motor_angle = 0.0;     // θ_motor [rad] (joint-equivalent; = θ for stiff joints)
  double motor_velocity = 0.0;  // [rad/s]
  double desired_torque = 0.0;  // τ_desired of Eq. 4.4 [N m]
  double motor_command = 0.0;   // motor command of the DSP [N m]
  std::uint16_t status = 0;     // actuation::JointStatus bits of the last tick
};

class SimRobot final : public robot::Robot, public Steppable {
 public:
  /// Builds the world of `scenario` around the robot of data/domo.urdf.
  explicit SimRobot(const Scenario& scenario = emptyScenario(), const SimParams& params = SimParams{});
  /// The same with a given robot model (it must describe Domo's 29 joints).
  SimRobot(const body::RobotModel& model, const Scenario& scenario, const SimParams& params);
  ~SimRobot() override;
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  // ---- DSP seam: commands in (through robot::Robot::command, which validates them) ----
  /// Commands every joint (a robot::RobotCommand with all 29 bits set); the check says which joint
  /// was rejected, in which case nothing changes. Accepted commands feed the command watchdog.
  robot::CommandCheck setCommands(const actuation::JointArray<actuation::JointCommand>& commands) noexcept;
  /// Commands one joint.
  robot::CommandCheck setCommand(body::Joint joint, const actuation::JointCommand& command) noexcept;
  /// The commands the DSPs hold (the last accepted command of every joint).
  const actuation::JointArray<actuation::JointCommand>& commands() const noexcept;

  // ---- state out: what the DSPs and the sensors measure ----
  std::int64_t timeNs() const noexcept;
  double time() const noexcept;
  /// What the DSPs measure: angle, velocity and spring torque per joint (joints.hpp order).
  const actuation::JointArray<actuation::JointMeasurement>& measurements() const noexcept;
  SimJointState jointState(body::Joint joint) const noexcept;
  /// The DSP outputs of the last tick.
  const actuation::JointArray<actuation::JointOutput>& controllerOutputs() const noexcept;
  /// G(Θ) used by the DSP in the last tick: the holding torque ∂U/∂Θ (actuation's convention).
  const actuation::JointArray<double>& gravityTorques() const noexcept;
  /// Head angular velocity in the head frame [rad/s] (the InterSense gyroscope of §4.5.1).
  Vec3 headGyro() const noexcept;
  /// True while the command watchdog holds the arms in zero-force mode (§5.1).
  bool watchdogExpired() const noexcept;
  /// The safety invariants checked on every step (safety/invariant_monitor.hpp; SimParams::check_invariants).
  const safety::InvariantMonitor& invariants() const noexcept;
  /// Number of active contacts in the physics (robot, objects, furniture).
  int contactCount() const noexcept;
  /// Non-zero when the physics went unstable and was reset (MuJoCo bad-acceleration warnings).
  std::size_t instabilityCount() const noexcept;

  // ---- stepping ----
  /// One tick of the pipeline (1 ms at the default rate; docs/sim.md "Pipeline"): world
  /// scripting, physics + DSP, then the sensors (the eyes render when a frame is due).
  void step() noexcept;
  /// Steppable: advance from t_ns by dt_ns in whole physics steps (the time model of a Slate process).
  void advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept override;
  /// Advances by `seconds` of simulated time.
  void run(double seconds) noexcept;
  double dt() const noexcept;

  // ---- the eyes ----
  /// The nominal intrinsics of the eye images (what the frames carry).
  vision::CameraIntrinsics eyeIntrinsics() const;
  /// The latest frame of an eye (index −1 before the first one). Copies the image; the
  /// robot::Robot interface's grabFrame() reuses the caller's buffer instead.
  CameraFrame latestFrame(Eye eye) const;
  /// Index of the latest frame of an eye (−1 before the first).
  std::int64_t latestFrameIndex(Eye eye) const noexcept;
  /// Renders an eye now (outside the 30 Hz schedule), T_W_C from the joints as last measured.
  CameraFrame renderEye(Eye eye);
  /// Renders the external viewpoint camera (BGR, external_width × external_height).
  cv::Mat renderExternal();

  // ---- the person and speech ----
  SimPerson& person() noexcept;
  /// What the person said since the last call (the text channel of a speech recogniser).
  std::vector<HeardSpeech> takeUtterances();
  /// What the robot said through robot::Robot::say, oldest first (allocates).
  std::vector<RobotSpeech> robotSpeech() const;
  /// Reads up to max_samples microphone samples (16 kHz, 16 bit) recorded since the last call;
  /// returns the number read. Empty unless params.speech_audio is on (and espeak-ng is built in).
  std::size_t readMicrophone(std::int16_t* out, std::size_t max_samples);
  /// True when spoken audio is synthesised into the microphone.
  bool speechAudioEnabled() const noexcept;

  // ---- world scripting: setup, test fixtures and scenario events, between steps ----
  /// Sets the initial posture (qpos, motors relaxed onto gravity) — setup time.
  void setPosture(const actuation::JointArray<double>& angles);
  /// Moves an object (and zeroes its velocity).
  void setObjectPose(const std::string& object, const Iso3& T_W_O);
  /// Test fixture: welds an object to the palm at its current relative pose, or releases it.
  void fixObjectToPalm(const std::string& object, body::Side side, bool fixed);
  /// Applies an external force [N] at a point [m, {W}] of a body until cleared (pushing a link).
  void applyExternalForce(const std::string& body, const Vec3& force_W, const Vec3& point_W);
  void clearExternalForces();
  /// Moves the shelf's leading edge to `position` linearly over `duration` seconds.
  void moveShelf(const Vec3& position, double duration);

  // ---- configuration ----
  const Scenario& scenario() const noexcept;
  const SimParams& params() const noexcept;
  const body::RobotModel& robotModel() const noexcept;

  // ---- logging ----
  /// One JSON object (one line) with the time, joint and motor states, object poses and the
  /// person's state.
  std::string stateJson() const;

  // ---- Truth, for scoring runs and test fixtures only ----
  // What the simulator knows and a robot would have to perceive: skills see the world only
  // through robot::Robot (joint state, camera frames, audio); these score a run or set up a test.
  /// Pose in {W} of a robot link, an object or any other MuJoCo body; throws std::out_of_range.
  Iso3 bodyPose(const std::string& name) const;
  Iso3 objectPose(const std::string& object) const;
  /// Linear velocity [m/s] of an object's frame origin.
  Vec3 objectVelocity(const std::string& object) const;
  /// Point of interest of an object in {W}: a tool's tip, a container's opening, a bottle's top.
  Vec3 objectFeaturePoint(const std::string& object) const;
  /// Robot hand frame {H} of one side in {W} (x out of the palm, z toward the fingers).
  Iso3 handPose(body::Side side) const noexcept;
  /// Where the axis of a cylinder of `radius` [m] held in a power grasp passes: in front of the
  /// palm between thumb and fingers (from the URDF's finger geometry), in {W}. The cylinder's axis
  /// runs along the palm's width (x of the palm link).
  Vec3 graspPoint(body::Side side, double radius = 0.03) const noexcept;
  /// True when the object touches the palm or a finger of that hand on at least `min_links`
  /// distinct links.
  bool objectInHand(const std::string& object, body::Side side, int min_links = 2) const;
  /// The two fiducial sticker centres on the shelf's leading edge, in {W}.
  std::array<Vec3, 2> fiducialPositions() const;
  /// The eye camera pose {C} in {W} now: where the renderer's camera really is (its link and the
  /// mount error). Frames carry the robot's estimate instead (CameraFrame::T_W_C, forward
  /// kinematics of the measured joints), which differs by the calibration error.
  Iso3 cameraPose(Eye eye) const noexcept;
  /// The intrinsics the eye really renders with (eyeIntrinsics() with the focal length error).
  vision::CameraIntrinsics trueEyeIntrinsics(Eye eye) const noexcept;
  /// The calibration error drawn from params().calibration (calibration.hpp).
  const CalibrationDraw& calibration() const noexcept;

  // The compiled MuJoCo model, for tests and inspection.
  /// The generated MuJoCo model (MJCF).
  const std::string& mjcf() const noexcept;
  /// A joint of the compiled MuJoCo model at the current state (tests compare it with the URDF).
  struct ModelJoint {
    Vec3 axis_W = Vec3::Zero();    // joint axis in {W}
    Vec3 anchor_W = Vec3::Zero();  // a point on the axis in {W}
    bool limited = false;
    double lower = 0.0, upper = 0.0;  // [rad]
    double armature = 0.0;            // [kg m²]
  };
  /// Throws std::out_of_range for an unknown joint name (URDF names).
  ModelJoint modelJoint(const std::string& joint) const;
  /// Mass [kg] of a body of the compiled model (URDF link names); throws std::out_of_range.
  double modelBodyMass(const std::string& body) const;
  /// Number of MuJoCo warnings issued in this process so far (0 in a healthy run).
  static std::size_t mujocoWarnings() noexcept;

  /// The stages of the simulation (src/sim/sim_robot_impl.hpp).
  struct Impl;

 protected:
  // robot::Robot
  Status doReadState(robot::RobotState& out) noexcept override;
  Status doCommand(const robot::RobotCommand& cmd) noexcept override;
  Status doGrabFrame(Eye eye, CameraFrame& out) override;
  Status doGrabStereo(robot::StereoFrame& out) override;
  Status doReadAudio(robot::AudioChunk& out) noexcept override;
  Status doSay(std::string_view utterance) noexcept override;
  bool doSpeaking() const noexcept override;

 private:
  std::unique_ptr<Impl> impl_;
  SimPerson person_;
};

}  // namespace domo::sim

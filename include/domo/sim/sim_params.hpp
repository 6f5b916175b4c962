#pragma once
// Parameters of the simulated Domo (docs/sim.md). Defaults are the settings measured for it
// (docs/sim.md, "Measured settings"): 1 kHz Euler physics, elliptic friction cones with impratio 10
// and 10 no-slip iterations (what holds a power grasp without creep), 30 Hz eye cameras without
// shadows or multisampling (what keeps the simulation faster than real time on a CPU).
#include <cstdint>

#include "domo/vision/pinhole_camera.hpp"

namespace domo::sim {

/// Friction of the simulated SEA drive trains (physical layer; ours).
struct DriveFriction {
  double arm_coulomb_force = 5.0;   // [N] Coulomb friction of an arm ballscrew drive, at the spring
  double arm_viscous = 20.0;        // [N s/m] viscous friction of an arm drive, at the spring
  double hand_coulomb_force = 1.0;  // [N] Coulomb friction of a hand drive, at the spring
  double hand_viscous = 10.0;       // [N s/m] viscous friction of a hand drive, at the spring
};

/// Passive joint-side properties added to the URDF model (the URDF has none).
struct JointDynamics {
  double arm_damping = 0.05;           // [N m s/rad] joint-side viscous friction of the arm joints
  double hand_damping = 0.0005;        // [N m s/rad] finger and spread joints
  double head_damping = 0.02;          // [N m s/rad] neck and head joints
  double eye_damping = 0.0002;         // [N m s/rad] eye and eyelid joints
  double stiff_motor_armature = 2e-3;  // [kg m²] reflected rotor inertia of the stiff neck-pan/head motors
  double eye_armature = 2e-5;          // [kg m²] reflected rotor inertia of the eye and eyelid motors
  double fingertip_compliance = 0.03;  // [s] time constant of the spring-loaded fingertip coupling (soft equality)
  double knuckle_coupling = 0.004;     // [s] time constant of the rigid second-knuckle cable coupling
};

/// Contact model (elliptic + impratio 10 + noslip 10 holds a grasp with < 0.05 mm creep; docs/sim.md, "Measured settings").
struct ContactParams {
  bool elliptic_cone = true;              // elliptic friction cones (false: pyramidal)
  double impratio = 10.0;                 // [-] frictional-to-normal impedance ratio
  int noslip_iterations = 10;             // [-] no-slip solver iterations (0 disables)
  bool multiccd = false;                  // several contacts for convex pairs (45 % slower)
  double finger_friction = 1.0;           // [-] sliding friction of the rubber finger and palm pads
  double finger_solref_timeconst = 0.01;  // [s] contact time constant of the compliant finger/palm surfaces
  double finger_solimp_width = 0.004;     // [m] penetration over which the pad stiffens (compliant surface)
  int max_contacts = 400;                 // nconmax
  int max_constraint_rows = 1500;         // njmax
  int stack_size = 3000000;  // nstack [mjtNum]: MuJoCo's per-step arena (24 MB; the automatic size is 260 MB)
};

/// What the robot's calibration gets wrong about its eyes (docs/sim.md, "Camera poses and calibration
/// error"). Magnitudes only; each sign, direction and axis is drawn from `seed` (calibration.hpp). The
/// robot's forward kinematics uses the URDF and the nominal intrinsics; the renderer uses the truth.
struct CalibrationError {
  // [rad] encoder offset of each head joint on the camera chains: reported − true angle, seeded sign
  double head_joint_offset = 0.0;
  double mount_translation = 0.0;  // [m] each eye camera's displacement from its URDF mount, seeded direction
  double mount_rotation = 0.0;     // [rad] each eye camera's rotation about its URDF mount, seeded axis
  // [-] fraction by which each eye's rendered focal length differs from eye_intrinsics, seeded sign (< 0.5)
  double focal_error = 0.0;
  std::uint64_t seed = 1;  // seed of the draw (the same seed gives the same robot)
  /// A robot calibrated by hand: 1° per head joint, 5 mm and 1° per eye mount, 2 % focal length.
  static CalibrationError realistic() noexcept {
    CalibrationError e;
    e.head_joint_offset = 1.0 * 3.14159265358979323846 / 180.0;
    e.mount_translation = 0.005;
    e.mount_rotation = 1.0 * 3.14159265358979323846 / 180.0;
    e.focal_error = 0.02;
    return e;
  }
};

struct SimParams {
  double physics_rate_hz = 1000.0;  // [Hz] physical and DSP layer rate (§5.1: 1 kHz)
  // Eye cameras (§4.1.1): rendered offscreen with OSMesa.
  bool render_eyes = true;                    // render the two eye cameras at camera_rate_hz
  double camera_rate_hz = 30.0;               // [Hz] eye camera frame rate
  int image_width = 320;                      // [px] eye image width (320×240 or 160×120)
  int image_height = 240;                     // [px]
  vision::CameraIntrinsics eye_intrinsics{};  // at 320×240; scaled to image_width (square pixels)
  // External viewpoint camera for videos (rendered on request; its pose is Scenario::external_view).
  int external_width = 640;   // [px]
  int external_height = 480;  // [px]
  // Render settings (docs/sim.md, "Measured settings").
  bool shadows = false;             // shadow maps cost 12-20 ms per image on llvmpipe
  int msaa_samples = 0;             // offscreen multisampling (0: off)
  double image_noise_stddev = 2.0;  // [grey levels] Gaussian sensor noise added to eye images (seeded)
  CalibrationError calibration{};   // zero: the robot knows its cameras exactly (see realistic())
  ContactParams contact{};
  DriveFriction drive{};
  JointDynamics joints{};
  bool run_safety_monitor = true;       // run domo::safety::SafetyMonitor before the joint controller (watchdog)
  bool hic_speed_limit = true;          // and its HIC-derived arm joint speed limits at 100 Hz (§4.6.1)
  bool check_invariants = true;         // the safety invariants on every step (sim/invariants.hpp)
  bool speech_audio = false;            // synthesise spoken commands into the microphone (needs DOMO_WITH_SPEECH)
  double microphone_rate_hz = 16000.0;  // [Hz] microphone sample rate
  double log_period = 0.01;             // [s] period of the JSON-lines state log (when enabled)
};

}  // namespace domo::sim

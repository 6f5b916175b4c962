#pragma once
// The fixed-size values that the skills' perception modules publish on Slate wires (and the
// perception front end hands to them), so every module reads the same percepts each cycle.
#include <array>
#include <cstdint>

#include "domo/attention/ses_point.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/learning/contact_detect.hpp"

namespace domo::skills {

// --- PersonDetect (§8.1.2) -------------------------------------------------------------------------

/// A face in one image: detected (Viola-Jones) or followed by the block tracker between detections.
struct FaceObservation {
  bool present = false;       // a face is seen in this image
  bool detected = false;      // by the face detector (false: by the tracker)
  Vec2 pixel = Vec2::Zero();  // centre, pixels of the detection image (160×120)
  double width_px = 0.0;      // detector box width, pixels
  double depth = 0.0;         // distance along the optical axis from the box width, m
  Vec3 x_W = Vec3::Zero();    // face centre in {W}, m
  attention::SesPoint x_S;    // the same in the Sensory EgoSphere
  double prior = 0.0;         // p(x_S | face) relative to its peak (windowed), or 1 before the distribution has data
};

/// A hand: a skin-coloured interest region that is not the face, while a face is present.
struct HandObservation {
  Vec2 pixel = Vec2::Zero();  // region centre, pixels
  double radius_px = 0.0;     // region radius, pixels
  attention::SesPoint x_S;    // on the 500 mm sphere (depth unknown, §6.3)
  double skin = 0.0;          // p(K | skin), the mean of p(k | skin) over the region
};

/// What the perception front end found in one image (LatestValue<PersonPercept>).
struct PersonPercept {
  static constexpr int kMaxHands = 4;
  double stamp = 0.0;       // capture time of the image, s (robot clock)
  std::int64_t frame = -1;  // camera frame index
  FaceObservation face;
  std::array<HandObservation, kMaxHands> hands{};
  int hand_count = 0;
  bool waving = false;              // p(x_Sh | hand) > ε_h (§8.1.2)
  attention::SesPoint waving_at;    // x_Sh = argmax p(x_S | hand)
  double waving_probability = 0.0;  // p(x_Sh | hand)
  bool search_target_valid = false;
  attention::SesPoint search_target;  // a location drawn from p(x_S | face) for PersonSeek (§8.1.3)
  bool skin_trained = false;          // the skin model has data
  int faces_rejected = 0;             // detections ignored in this image because p(x_S | face) < 0.35
};

/// PersonDetect's output wire: the person as the SES holds it (filtered, with the 1 s timeout).
struct PersonState {
  Stamped<attention::SesPoint> face;    // ok while the face is active in the SES
  Vec3 face_W = Vec3::Zero();           // the filtered face location in {W}
  double last_face_seen = -1.0;         // process time of the last face observation, s (−1: never)
  Stamped<attention::SesPoint> waving;  // ok while waving is detected
  bool search_target_valid = false;     // a location to look for a person
  attention::SesPoint search_target;
  std::int64_t frames = 0;  // images processed so far
  bool present() const noexcept { return face.ok(); }
};

// --- ContactDetect (§7.2) and GraspDetect (§7.3) -----------------------------------------------------

struct ContactState {
  Status status = Status::no_estimate;
  bool contact = false;  // signalled this cycle
  learning::ContactSource source = learning::ContactSource::none;
  double since = -1.0;        // process time the current contact began, s
  double hand_speed = 0.0;    // ‖JΘ̇‖, m/s
  double speed_excess = 0.0;  // ‖JΘ̇‖ − g_v(Kps), m/s
  Eigen::Matrix<double, 6, 1> torque_error = Eigen::Matrix<double, 6, 1>::Zero();  // τ_dyn − τ_sense (tared), N m
  double stiffness = 1.0;                                                          // the arm's commanded Kps used
  std::uint32_t tare_sequence = 0;                                                 // the last tare request served
};

struct GraspPercept {
  Status status = Status::no_estimate;
  bool grasped = false;       // a stable grasp (§7.3)
  double aperture = 0.0;      // g_a(Θ), m
  double net_torque = 0.0;    // Σ knuckle torques, N m
  double net_speed = 0.0;     // |Σ knuckle velocities|, rad/s
  double since = -1.0;        // process time the grasp was first signalled, s
  bool fingers_open = false;  // every knuckle below GraspRelease's open threshold
};

/// What a motor module (PersonReach, RetractArm, PowerGrasp, GraspRelease) reports on its status wire.
enum class MotorPhase : std::uint8_t { idle, moving, arrived, failed };
struct MotorStatus {
  MotorPhase phase = MotorPhase::idle;
  bool owns = false;                           // owns its resource this cycle
  double since = 0.0;                          // process time the phase began, s
  std::uint32_t activations = 0;               // times the module took its resource
  Status target_status = Status::no_estimate;  // PersonReach: ok when the target was reachable
};

}  // namespace domo::skills

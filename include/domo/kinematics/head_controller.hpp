#pragma once
// HeadController: Domo's gaze control (thesis §4.5.2). The target x_S of the attention system
// projects to a pixel [u, v] (relative to the image centre) in each camera; each eye pan servos
// its own camera's u with a P velocity loop θ̇ = −Kp u, and the shared eye tilt servos the mean
// v, with the error limited to 50 px at 320×240 "so as to prevent excessive velocities". The
// eyes verge on the target's depth, limited to at least 200 mm from the eyes so the gaze looks
// natural. The head's redundancy keeps the eyes centred in their range: the neck pan helps the
// eye pans, θ_desired = θ_n + Kc θ_e, and the neck pitch and head pitch help the eye tilt in the
// same way; the neck roll, head roll and eyelids are left free for expression.
//
// Kc is applied per control step; the params give it as a rate, Kc = gain · dt, so the behaviour
// does not depend on the step length. The signs of the loops come from the body model (the
// direction each joint moves the image), not from hand-written conventions.
//
// step() is noexcept and allocation-free after construction (100 Hz sensorimotor layer, §5.1).
#include <array>

#include "domo/body/joints.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::kinematics {

/// The nine head joints in joints.hpp order: neck_pan, neck_pitch, neck_roll, head_roll,
/// head_pitch, eye_tilt, right_eye_pan, left_eye_pan, eyelids.
using HeadVec = Eigen::Matrix<double, 9, 1>;

struct HeadControllerParams {
  // Kp [rad/s per px] of θ̇ = −Kp u for the eye pans and tilt (§4.5.2; ours: 50 px → 1.5 rad/s, smooth-pursuit speed)
  double eye_gain = 0.03;
  double max_pixel_error = 50.0;   // px, the error limit at reference_width (§4.5.2)
  double reference_width = 320.0;  // px, the image width the limit is stated for (§4.5.2: 320×240)
  double focal_length = 277.1;   // px, f of the images the errors are measured in (CameraIntrinsics default, 320×240)
  double image_width = 320.0;    // px, width of those images (scales the error limit)
  double min_depth = 0.2;        // m, the nearest the eyes verge (§4.5.2: 200 mm)
  double neck_pan_gain = 2.0;    // 1/s: Kc = gain·dt in θ_d = θ_n + Kc θ_e for the neck pan (§4.5.2; ours)
  double neck_pitch_gain = 0.8;  // 1/s: the same for the neck pitch helping the eye tilt (ours)
  double head_pitch_gain = 1.2;  // 1/s: the same for the head pitch helping the eye tilt (ours)
};

struct GazeCommand {
  Status status = Status::invalid_input;  // ok, or invalid_input (then angle holds the current posture)
  HeadVec angle = HeadVec::Zero();        // desired joint angles (rad), clamped to the joint limits
  HeadVec velocity = HeadVec::Zero();     // the velocities the step commands (rad/s)
  std::array<bool, 9> commanded{};        // false: the joint is left free (neck roll, head roll, eyelids)
  Vec2 error_right = Vec2::Zero();        // px: target pixel relative to the right image centre, before limiting
  Vec2 error_left = Vec2::Zero();         // px: the same, left camera
  Vec3 fixation = Vec3::Zero();           // the point the eyes servo to ({W}): the target, depth-limited
  bool ok() const noexcept { return status == Status::ok; }
};

class HeadController {
 public:
  /// `model` must outlive the controller. Throws std::invalid_argument for bad params.
  explicit HeadController(const body::RobotModel& model, const HeadControllerParams& params = {});

  /// One step toward fixating the world point target_W with the head at q (9 joints, head order)
  /// after dt seconds. Non-finite input or dt ≤ 0 gives status invalid_input and holds q.
  GazeCommand step(const HeadVec& q, const Vec3& target_W, double dt) noexcept;

  /// One step from the target's pixels in each camera, relative to the image centres (the thesis's
  /// [u_r, v_r], [u_l, v_l]); no depth limit is applied here.
  GazeCommand stepPixels(const HeadVec& q, const Vec2& right_px, const Vec2& left_px, double dt) noexcept;

  /// Pixels (relative to the image centre) of p_W in each camera at posture q; false if p_W is not
  /// in front of both cameras. Uses the same model and focal length as step().
  bool project(const HeadVec& q, const Vec3& p_W, Vec2& right_px, Vec2& left_px) noexcept;

  /// Camera poses T_W_C at posture q (right = 0, left = 1).
  Iso3 cameraPose(const HeadVec& q, body::Side side) noexcept;

  const HeadControllerParams& params() const noexcept { return p_; }
  /// Signs from the model: how each eye joint moves its pixel (∂u/∂pan, ∂v/∂tilt), and whether the
  /// neck pan, neck pitch and head pitch turn the gaze the same way as the eye joints they help.
  double panSign() const noexcept { return pan_sign_; }
  double tiltSign() const noexcept { return tilt_sign_; }

 private:
  void forward(const HeadVec& q) noexcept;
  Vec2 pixelOf(const Iso3& T_W_C, const Vec3& p_W, bool& in_front) const noexcept;

  const body::RobotModel* model_;
  HeadControllerParams p_;
  body::RobotData data_;
  VecX q29_;
  std::array<int, 2> camera_link_{};
  HeadVec lower_, upper_, vmax_;
  double pan_sign_ = 1.0;         // sign of ∂u/∂θ_eye_pan
  double tilt_sign_ = -1.0;       // sign of ∂v/∂θ_eye_tilt
  double neck_pan_sign_ = 1.0;    // +1 if neck pan and eye pan turn the gaze the same way
  double neck_pitch_sign_ = 1.0;  // +1 if neck pitch and eye tilt do
  double head_pitch_sign_ = 1.0;  // +1 if head pitch and eye tilt do
};

}  // namespace domo::kinematics

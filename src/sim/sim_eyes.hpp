#pragma once
// The eyes, a sensor stage of SimRobot's tick (internal to domo::sim; pipeline in docs/sim.md):
// the two eye cameras of the head chain (§4.1.1), rendered offscreen (renderer.hpp, OSMesa) from
// the same physics state at camera_rate_hz (30 Hz), with seeded Gaussian image noise. Each eye
// keeps its latest frame: RGB pixels, capture time, index and T_W_C at capture. T_W_C is what the
// robot can know: the body model's forward kinematics of the joint angles measured at capture (the
// URDF mount, the head encoders' readings), not the rendered camera's true pose, which differs by
// the calibration error (SimParams::calibration). captureIfDue() does not allocate.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/sim/sim_params.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "fast_noise.hpp"
#include "renderer.hpp"
#include "world.hpp"

namespace domo::sim::detail {

class Eyes {
 public:
  using Measurements = actuation::JointArray<actuation::JointMeasurement>;

  /// Looks up the eye cameras of `world` and the camera links of `model` (the robot's body model),
  /// sizes the images from `params` (checked before); the image noise is seeded from the
  /// scenario's seed. Keeps references to all three.
  Eyes(World& world, const body::RobotModel& model, const SimParams& params, std::uint64_t seed);
  Eyes(const Eyes&) = delete;
  Eyes& operator=(const Eyes&) = delete;

  /// Creates the OSMesa renderer if there is none yet (setup time: allocates, may throw).
  void ensureRenderer();
  /// The tick's camera: when params.render_eyes is on and a frame is due at `now` [s], renders
  /// both eyes (eye e = 0 right, 1 left) and stamps them with `now` and T_W_C, the forward
  /// kinematics of the joint angles `measured` at capture.
  void captureIfDue(double now, const Measurements& measured) noexcept;

  const vision::CameraIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  /// Index of the latest frame of eye e (−1 before the first).
  std::int64_t latestIndex(int e) const noexcept { return eyes_[static_cast<std::size_t>(e)].index; }
  /// Fills f with the latest frame of eye e (BGR); reuses f.image when it has the right size and type.
  void latestInto(int e, robot::CameraFrame& f) const;
  /// Renders eye e now, outside the schedule (frame index −1), stamped `now`, with T_W_C from `measured`.
  robot::CameraFrame renderNow(int e, double now, const Measurements& measured);
  /// Renders the external viewpoint camera (BGR, external_width × external_height).
  cv::Mat renderExternal();
  /// Truth: the pose {C} in {W} eye e renders from now (its link's pose and the mount error).
  Iso3 truePose(int e) const noexcept { return world_.cameraPose(eyes_[static_cast<std::size_t>(e)].camera); }
  /// Truth: the intrinsics eye e renders with (the focal length with the calibration error).
  vision::CameraIntrinsics trueIntrinsics(int e) const noexcept;

 private:
  struct EyeBuffer {
    std::vector<std::uint8_t> rgb;
    double stamp = 0.0;
    std::int64_t index = -1;
    Iso3 T_W_C = Iso3::Identity();
    robot::JointVector q = robot::JointVector::Zero();  // measured angles at capture
    int camera = -1;
    int link = -1;  // the {C} link in the body model
  };

  void renderInto(EyeBuffer& b, double now) noexcept;
  void forward(const Measurements& measured) noexcept;
  void frameInto(const EyeBuffer& b, int e, robot::CameraFrame& f) const;

  World& world_;
  const body::RobotModel& model_;
  const SimParams& params_;
  body::RobotData data_;  // forward kinematics of the measured joints (sized at construction)
  VecX q29_;
  std::unique_ptr<Renderer> renderer_;
  std::array<EyeBuffer, 2> eyes_;
  std::int64_t next_frame_ = 0;  // index of the next scheduled frame
  FastNoise image_noise_;
  vision::CameraIntrinsics intrinsics_;
};

}  // namespace domo::sim::detail

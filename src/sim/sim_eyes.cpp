#include "sim_eyes.hpp"

#include <opencv2/imgproc.hpp>

#include "scene_builder.hpp"

namespace domo::sim::detail {

Eyes::Eyes(World& world, const body::RobotModel& model, const SimParams& p, std::uint64_t seed)
    : world_(world),
      model_(model),
      params_(p),
      data_(model),
      q29_(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))),
      image_noise_(seed * 0x9E37u + 11u) {
  intrinsics_ = p.eye_intrinsics.scaled(static_cast<double>(p.image_width) / p.eye_intrinsics.width);
  intrinsics_.width = p.image_width;
  intrinsics_.height = p.image_height;
  for (std::size_t e = 0; e < 2; ++e) {
    eyes_[e].camera = world_.camera(kEyeCamera[e]);
    eyes_[e].link = model.chain(e == 0 ? body::kHeadRightCameraChain : body::kHeadLeftCameraChain).tip_link;
    eyes_[e].rgb.assign(static_cast<std::size_t>(p.image_width * p.image_height * 3), 0);
  }
}

void Eyes::ensureRenderer() {
  if (!renderer_) renderer_ = std::make_unique<Renderer>(world_.m(), params_.shadows);
}

vision::CameraIntrinsics Eyes::trueIntrinsics(int e) const noexcept {
  vision::CameraIntrinsics k = intrinsics_;
  k.f *= world_.calibration().focal_scale[static_cast<std::size_t>(e)];
  return k;
}

void Eyes::forward(const Measurements& measured) noexcept {
  for (std::size_t j = 0; j < body::kJointCount; ++j) q29_[static_cast<Eigen::Index>(j)] = measured[j].angle;
  body::forwardKinematics(model_, data_, q29_);  // q29_ has 29 entries: never throws
}

void Eyes::captureIfDue(double now, const Measurements& measured) noexcept {
  if (!params_.render_eyes) return;
  const double frame_time = static_cast<double>(next_frame_) / params_.camera_rate_hz;
  if (now + 1e-9 < frame_time) return;
  // The renderer is created by the owner (SimRobot) before the first due frame.
  if (renderer_) {
    forward(measured);
    for (EyeBuffer& b : eyes_) renderInto(b, now);
  }
  ++next_frame_;
}

void Eyes::renderInto(EyeBuffer& b, double now) noexcept {
  if (!renderer_->render(world_.m(), world_.d(), b.camera, params_.image_width, params_.image_height, b.rgb.data())) {
    return;
  }
  if (params_.image_noise_stddev > 0.0) {
    const double s = params_.image_noise_stddev;
    for (std::uint8_t& px : b.rgb) {
      const double v = px + s * image_noise_.gaussian();
      px = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v + 0.5));
    }
  }
  b.stamp = now;
  b.T_W_C = body::linkPose(data_, b.link);  // forward kinematics of the measured angles (forward())
  b.q = q29_;
  b.index = next_frame_;
}

void Eyes::frameInto(const EyeBuffer& b, int e, robot::CameraFrame& f) const {
  f.stamp = b.stamp;
  f.index = b.index;
  f.eye = static_cast<robot::Eye>(e);
  f.T_W_C = b.T_W_C;
  f.joint_angles = b.q;
  f.intrinsics = intrinsics_;
  const cv::Mat rgb(params_.image_height, params_.image_width, CV_8UC3, const_cast<std::uint8_t*>(b.rgb.data()));
  f.image.create(params_.image_height, params_.image_width, CV_8UC3);
  cv::cvtColor(rgb, f.image, cv::COLOR_RGB2BGR);
}

void Eyes::latestInto(int e, robot::CameraFrame& f) const { frameInto(eyes_[static_cast<std::size_t>(e)], e, f); }

robot::CameraFrame Eyes::renderNow(int e, double now, const Measurements& measured) {
  ensureRenderer();
  const EyeBuffer& eye = eyes_[static_cast<std::size_t>(e)];
  EyeBuffer b;
  b.camera = eye.camera;
  b.link = eye.link;
  b.rgb.assign(eye.rgb.size(), 0);
  mj_forward(world_.m(), world_.d());
  forward(measured);
  renderInto(b, now);
  b.index = -1;
  robot::CameraFrame f;
  frameInto(b, e, f);
  return f;
}

cv::Mat Eyes::renderExternal() {
  ensureRenderer();
  const SimParams& p = params_;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(p.external_width * p.external_height * 3));
  const int cam = world_.camera(kExternalCamera);
  renderer_->render(world_.m(), world_.d(), cam, p.external_width, p.external_height, rgb.data());
  cv::Mat out;
  cv::cvtColor(cv::Mat(p.external_height, p.external_width, CV_8UC3, rgb.data()), out, cv::COLOR_RGB2BGR);
  return out;
}

}  // namespace domo::sim::detail

#include "sim_eyes.hpp"

#include <opencv2/imgproc.hpp>

#include "scene_builder.hpp"

namespace domo::sim::detail {

Eyes::Eyes(World& world, const SimParams& p, std::uint64_t seed)
    : world_(world), params_(p), image_noise_(seed * 0x9E37u + 11u) {
  intrinsics_ = p.eye_intrinsics.scaled(static_cast<double>(p.image_width) / p.eye_intrinsics.width);
  intrinsics_.width = p.image_width;
  intrinsics_.height = p.image_height;
  for (std::size_t e = 0; e < 2; ++e) {
    eyes_[e].camera = world_.camera(kEyeCamera[e]);
    eyes_[e].link = world_.body(e == 0 ? "right_camera" : "left_camera");
    eyes_[e].rgb.assign(static_cast<std::size_t>(p.image_width * p.image_height * 3), 0);
  }
}

void Eyes::ensureRenderer() {
  if (!renderer_) renderer_ = std::make_unique<Renderer>(world_.m(), params_.shadows);
}

void Eyes::captureIfDue(double now) noexcept {
  if (!params_.render_eyes) return;
  const double frame_time = static_cast<double>(next_frame_) / params_.camera_rate_hz;
  if (now + 1e-9 < frame_time) return;
  // The renderer is created by the owner (SimRobot) before the first due frame.
  if (renderer_) {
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
  b.T_W_C = world_.bodyPose(b.link);
  b.index = next_frame_;
}

void Eyes::frameInto(const EyeBuffer& b, int e, robot::CameraFrame& f) const {
  f.stamp = b.stamp;
  f.index = b.index;
  f.eye = static_cast<robot::Eye>(e);
  f.T_W_C = b.T_W_C;
  f.intrinsics = intrinsics_;
  const cv::Mat rgb(params_.image_height, params_.image_width, CV_8UC3, const_cast<std::uint8_t*>(b.rgb.data()));
  f.image.create(params_.image_height, params_.image_width, CV_8UC3);
  cv::cvtColor(rgb, f.image, cv::COLOR_RGB2BGR);
}

void Eyes::latestInto(int e, robot::CameraFrame& f) const { frameInto(eyes_[static_cast<std::size_t>(e)], e, f); }

robot::CameraFrame Eyes::renderNow(int e, double now) {
  ensureRenderer();
  const EyeBuffer& eye = eyes_[static_cast<std::size_t>(e)];
  EyeBuffer b;
  b.camera = eye.camera;
  b.link = eye.link;
  b.rgb.assign(eye.rgb.size(), 0);
  mj_forward(world_.m(), world_.d());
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

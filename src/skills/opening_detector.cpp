// OpeningDetector and OpeningPerceptionRunner: the container's opening in single images (thesis §10.3.1),
// outside the tick (opening_detector.hpp).
#include "domo/skills/opening_detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

void OpeningDetectorParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("OpeningDetectorParams.") + f + ": " + why);
  };
  if (!(min_scale > 0.0) || !(max_scale > min_scale)) bad("min_scale/max_scale", "need 0 < min_scale < max_scale");
  if (!(max_offset > 0.0)) bad("max_offset", "must be > 0");
  if (!std::isfinite(min_response)) bad("min_response", "must be finite");
  regions.validate();
}

OpeningDetector::OpeningDetector(const OpeningDetectorParams& params)
    : params_((params.validate(), params)), regions_(params.regions) {}

const OpeningSighting& OpeningDetector::process(const robot::CameraFrame& frame, const OpeningPrior& prior) {
  result_ = OpeningSighting{};
  result_.stamp = frame.stamp;
  result_.frame = frame.index;
  result_.prior_sequence = prior.sequence;
  if (!prior.valid || !prior.centre_W.allFinite() || !(prior.radius > 0.0) || !std::isfinite(prior.radius))
    return result_;
  if (frame.image.empty() || !frame.T_W_C.matrix().allFinite()) return result_;
  const vision::PinholeCamera camera(frame.intrinsics);
  // The prediction: the prior's centre and radius through the camera pose of the measured head.
  const Vec3 c_C = frame.T_W_C.inverse() * prior.centre_W;
  const auto predicted = camera.project(c_C);
  if (!predicted || !(c_C.z() > 0.0)) return result_;
  result_.predicted = *predicted;
  result_.predicted_radius_px = frame.intrinsics.f * prior.radius / c_C.z();
  // InterestRegions on the single image, no motion cues (§10.3.1).
  if (frame.image.channels() == 3) {
    cv::cvtColor(frame.image, gray_, cv::COLOR_BGR2GRAY);
  } else {
    frame.image.copyTo(gray_);
  }
  const std::vector<vision::InterestRegion>& regions = regions_.detect(gray_);
  result_.regions = static_cast<int>(regions.size());
  const double r0 = result_.predicted_radius_px;
  const vision::InterestRegion* best = nullptr;
  double best_score = 0.0;
  for (const vision::InterestRegion& r : regions) {
    // "Regions far from the prediction or of an unlikely size are discounted."
    if (!(r.response > params_.min_response)) continue;
    const double scale = r.radius / r0;
    if (scale < params_.min_scale || scale > params_.max_scale) continue;
    const double offset = (r.centre - result_.predicted).norm() / r0;
    if (offset > params_.max_offset) continue;
    ++result_.candidates;
    const double score = r.response / (1.0 + offset * offset);
    if (best == nullptr || score > best_score) {
      best = &r;
      best_score = score;
    }
  }
  if (best == nullptr) return result_;
  // The eye ray through the region's centre on the rim plane z = prior.centre_W.z (ours: one eye and the
  // prior's height).
  const Vec3 o = frame.T_W_C.translation();
  const Vec3 d = frame.T_W_C.linear() * camera.backproject(best->centre, 1.0);
  if (!(std::abs(d.z()) > 1e-9)) return result_;
  const double s = (prior.centre_W.z() - o.z()) / d.z();
  if (!(s > 0.0) || !std::isfinite(s)) return result_;
  result_.status = Status::ok;
  result_.pixel = best->centre;
  result_.radius_px = best->radius;
  result_.response = best->response;
  result_.eye_W = o;
  result_.centre_W = o + s * d;
  return result_;
}

OpeningPerceptionRunner::OpeningPerceptionRunner(robot::Robot& robot, OpeningDetector& detector,
                                                 LatestValue<OpeningPrior>& priors, LatestValue<OpeningSighting>& out)
    : robot_(robot), detector_(detector), priors_(priors), out_(out) {}

bool OpeningPerceptionRunner::poll() {
  priors_.read(prior_);
  if (!prior_.valid) return false;
  if (robot_.grabFrame(detector_.params().eye, frame_) != Status::ok) return false;
  if (frame_.index == last_index_ || frame_.image.empty()) return false;
  last_index_ = frame_.index;
  const OpeningSighting& s = detector_.process(frame_, prior_);
  ++processed_;
  if (s.status == Status::ok) {
    out_.write(s);
    ++published_;
  }
  return true;
}

}  // namespace domo::skills

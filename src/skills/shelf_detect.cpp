// ShelfDetect (thesis §7.4, Appendix A 25): two green fiducials by HSV thresholding and blobs.
#include "domo/skills/shelf_detect.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

void ShelfDetectorParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("ShelfDetectorParams.") + f + ": " + why);
  };
  if (hue_min < 0 || hue_max > 179 || hue_min >= hue_max) bad("hue_min/hue_max", "need 0 <= hue_min < hue_max <= 179");
  if (saturation_min < 0 || saturation_min > 255) bad("saturation_min", "must be in [0, 255]");
  if (value_min < 0 || value_min > 255) bad("value_min", "must be in [0, 255]");
  if (!(min_area_fraction > 0.0) || !(max_area_fraction > min_area_fraction) || !(max_area_fraction <= 1.0)) {
    bad("min_area_fraction/max_area_fraction", "need 0 < min < max <= 1");
  }
  if (!(fiducial_spacing > 0.0) || !std::isfinite(fiducial_spacing)) bad("fiducial_spacing", "must be finite and > 0");
  if (!(min_ray_drop > 0.0 && min_ray_drop < 1.0)) bad("min_ray_drop", "must be in (0, 1)");
  if (!(min_range > 0.0) || !(max_range > min_range) || !std::isfinite(max_range))
    bad("min_range/max_range", "need 0 < min < max");
}

Status shelfEdgeFromRays(const Vec3& o, const std::array<Vec3, 2>& d, const ShelfDetectorParams& p,
                         std::array<Vec3, 2>& x) noexcept {
  if (!o.allFinite() || !d[0].allFinite() || !d[1].allFinite()) return Status::invalid_input;
  double l0 = 0.0, l1 = 0.0;
  if (d[0].z() < -p.min_ray_drop && d[1].z() < -p.min_ray_drop) {
    // Level edge (ours): o.z + l0 d0z = o.z + l1 d1z, and ‖l0 d0 − l1 d1‖ = spacing.
    const double r = d[0].z() / d[1].z();
    const double n = (d[0] - r * d[1]).norm();
    if (!(n > 1e-9)) return Status::indeterminate;
    l0 = p.fiducial_spacing / n;
    l1 = r * l0;
  } else {
    // Near the eye's height: the same range for both stickers.
    const double n = (d[0] - d[1]).norm();
    if (!(n > 1e-9)) return Status::indeterminate;
    l0 = l1 = p.fiducial_spacing / n;
  }
  if (!(l0 >= p.min_range && l0 <= p.max_range && l1 >= p.min_range && l1 <= p.max_range)) return Status::indeterminate;
  x[0] = o + l0 * d[0];
  x[1] = o + l1 * d[1];
  return Status::ok;
}

struct ShelfDetector::Buffers {
  cv::Mat hsv, mask, labels, stats, centroids;
};

ShelfDetector::ShelfDetector(const ShelfDetectorParams& params) : params_(params) {
  params_.validate();
  buffers_ = new Buffers();
}

ShelfDetector::~ShelfDetector() { delete buffers_; }

ShelfPercept ShelfDetector::process(const robot::CameraFrame& frame) {
  ShelfPercept out;
  out.stamp = frame.stamp;
  out.frame = frame.index;
  out.T_W_C = frame.T_W_C;
  if (frame.image.empty() || frame.image.type() != CV_8UC3 || !frame.T_W_C.matrix().allFinite()) {
    out.status = Status::invalid_input;
    return out;
  }
  Buffers& b = *buffers_;
  // "an HSV color filter and blob detector" (§7.4).
  cv::cvtColor(frame.image, b.hsv, cv::COLOR_BGR2HSV);
  cv::inRange(b.hsv, cv::Scalar(params_.hue_min, params_.saturation_min, params_.value_min),
              cv::Scalar(params_.hue_max, 255, 255), b.mask);
  const int n = cv::connectedComponentsWithStats(b.mask, b.labels, b.stats, b.centroids, 8, CV_32S);
  const double pixels = static_cast<double>(frame.image.total());
  const double min_area = std::max(1.0, params_.min_area_fraction * pixels);
  const double max_area = params_.max_area_fraction * pixels;
  // The two largest blobs within the size range.
  int best[2] = {-1, -1};
  for (int i = 1; i < n; ++i) {
    const double a = b.stats.at<int>(i, cv::CC_STAT_AREA);
    if (a < min_area || a > max_area) continue;
    ++out.blobs;
    if (best[0] < 0 || a > b.stats.at<int>(best[0], cv::CC_STAT_AREA)) {
      best[1] = best[0];
      best[0] = i;
    } else if (best[1] < 0 || a > b.stats.at<int>(best[1], cv::CC_STAT_AREA)) {
      best[1] = i;
    }
  }
  if (best[1] < 0) {
    out.status = Status::no_estimate;  // fewer than two stickers
    return out;
  }
  for (int k = 0; k < 2; ++k) {
    out.pixel[static_cast<std::size_t>(k)] =
        Vec2(b.centroids.at<double>(best[k], 0), b.centroids.at<double>(best[k], 1));
    out.area_px[static_cast<std::size_t>(k)] = b.stats.at<int>(best[k], cv::CC_STAT_AREA);
  }
  if (out.pixel[0].x() > out.pixel[1].x()) {
    std::swap(out.pixel[0], out.pixel[1]);
    std::swap(out.area_px[0], out.area_px[1]);
  }
  // The pixel rays into {W} with the camera pose at capture (pinhole model, §4.1.1).
  const vision::PinholeCamera cam(frame.intrinsics);
  const std::array<Vec3, 2> rays{frame.T_W_C.linear() * cam.ray(out.pixel[0]),
                                 frame.T_W_C.linear() * cam.ray(out.pixel[1])};
  out.status = shelfEdgeFromRays(frame.T_W_C.translation(), rays, params_, out.fiducial_W);
  if (out.ok()) {
    out.edge_mid_W = 0.5 * (out.fiducial_W[0] + out.fiducial_W[1]);
    out.edge_dir_W = (out.fiducial_W[1] - out.fiducial_W[0]).normalized();
  }
  return out;
}

// --- the runner -------------------------------------------------------------------------------------

ShelfPerceptionRunner::ShelfPerceptionRunner(robot::Robot& robot, ShelfDetector& detector,
                                             LatestValue<ShelfPercept>& out, robot::Eye eye)
    : robot_(robot), detector_(detector), out_(out), eye_(eye) {}

bool ShelfPerceptionRunner::poll() {
  if (robot_.grabFrame(eye_, frame_) != Status::ok) return false;
  if (frame_.index == last_index_ || frame_.image.empty()) return false;
  last_index_ = frame_.index;
  last_ = detector_.process(frame_);
  out_.write(last_);
  ++processed_;
  return true;
}

// --- the module ---------------------------------------------------------------------------------------

ShelfDetect::ShelfDetect(slate::Process& p, LatestValue<ShelfPercept>& percepts, const ShelfDetectModuleParams& params)
    : Module(p, "ShelfDetect"), percepts_(percepts), params_(params) {
  if (params_.period_ms <= 0) throw std::invalid_argument("ShelfDetectModuleParams.period_ms: must be > 0");
  if (!(params_.timeout > 0.0)) throw std::invalid_argument("ShelfDetectModuleParams.timeout: must be > 0");
  if (!(params_.smoothing > 0.0 && params_.smoothing <= 1.0))
    throw std::invalid_argument("ShelfDetectModuleParams.smoothing: must be in (0, 1]");
  output_ = &p.wire<ShelfState>("ShelfDetect.Shelf");
  writer_ = writes(*output_);
  addThread("detect", params_.period_ms, [this] { update(); });
}

void ShelfDetect::update() noexcept {
  const double t = now();
  while (percepts_.read(percept_)) {
    ++state_.frames;
    if (!percept_.ok()) continue;
    const bool fresh = !state_.edge_mid.ok();
    const double w = fresh ? 1.0 : params_.smoothing;
    state_.edge_mid.value = fresh ? percept_.edge_mid_W : (1.0 - w) * state_.edge_mid.value + w * percept_.edge_mid_W;
    for (std::size_t k = 0; k < 2; ++k) {
      state_.fiducial_W[k] =
          fresh ? percept_.fiducial_W[k] : (1.0 - w) * state_.fiducial_W[k] + w * percept_.fiducial_W[k];
    }
    state_.edge_dir_W = (state_.fiducial_W[1] - state_.fiducial_W[0]).normalized();
    state_.pixel = percept_.pixel;
    state_.edge_mid.status = Status::ok;
    state_.edge_mid.stamp = t;
    state_.last_seen = t;
  }
  if (state_.edge_mid.ok() && t - state_.last_seen > params_.timeout) state_.edge_mid.status = Status::stale;
  writer_.write(state_);
}

}  // namespace domo::skills

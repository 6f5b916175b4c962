#include "domo/attention/block_tracker.hpp"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace domo::attention {

void BlockTrackerParams::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("BlockTrackerParams: " + what); };
  if (block_size < 1 || block_size > BlockTracker::kMaxBlock) bad("block_size must be 1 to 16");
  if (search_radius < 0 || search_radius > 32) bad("search_radius must be 0 to 32");
  if (!(confidence_threshold >= 0.0 && confidence_threshold <= 1.0)) bad("confidence_threshold must be in [0, 1]");
  if (lost_after_frames < 0) bad("lost_after_frames must be >= 0");
}

BlockTracker::BlockTracker(const BlockTrackerParams& params) : params_(params) { params_.validate(); }

void BlockTracker::copyBlock(const cv::Mat& image, int x0, int y0, std::uint8_t* block) const {
  const int n = params_.block_size;
  for (int j = 0; j < n; ++j) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y0 + j) + x0;
    for (int i = 0; i < n; ++i) block[j * n + i] = row[i];
  }
}

int BlockTracker::sad(const cv::Mat& image, int x0, int y0, const std::uint8_t* block) const {
  const int n = params_.block_size;
  int s = 0;
  for (int j = 0; j < n; ++j) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y0 + j) + x0;
    for (int i = 0; i < n; ++i) s += std::abs(int(row[i]) - int(block[j * n + i]));
  }
  return s;
}

bool BlockTracker::start(const cv::Mat& image, const Vec2& pixel, double stamp) {
  tracking_ = false;
  last_ = Stamped<TrackState>::fail(stamp, Status::no_estimate);
  if (image.empty() || image.type() != CV_8UC1 || !pixel.allFinite()) return false;
  const int n = params_.block_size;
  // The block's centre is at x0 + (n − 1) / 2.
  const int x0 = int(std::lround(pixel.x() - 0.5 * (n - 1)));
  const int y0 = int(std::lround(pixel.y() - 0.5 * (n - 1)));
  if (x0 < 0 || y0 < 0 || x0 + n > image.cols || y0 + n > image.rows) return false;
  x0_ = x0;
  y0_ = y0;
  width_ = image.cols;
  height_ = image.rows;
  copyBlock(image, x0, y0, initial_.data());
  current_ = initial_;
  tracking_ = true;
  TrackState s;
  s.pixel = Vec2(x0 + 0.5 * (n - 1), y0 + 0.5 * (n - 1));
  s.confidence = 1.0;
  last_ = Stamped<TrackState>::make(stamp, s);
  return true;
}

Stamped<TrackState> BlockTracker::update(const cv::Mat& image, double stamp) {
  if (image.empty() || image.type() != CV_8UC1 || (tracking_ && (image.cols != width_ || image.rows != height_))) {
    return Stamped<TrackState>{stamp, Status::invalid_input, last_.value};
  }
  if (!tracking_) return Stamped<TrackState>{stamp, Status::no_estimate, last_.value};
  const int n = params_.block_size, R = params_.search_radius;
  // Block matching over the window, clipped to the image; ties go to the smaller displacement.
  int best = INT_MAX, bx = x0_, by = y0_, bd = INT_MAX;
  for (int dy = -R; dy <= R; ++dy) {
    const int y = y0_ + dy;
    if (y < 0 || y + n > image.rows) continue;
    for (int dx = -R; dx <= R; ++dx) {
      const int x = x0_ + dx;
      if (x < 0 || x + n > image.cols) continue;
      const int s = sad(image, x, y, current_.data());
      const int d = dx * dx + dy * dy;
      if (s < best || (s == best && d < bd)) {
        best = s;
        bd = d;
        bx = x;
        by = y;
      }
    }
  }
  x0_ = bx;
  y0_ = by;
  copyBlock(image, bx, by, current_.data());
  // §8.1.2: confidence from the pixel sum difference with the initialisation block.
  TrackState s;
  s.pixel = Vec2(bx + 0.5 * (n - 1), by + 0.5 * (n - 1));
  s.confidence = 1.0 - double(sad(image, bx, by, initial_.data())) / (255.0 * n * n);
  s.low_confidence_frames = s.confidence < params_.confidence_threshold ? last_.value.low_confidence_frames + 1 : 0;
  if (s.low_confidence_frames > params_.lost_after_frames) {
    tracking_ = false;
    last_ = Stamped<TrackState>{stamp, Status::no_estimate, s};
    return last_;
  }
  last_ = Stamped<TrackState>::make(stamp, s);
  return last_;
}

}  // namespace domo::attention

#pragma once
// The block-matching tracker of PersonDetect (thesis §8.1.2): a 4×4 pixel block taken around a
// detection is tracked between consecutive images by block matching over a small window. Its
// confidence is the pixel sum difference between the current block and the initialisation block,
// and the track is lost once the confidence has stayed below a threshold for more than 60 frames.
//
// The thesis's "6×6 pixel window" is taken as displacements of up to ±3 px (a 7×7 set of block
// positions, so that the search is symmetric). The sum of absolute differences against the block
// seen in the previous frame decides the match (so slow appearance changes are followed); the
// confidence compares with the initialisation block, c = 1 − SAD_init / (255 · block pixels), in
// [0, 1] with 1 for an identical block. update() never allocates.
#include <array>
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::attention {

struct BlockTrackerParams {
  int block_size = 4;                  // side of the tracked block, pixels (§8.1.2)
  int search_radius = 3;               // largest displacement searched per frame, pixels (6×6 window)
  double confidence_threshold = 0.85;  // frames below this confidence count towards losing the track
  int lost_after_frames = 60;          // lost after more than this many low-confidence frames (§8.1.2)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct TrackState {
  Vec2 pixel = Vec2::Zero();      // centre of the tracked block, pixels
  double confidence = 0.0;        // 1 − SAD(current, initial) / (255 · pixels), in [0, 1]
  int low_confidence_frames = 0;  // consecutive frames below the threshold
};

class BlockTracker {
 public:
  static constexpr int kMaxBlock = 16;  // largest block_size supported

  explicit BlockTracker(const BlockTrackerParams& params = {});

  const BlockTrackerParams& params() const noexcept { return params_; }

  /// Starts a track at `pixel` (the block's centre) in a CV_8UC1 image. Returns false (and keeps
  /// no track) if the image is empty, of another type, or the block does not fit inside it.
  bool start(const cv::Mat& image, const Vec2& pixel, double stamp);

  /// Tracks the block into the next image. Status ok while tracking; no_estimate once lost (or
  /// before start()); invalid_input for an empty image, another pixel type or a size change (the
  /// track is kept). The block never leaves the image: the search is clipped to it.
  Stamped<TrackState> update(const cv::Mat& image, double stamp);

  bool tracking() const noexcept { return tracking_; }
  /// Drops the track.
  void stop() noexcept { tracking_ = false; }
  const Stamped<TrackState>& last() const noexcept { return last_; }

 private:
  int sad(const cv::Mat& image, int x0, int y0, const std::uint8_t* block) const;
  void copyBlock(const cv::Mat& image, int x0, int y0, std::uint8_t* block) const;

  BlockTrackerParams params_;
  std::array<std::uint8_t, kMaxBlock * kMaxBlock> initial_{}, current_{};
  int x0_ = 0, y0_ = 0;  // top-left corner of the block
  int width_ = 0, height_ = 0;
  bool tracking_ = false;
  Stamped<TrackState> last_;
};

}  // namespace domo::attention

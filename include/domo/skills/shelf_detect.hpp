#pragma once
// ShelfDetect (thesis §7.4, Appendix A 25: "Detects a shelf edge using fiducials"): "ShelfDetect uses
// an HSV color filter and blob detector to detect two green stickers marking the edge of a shelf."
//
//   ShelfDetector        the image processing (OpenCV, in the .cpp): HSV threshold, connected
//                        components, the two largest blobs' centres; with the camera pose at capture
//                        and the pinhole model (§4.1.1) the two stickers and the edge in {W}. Run
//                        outside the Slate tick (it allocates), like PersonDetector.
//   ShelfPerceptionRunner takes the newest eye frame, runs the detector, publishes a ShelfPercept
//                        into a LatestValue (lock-free hand-off into the tick).
//   ShelfDetect          (Slate module) reads the newest percept in the tick and writes
//                        "ShelfDetect.Shelf" (ShelfState): the edge while it is seen, stale after
//                        a timeout. Never allocates.
//
// Depth (ours: the thesis says only "the depth of the shelf edge is unknown" — SurfaceTest resolves it
// with the arm): the two rays are intersected with the assumption that the edge is level (both
// stickers at one height) and that the stickers are `fiducial_spacing` apart; when the rays are too
// close to horizontal for the level assumption the two stickers are put at the same range.
#include <array>
#include <cstdint>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct ShelfDetectorParams {
  int hue_min = 45;                   // OpenCV hue (0-179) lower bound of the sticker green (ours)
  int hue_max = 80;                   // upper bound (ours)
  int saturation_min = 120;           // 0-255: saturated colour only (ours)
  int value_min = 60;                 // 0-255: not dark (ours)
  double min_area_fraction = 1.5e-4;  // a blob must cover this fraction of the image (≈ 3 px at 160×120; ours)
  double max_area_fraction = 0.05;    // ... and at most this (a large green thing is not a sticker; ours)
  double fiducial_spacing = 0.30;     // m between the two sticker centres along the edge (the simulated shelf's)
  double min_ray_drop = 0.05;         // rays must point down at least this (unit z in {W}) for the level-edge depth
  double min_range = 0.15;            // m: estimates nearer than this to the camera are rejected
  double max_range = 3.0;             // m: ... and farther than this

  void validate() const;  ///< throws std::invalid_argument naming the field
};

/// The shelf edge seen in one image.
struct ShelfPercept {
  double stamp = 0.0;                   // capture time, s (robot clock)
  std::int64_t frame = -1;              // camera frame index
  Status status = Status::no_estimate;  // ok: two stickers and a world estimate; no_estimate: fewer than two
                                        // blobs; indeterminate: two blobs but no valid depth
  int blobs = 0;                        // green blobs found (≥ the minimum area)
  std::array<Vec2, 2> pixel{Vec2::Zero(), Vec2::Zero()};       // sticker centres, pixels (sorted by column)
  std::array<double, 2> area_px{};                             // their areas, pixels
  std::array<Vec3, 2> fiducial_W{Vec3::Zero(), Vec3::Zero()};  // the sticker centres in {W}, m
  Vec3 edge_mid_W = Vec3::Zero();                              // the edge midpoint in {W}
  Vec3 edge_dir_W = Vec3::UnitY();                             // unit direction from sticker 0 to sticker 1
  Iso3 T_W_C = Iso3::Identity();                               // the camera pose at capture
  bool ok() const noexcept { return status == Status::ok; }
};

/// Both stickers from their pixel rays: `ray_W` unit directions from the camera centre `origin_W`.
/// Returns ok, or indeterminate if neither the level nor the equal-range solution is valid.
Status shelfEdgeFromRays(const Vec3& origin_W, const std::array<Vec3, 2>& ray_W, const ShelfDetectorParams& params,
                         std::array<Vec3, 2>& fiducial_W) noexcept;

class ShelfDetector {
 public:
  /// Throws std::invalid_argument for bad params.
  explicit ShelfDetector(const ShelfDetectorParams& params = {});
  ~ShelfDetector();
  ShelfDetector(const ShelfDetector&) = delete;
  ShelfDetector& operator=(const ShelfDetector&) = delete;

  /// Processes one BGR frame (allocates its buffers the first time). An empty or non-BGR image
  /// gives invalid_input.
  ShelfPercept process(const robot::CameraFrame& frame);
  const ShelfDetectorParams& params() const noexcept { return params_; }

 private:
  struct Buffers;
  ShelfDetectorParams params_;
  Buffers* buffers_ = nullptr;
};

/// Grabs the newest frame of one eye, runs ShelfDetector and publishes the percept (outside the tick).
class ShelfPerceptionRunner {
 public:
  ShelfPerceptionRunner(robot::Robot& robot, ShelfDetector& detector, LatestValue<ShelfPercept>& out,
                        robot::Eye eye = robot::Eye::right);
  /// True if a new frame was processed.
  bool poll();
  const robot::CameraFrame& frame() const noexcept { return frame_; }
  const ShelfPercept& last() const noexcept { return last_; }
  std::int64_t processed() const noexcept { return processed_; }

 private:
  robot::Robot& robot_;
  ShelfDetector& detector_;
  LatestValue<ShelfPercept>& out_;
  robot::Eye eye_;
  robot::CameraFrame frame_;
  ShelfPercept last_;
  std::int64_t last_index_ = -1;
  std::int64_t processed_ = 0;
};

/// ShelfDetect's output wire.
struct ShelfState {
  Stamped<Vec3> edge_mid;           // ok while the shelf is seen (within the timeout)
  Vec3 edge_dir_W = Vec3::UnitY();  // along the edge
  std::array<Vec3, 2> fiducial_W{Vec3::Zero(), Vec3::Zero()};
  std::array<Vec2, 2> pixel{Vec2::Zero(), Vec2::Zero()};  // in the last image
  double last_seen = -1.0;                                // process time of the last sighting, s (−1: never)
  std::int64_t frames = 0;                                // percepts taken so far
  bool present() const noexcept { return edge_mid.ok(); }
};

struct ShelfDetectModuleParams {
  int period_ms = 10;      // ms
  double timeout = 0.5;    // s: the shelf is forgotten this long after the last sighting (ours)
  double smoothing = 0.5;  // weight of a new sighting in the low-pass filter of the edge, (0, 1] (ours)
};

class ShelfDetect final : public slate::Module {
 public:
  ShelfDetect(slate::Process& p, LatestValue<ShelfPercept>& percepts, const ShelfDetectModuleParams& params = {});
  slate::Wire<ShelfState>& output() noexcept { return *output_; }

 private:
  void update() noexcept;

  LatestValue<ShelfPercept>& percepts_;
  ShelfDetectModuleParams params_;
  slate::Wire<ShelfState>* output_ = nullptr;
  slate::Writer<ShelfState> writer_;
  ShelfPercept percept_;
  ShelfState state_;
};

}  // namespace domo::skills

#pragma once
// The generalised tip on rendered frames (thesis §9.3, Fig. 9-10): InterestRegions (§6.2) over the
// motion model's weighted edges of each frame pair, "rapidly moving edges that are approximately
// tangent to a circle of some radius". Of each pair's top `top_regions` = 10 regions the
// `tip_regions` = 3 of highest response are detections d_i with their scale radius r_s, paired with
// c_i = T_C_H at the joint angles the first frame of the pair was captured at (the edges are that
// frame's). x̂_t comes from the same estimator as the point tip (Eq. 9.5) and its size from
// tip::estimateTipSize (2 r_s z_i / f over the probable detections).
//
// TipRegionCollector is the part of TipPerception that does this (TipPerceptionParams::generalised);
// it allocates (InterestRegions, Ceres) and runs outside the Slate tick.
#include <cstdint>
#include <optional>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/core/status.hpp"
#include "domo/robot/types.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/tip/tip_size.hpp"
#include "domo/vision/affine_motion.hpp"
#include "domo/vision/interest_regions.hpp"

namespace domo::skills {

struct GeneralisedTipOptions {
  bool enabled = false;                    // also estimate the generalised tip (§9.3); off: point tip only
  vision::InterestRegionParams regions{};  // §6.2; max_regions is overridden by selection.top_regions
  tip::GeneralisedTipParams selection{};   // top 3 of the top 10 (§9.3)
  tip::TipSizeParams size{};               // ε of the probable detections (§9.3)
  int detections = 600;                    // region detections that end a collection (ours: 3 per frame
                                           // pair, 6.7 s at 30 Hz; the thesis had "about 200 detections over
                                           // 5 seconds", §9.3.1), or the point tip's count, whichever first
  bool exclude_hand = true;                // p(x_t) ≈ 0 inside the palm and fingers (Eq. 9.5's body, from the
                                           // body model at the measured finger angles, hand_volume.hpp)
  double hand_margin = 0.02;               // m, the hand's volume grown by this (ours: with 5 mm, 5 of the
                                           // experiment's 10 bottle trials put x̂_t by the fingers, with
                                           // 20 mm 2; docs/tip.md)
  double min_edge_weight = 1.5;            // px: edges of lower motion weight do not vote (ours; the
                                           // motion model's salient threshold: background edges are
                                           // ~1 px from A and would otherwise outvote the tip)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One interest-region detection and where it came from (for reports and pictures).
struct TipRegionRecord {
  tip::InterestDetection detection;  // d_i, r_s, response, c_i
  std::int64_t frame = -1;           // index of the frame whose edges it was found on (the first of the pair)
  double stamp = 0.0;                // that frame's capture time, s
};

class TipRegionCollector {
 public:
  /// `model` (for the hand's volume, options.exclude_hand) must outlive this object.
  TipRegionCollector(const GeneralisedTipOptions& options, const tip::TipEstimatorParams& estimator,
                     const body::RobotModel& model, body::Side side);
  TipRegionCollector(const GeneralisedTipOptions&, const tip::TipEstimatorParams&, const body::RobotModel&&,
                     body::Side) = delete;

  /// Starts a new set of detections.
  void clear() noexcept;
  /// InterestRegions on the weighted edges of one frame pair's motion estimate (an image of `size`),
  /// keeping the selected tip regions with configuration T_C_H. Returns the number kept.
  int add(const vision::MotionEstimate& motion, cv::Size size, const Iso3& T_C_H, std::int64_t frame, double stamp);
  /// x̂_t from the collected detections (Eq. 9.5, started from x_q when given; the hand's volume at
  /// the joint angles q excluded) and its size (§9.3); with fewer than `min_detections`, no_estimate.
  void estimate(const vision::CameraIntrinsics& camera, const std::optional<Vec3>& x_q, int min_detections,
                const robot::JointVector& q, double stamp);

  const std::vector<TipRegionRecord>& records() const noexcept { return records_; }
  const Stamped<tip::TipEstimate>& lastEstimate() const noexcept { return last_; }
  /// The size of the last estimate's tip (no_estimate when x̂_t was not ok or no detection was probable).
  const Stamped<tip::TipSize>& lastSize() const noexcept { return size_; }
  const GeneralisedTipOptions& options() const noexcept { return options_; }

 private:
  GeneralisedTipOptions options_;
  tip::TipEstimatorParams estimator_params_;
  const body::RobotModel& model_;
  body::Side side_;
  vision::InterestRegions regions_;
  std::vector<vision::WeightedEdge> edges_;
  std::vector<tip::InterestDetection> frame_regions_;
  std::vector<TipRegionRecord> records_;
  std::vector<tip::InterestDetection> detections_;
  std::vector<tip::TipObservation> observations_;
  Stamped<tip::TipEstimate> last_{0.0, Status::no_estimate, {}};
  Stamped<tip::TipSize> size_{0.0, Status::no_estimate, {}};
};

}  // namespace domo::skills

#pragma once
// OpeningDetector: the container's opening in single eye images (thesis §10.3.1, ContainerPlace's
// Detect: "ContainerPlace detects the roughly circular opening using the InterestRegions module.
// However, the module is configured to ignore motion cues and to find interest regions in single
// images ... the prediction of TipPriors [is] used in selecting the most salient interest region as
// the opening. Regions far from the prediction or of an unlikely size are discounted."). Run outside
// the Slate tick on every new image of one eye:
//
//   1. InterestRegions (§6.2) on the Canny edges of the grey image (w_i = 1, no motion weights);
//   2. the prediction: the prior opening centre x_o and radius r_o ({W}) projected through the frame's
//      camera pose T_W_C (forward kinematics of the measured head joints the frame carries) give a
//      pixel and an image radius f r_o / z; regions whose radius is not within [min_scale, max_scale]
//      of it, or whose centre is farther than max_offset image radii from the pixel, are discounted;
//   3. of the rest, the region of highest response / (1 + (offset / image radius)²) is the opening;
//   4. its centre in {W}: the eye ray through the region's centre meets the horizontal plane of the
//      prior's height (ours: the rim height is known from the prior — the table's height plus the
//      container's, or ContainerPlace's lowering — so one eye suffices; no stereo).
//
// process() allocates (OpenCV): never in a tick. OpeningPerceptionRunner polls the robot's frames,
// takes the prior the skill last wrote (a LatestValue filled in its tick) and publishes sightings.
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/opening_percepts.hpp"
#include "domo/vision/interest_regions.hpp"

namespace domo::skills {

struct OpeningDetectorParams {
  robot::Eye eye = robot::Eye::right;
  double min_scale = 0.6;   // region radius / predicted radius (ours: the paper cup's opening measured 0.93-1.0)
  double max_scale = 1.5;   // (ours)
  double max_offset = 2.0;  // × the predicted image radius: how far the centre may be from the prior's pixel (ours)
  // ours: on the simulated table the paper cup's opening gave 0.12-0.18, the bare table's best regions
  // near a prior 0.07-0.09 (ContainerSim.*)
  double min_response = 0.1;
  vision::InterestRegionParams regions = defaultRegions();

  static vision::InterestRegionParams defaultRegions() noexcept {
    vision::InterestRegionParams r;
    r.max_regions = 40;  // ours: on a cluttered table the opening need not be among the top 10
    return r;
  }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class OpeningDetector {
 public:
  explicit OpeningDetector(const OpeningDetectorParams& params = {});

  /// The opening in one frame near `prior` (no_estimate without a valid prior, a frame or a candidate).
  const OpeningSighting& process(const robot::CameraFrame& frame, const OpeningPrior& prior);
  const OpeningSighting& last() const noexcept { return result_; }
  const std::vector<vision::InterestRegion>& regions() const noexcept { return regions_.last(); }
  const OpeningDetectorParams& params() const noexcept { return params_; }

 private:
  OpeningDetectorParams params_;
  vision::InterestRegions regions_;
  cv::Mat gray_;
  OpeningSighting result_;
};

/// Runs an OpeningDetector on each new frame of its eye (outside the tick) near the prior last written
/// to `priors`, and publishes its sightings (ok ones only) to `out`.
class OpeningPerceptionRunner {
 public:
  OpeningPerceptionRunner(robot::Robot& robot, OpeningDetector& detector, LatestValue<OpeningPrior>& priors,
                          LatestValue<OpeningSighting>& out);
  /// Processes a new frame if there is one and a prior; true if a frame was processed.
  bool poll();
  const robot::CameraFrame& frame() const noexcept { return frame_; }
  const OpeningPrior& prior() const noexcept { return prior_; }
  std::int64_t processed() const noexcept { return processed_; }
  std::int64_t published() const noexcept { return published_; }

 private:
  robot::Robot& robot_;
  OpeningDetector& detector_;
  LatestValue<OpeningPrior>& priors_;
  LatestValue<OpeningSighting>& out_;
  OpeningPrior prior_;
  robot::CameraFrame frame_;
  std::int64_t last_index_ = -1;
  std::int64_t processed_ = 0;
  std::int64_t published_ = 0;
};

}  // namespace domo::skills

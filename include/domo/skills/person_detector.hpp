#pragma once
// PersonDetector: the image processing of PersonDetect (thesis §8.1.2, Fig. 8-4), run outside the
// Slate tick on every new image of the right eye (docs/skills.md, "Perception outside the tick").
//
//  * Faces: the Viola-Jones detector on the 160 × 120 grey image; "whenever a face is detected, a
//    4 × 4 pixel block centered on the face is used to initialize a tracker", which follows it
//    between detections (attention::BlockTracker: 6 × 6 window, lost after 60 low-confidence
//    frames). The face's depth comes from the width of the detector's box and a nominal face width
//    (ours; the thesis does not say how r is obtained), so the face is a point x_W and x_S.
//  * "PersonDetect models the spatial distribution of the face detections within the SES"
//    (p(x_S|face), Eq. 6.5) and "will ignore a face detection if p(x_S|face) < 0.35". Ours: the
//    probability is taken relative to the distribution's peak over a (2k+1)² bin window (a bin is
//    only 1.8°), and the gate applies once the distribution holds min_face_weight of detections.
//  * The skin model learns from every accepted face (SkinModel).
//  * Hands: "an interest region K ... is labelled as a hand feature whenever the region is skin
//    colored, it is not a face, and a face is present in the SES": p(K|skin) > ε_s and
//    p(x_S|face) < ε_f, on the InterestRegions of the motion-weighted edges (§6.1-6.2, with the
//    ego-motion prediction from the camera poses at capture); regions overlapping the face box are
//    not hands either (ours). A hand is placed at the face's depth (ours; see findHands).
//  * Waving: hand detections accumulate in p(x_S|hand) (Eq. 6.5, Δw_hand = 0.1); with x_Sh =
//    argmax p(x_S|hand), waving is signalled while p(x_Sh|hand) > ε_h (ε_h = 0.1, Fig. 8-7). Ours:
//    the argmax and p(x_Sh|hand) over (2k+1)² bin windows, only interest regions of moving edges
//    (response above min_region_response), and only once the distribution holds min_hand_weight.
//  * A search target for PersonSeek is drawn from p(x_S|face) with every image (§8.1.3).
//
// process() allocates the first time (OpenCV buffers) and inside the cascade detector every time:
// it must not run in a Slate tick. Results go to a LatestValue<PersonPercept> that PersonDetect
// reads in the tick.
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

#include "domo/attention/block_tracker.hpp"
#include "domo/attention/sensory_egosphere.hpp"
#include "domo/attention/spatial_distribution.hpp"
#include "domo/core/random.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/skills/face_detector.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/skills/skin_model.hpp"
#include "domo/vision/affine_motion.hpp"
#include "domo/vision/interest_regions.hpp"

namespace domo::skills {

struct PersonDetectorParams {
  int width = 160;       // px: images are processed at 160 × 120 (§8.1.2)
  int height = 120;      // px
  int detect_every = 1;  // run the face detector on every n-th image (1: every image, 30 Hz)
  FaceDetectorParams face{};
  attention::BlockTrackerParams tracker{};  // 4×4 block, 6×6 window, 60 frames (§8.1.2)
  double face_width = 0.18;       // m: world width of the detector's box (ours: ≈ 1.05 × head width, docs/skills.md)
  double min_face_prior = 0.35;   // p(x_S|face) below this: the detection is ignored (§8.1.2)
  int prior_window = 3;           // bins each side of a location over which p(x_S|face) is evaluated (ours)
  double min_face_weight = 30.0;  // the prior gates detections once the distribution holds this weight (ours)
  attention::SpatialDistributionParams face_distribution{100, 0.0, 0.01, 1u << 16,
                                                         0.5};  // never forgets (learned over many sessions, §8.1.2)
  SkinModelParams skin{};
  vision::AffineMotionParams motion{};
  vision::InterestRegionParams regions{};
  int hand_candidates = 3;  // strongest interest regions examined per image (ours)
  // interest regions weaker than this are not moving features (ours: a still scene scores < 0.1)
  double min_region_response = 0.15;
  double min_skin = 0.25;             // ε_s: p(K|skin) above this is skin coloured (ours)
  double max_hand_face_prior = 0.35;  // ε_f: p(x_S|face) below this is not a face (ours)
  attention::SpatialDistributionParams hand_distribution{100, 0.1, 0.01, 1u << 16, 0.5};  // Δw_hand = 0.1 (§8.1.2)
  double waving_threshold = 0.1;                                                          // ε_h (Fig. 8-7)
  int waving_window = 1;  // bins each side of a bin summed for argmax and p(x_Sh|hand) (ours; 0: Eq. 6.5 per bin)
  // waving needs at least this much weight in p(x_S|hand) (ours: about 1/3 s of detections)
  double min_hand_weight = 10.0;
  // t_SW_org: the eye midpoint with the head straight ahead ({W}, from the body model)
  Vec3 ses_origin_W = Vec3(0.095, 0.0, 0.66);
  std::uint64_t seed = 1;  // for the search targets drawn from p(x_S|face)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class PersonDetector {
 public:
  /// Loads the cascade (throws std::runtime_error naming the file if it cannot).
  explicit PersonDetector(const PersonDetectorParams& params = {});
  ~PersonDetector();

  /// Processes one BGR camera frame (any size; resized to 160 × 120) and returns what it found.
  /// A frame without an image gives a percept with nothing present. Allocates: not for a Slate tick.
  const PersonPercept& process(const robot::CameraFrame& frame);

  const PersonPercept& last() const noexcept { return percept_; }
  const attention::SpatialDistribution& faceDistribution() const noexcept { return faces_; }
  const attention::SpatialDistribution& handDistribution() const noexcept { return hands_; }
  /// Replace the face distribution (e.g. one saved after earlier sessions, §8.1.2).
  void setFaceDistribution(attention::SpatialDistribution d) { faces_ = std::move(d); }
  const SkinModel& skinModel() const noexcept { return skin_; }
  const PersonDetectorParams& params() const noexcept { return params_; }
  /// p(x_S|face) relative to the peak over the prior window (1 while the distribution is empty).
  double facePrior(const attention::SesPoint& x_S) const noexcept;
  /// p(x_Sh|hand) over the waving window around the hand distribution's peak (0 when empty).
  double wavingProbability(attention::SesPoint* x_Sh) const noexcept;
  /// The grey 160 × 120 image of the last frame (for pictures).
  const cv::Mat& grey() const noexcept { return grey_; }
  std::int64_t detectorRuns() const noexcept { return detector_runs_; }

 private:
  bool faceFromPixel(const Vec2& pixel, double width_px, const robot::CameraFrame& frame, FaceObservation& out) const;
  void findHands(const robot::CameraFrame& frame);

  PersonDetectorParams params_;
  FaceDetector detector_;
  attention::BlockTracker tracker_;
  attention::EgoSphereFrame ses_;
  attention::SpatialDistribution faces_;
  attention::SpatialDistribution hands_;
  SkinModel skin_;
  vision::AffineMotionModel motion_;
  vision::InterestRegions regions_;
  Rng rng_;
  PersonPercept percept_;
  cv::Mat small_, grey_, prev_grey_;
  Iso3 prev_T_W_C_ = Iso3::Identity();
  bool have_prev_ = false;
  double tracked_width_ = 0.0;  // box width of the detection the tracker started from
  double hand_depth_ = 0.5;     // r of the latest hand detection, m
  std::int64_t images_ = 0;
  std::int64_t detector_runs_ = 0;
};

}  // namespace domo::skills

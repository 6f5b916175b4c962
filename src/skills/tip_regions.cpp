// The generalised tip on rendered frames (tip_regions.hpp, thesis §9.3).
#include "domo/skills/tip_regions.hpp"

#include <cmath>
#include <stdexcept>

#include "domo/skills/hand_volume.hpp"

namespace domo::skills {

void GeneralisedTipOptions::validate() const {
  regions.validate();
  if (selection.top_regions < 1)
    throw std::invalid_argument("GeneralisedTipOptions.selection.top_regions: must be >= 1");
  if (selection.tip_regions < 1 || selection.tip_regions > selection.top_regions)
    throw std::invalid_argument("GeneralisedTipOptions.selection.tip_regions: must be in [1, top_regions]");
  if (!(size.epsilon > 0.0)) throw std::invalid_argument("GeneralisedTipOptions.size.epsilon: must be > 0");
  if (detections < 2) throw std::invalid_argument("GeneralisedTipOptions.detections: must be >= 2");
  if (!(min_edge_weight >= 0.0)) throw std::invalid_argument("GeneralisedTipOptions.min_edge_weight: must be >= 0");
}

namespace {
vision::InterestRegionParams regionParams(const GeneralisedTipOptions& o) {
  vision::InterestRegionParams p = o.regions;
  p.max_regions = o.selection.top_regions;  // "the top 10 bins ... that have the highest response" (§9.3)
  return p;
}
}  // namespace

TipRegionCollector::TipRegionCollector(const GeneralisedTipOptions& options, const tip::TipEstimatorParams& estimator,
                                       const body::RobotModel& model, body::Side side)
    : options_(options),
      estimator_params_(estimator),
      model_(model),
      side_(side),
      regions_((options.validate(), regionParams(options))) {
  estimator_params_.validate();
}

void TipRegionCollector::clear() noexcept { records_.clear(); }

int TipRegionCollector::add(const vision::MotionEstimate& motion, cv::Size size, const Iso3& T_C_H, std::int64_t frame,
                            double stamp) {
  if (motion.status != Status::ok || size.width <= 0 || size.height <= 0) return 0;
  // §9.3: "rapidly moving edges": the motion weights w_i (Mahalanobis distance from the background
  // motion A, §6.1.1 step 6) of the edges that stand out from the background.
  edges_.clear();
  for (const vision::WeightedEdge& e : motion.edges)
    if (e.weight > options_.min_edge_weight) edges_.push_back(e);
  if (edges_.empty()) return 0;
  const std::vector<vision::InterestRegion>& found = regions_.detect(edges_, size);  // §6.2, Eq. 6.4
  frame_regions_.clear();
  for (const vision::InterestRegion& r : found) {
    tip::InterestDetection d;
    d.pixel = r.centre;
    d.radius = r.radius;
    d.response = r.response;
    d.scale = r.scale;
    d.T_C_H = T_C_H;
    frame_regions_.push_back(d);
  }
  // "Of these 10 interest regions, we select the top three regions with the highest response" (§9.3).
  const std::vector<tip::InterestDetection> kept = tip::selectTipRegions(frame_regions_, options_.selection);
  for (const tip::InterestDetection& d : kept) records_.push_back(TipRegionRecord{d, frame, stamp});
  return static_cast<int>(kept.size());
}

void TipRegionCollector::estimate(const vision::CameraIntrinsics& camera, const std::optional<Vec3>& x_q,
                                  int min_detections, const robot::JointVector& q, double stamp) {
  detections_.clear();
  for (const TipRegionRecord& r : records_) detections_.push_back(r.detection);
  observations_ = tip::toTipObservations(detections_);
  size_ = Stamped<tip::TipSize>{stamp, Status::no_estimate, {}};
  if (static_cast<int>(observations_.size()) < min_detections) {
    last_ = Stamped<tip::TipEstimate>{stamp, Status::no_estimate, {}};
    last_.value.detections = static_cast<int>(observations_.size());
    return;
  }
  tip::TipEstimatorParams ep = estimator_params_;
  if (options_.exclude_hand) {  // Eq. 9.5's prior: not inside the hand (the fingers as they hold the object)
    const std::vector<tip::BodyCapsule> hand = handVolume(model_, side_, q, options_.hand_margin);
    ep.prior.body.insert(ep.prior.body.end(), hand.begin(), hand.end());
  }
  tip::TipEstimator estimator(camera, ep);
  last_ = estimator.estimate(observations_, x_q, stamp);  // Eq. 9.5, "x̂_t is computed as before" (§9.3)
  if (!last_.ok()) return;
  tip::TipSizeParams sp = options_.size;
  sp.likelihood = estimator_params_.likelihood;                                   // the same Eq. 9.1 as the estimate
  size_ = tip::estimateTipSize(camera, last_.value.x_H, detections_, sp, stamp);  // §9.3: 2 r_s z_i / f
}

}  // namespace domo::skills

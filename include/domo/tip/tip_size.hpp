#pragma once
// The generalised tip and its size, thesis §9.3. InterestRegions (vision layer, §6.2) reports, per
// pair of images, the interest regions of highest response: a location, a scale s and its scale
// radius r_s. The generalised tip uses the top three of the top ten regions as tip detections for
// the estimator of Eq. 9.5; the tip size is 2 r_s z_i / f averaged over the probable detections,
// p(d_i | x̂_t, c_i) > ε, with z_i the depth of x̂_t in the camera for configuration c_i.
//
// These functions take a plain detection struct so that any InterestRegions implementation plugs in
// by filling it.
#include <algorithm>
#include <cmath>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/tip/tip_likelihood.hpp"

namespace domo::tip {

/// One interest region of a frame pair (§6.2) and the configuration it was seen in.
struct InterestDetection {
  Vec2 pixel = Vec2::Zero();      // d_i: centre of the region, pixels from the upper-left corner
  double radius = 0.0;            // r_s: scale radius of the region, px
  double response = 0.0;          // detector response (higher is more salient)
  int scale = 0;                  // s: scale index of the region
  Iso3 T_C_H = Iso3::Identity();  // c_i: pose of {H} in {C} when the images were taken
};

struct GeneralisedTipParams {
  int top_regions = 10;  // regions of highest response InterestRegions keeps per frame pair (§9.3)
  int tip_regions = 3;   // of those, the highest-response regions used as tip detections (§9.3)
};

/// §9.3: of one frame pair's regions, the `tip_regions` of highest response among the
/// `top_regions` of highest response, highest first. Non-finite regions are skipped.
inline std::vector<InterestDetection> selectTipRegions(std::vector<InterestDetection> regions,
                                                       const GeneralisedTipParams& p = {}) {
  regions.erase(std::remove_if(regions.begin(), regions.end(),
                               [](const InterestDetection& d) {
                                 return !d.pixel.allFinite() || !std::isfinite(d.radius) ||
                                        !std::isfinite(d.response) || !d.T_C_H.matrix().allFinite();
                               }),
                regions.end());
  std::stable_sort(regions.begin(), regions.end(),
                   [](const InterestDetection& a, const InterestDetection& b) { return a.response > b.response; });
  const int keep = std::max(0, std::min({p.tip_regions, p.top_regions, static_cast<int>(regions.size())}));
  regions.resize(static_cast<std::size_t>(keep));
  return regions;
}

/// The detections as tip observations for TipEstimator.
inline std::vector<TipObservation> toTipObservations(const std::vector<InterestDetection>& regions) {
  std::vector<TipObservation> out;
  out.reserve(regions.size());
  for (const InterestDetection& r : regions) out.push_back({r.pixel, r.T_C_H});
  return out;
}

struct TipSizeParams {
  TipLikelihoodParams likelihood;  // Eq. 9.1
  double epsilon = 4.0e-5;         // px⁻², ε: detections with p(d | x̂_t, c) > ε are probable (ours;
                                   // ≈ Eq. 9.1 at 3 σ_t from the prediction)
};

/// The tip size and how many detections it rests on.
struct TipSize {
  double diameter = 0.0;  // m, mean of 2 r_s z_i / f over the probable detections
  double stddev = 0.0;    // m, spread of the per-detection sizes
  int probable = 0;       // detections with p(d_i | x̂_t, c_i) > ε
};

/// §9.3 tip size. no_estimate when no detection is probable; invalid_input when x̂_t is not finite.
inline Stamped<TipSize> estimateTipSize(const vision::CameraIntrinsics& camera, const Vec3& x_hat,
                                        const std::vector<InterestDetection>& detections, const TipSizeParams& p = {},
                                        double stamp = 0.0) {
  if (!x_hat.allFinite()) return Stamped<TipSize>{stamp, Status::invalid_input, {}};
  const TipLikelihood lik(camera, p.likelihood);
  double sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (const InterestDetection& d : detections) {
    if (!d.pixel.allFinite() || !std::isfinite(d.radius) || !(d.radius >= 0.0) || !d.T_C_H.matrix().allFinite())
      continue;
    const double z = (d.T_C_H * x_hat).z();
    if (!(z > 0.0)) continue;
    if (!(lik.likelihood(d.pixel, x_hat, d.T_C_H) > p.epsilon)) continue;
    const double size = 2.0 * d.radius * z / camera.f;  // §9.3: 2 r_s z_i / f
    sum += size;
    sum2 += size * size;
    ++count;
  }
  if (count == 0) return Stamped<TipSize>{stamp, Status::no_estimate, {}};
  TipSize s;
  s.probable = count;
  s.diameter = sum / count;
  s.stddev = std::sqrt(std::max(0.0, sum2 / count - s.diameter * s.diameter));
  return Stamped<TipSize>::make(stamp, s);
}

}  // namespace domo::tip

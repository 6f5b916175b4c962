#pragma once
// Shared synthetic data for the tip tests (seeded; see domo/tip/synthetic_wrist.hpp).
#include <vector>

#include "domo/tip/synthetic_wrist.hpp"

namespace domo::tip::test {

/// n motion-style detections of `tip` from the §9.1.4 wrist protocol.
inline std::vector<TipObservation> wristDetections(const synthetic::WristRig& rig, const Vec3& tip, int n,
                                                   std::uint64_t seed, double outliers = 0.5, double sigma = 5.0) {
  Rng rng(seed);
  const auto samples = rig.ramp(n, rng);
  std::vector<TipObservation> obs;
  obs.reserve(samples.size());
  for (const auto& s : samples) obs.push_back(synthetic::detectTip(rig, s, tip, {sigma, outliers}, rng));
  return obs;
}

}  // namespace domo::tip::test

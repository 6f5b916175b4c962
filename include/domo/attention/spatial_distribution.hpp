#pragma once
// The spatial distribution of a feature in the Sensory EgoSphere (thesis §6.3.2, Eq. 6.5, Fig. 6-6,
// Fig. 8-6): p(x_S | f) estimated by a 100×100 histogram over [θ, φ] ∈ [-π/2, π/2]², bins of π/100
// rad (about a 30×30 pixel block of the image). Each detection starts with weight 1.0 and loses
// Δw_f per second; it is removed once its weight falls below 0.01. The distribution is saved to
// disk when the robot stops and loaded when it starts, so it accumulates over many sessions.
// Built on domo::DecayingHistogram<2> (exact linear decay, no allocation when adding).
#include <cstddef>
#include <optional>
#include <string>

#include "domo/attention/ses_point.hpp"
#include "domo/core/decaying_histogram.hpp"
#include "domo/core/random.hpp"

namespace domo::attention {

struct SpatialDistributionParams {
  int bins = 100;                   // bins along θ and along φ (§6.3.2)
  double decay_per_second = 0.1;    // Δw_f, weight lost per second (Δw_hand = 0.1, §8.1.2); 0 = no decay
  double min_weight = 0.01;         // detections below this weight are removed (§6.3.2)
  std::size_t capacity = 1u << 16;  // live detections kept (the oldest-expiring is dropped when full)
  double radius = 0.5;              // r reported by argmax() and sample(), m (the SES sphere, §6.3)
};

class SpatialDistribution {
 public:
  using Histogram = DecayingHistogram<2>;

  explicit SpatialDistribution(const SpatialDistributionParams& params = {});

  /// Adds a detection at x_S at time t (s), with initial weight w0 (1.0 in §6.3.2). Returns false if
  /// x_S is outside the hemisphere or not finite, or w0 is not positive.
  bool add(const SesPoint& x_S, double t, double w0 = 1.0) noexcept;
  /// Moves the clock to t, removing detections whose weight fell below min_weight.
  void advance(double t) noexcept { hist_.advance(t); }

  /// p(x_S | f) of Eq. 6.5: the weight of x_S's bin over the total weight (0 when empty or outside).
  double probability(const SesPoint& x_S) const noexcept;
  /// The weight of x_S's bin relative to the heaviest bin, in [0, 1] (0 when empty or outside).
  double relativeToPeak(const SesPoint& x_S) const noexcept;
  /// The centre of the heaviest bin (argmax p(x_S | f)), nullopt when empty.
  std::optional<SesPoint> argmax() const noexcept;
  /// A location drawn from the distribution (e.g. a place to look for a face), nullopt when empty.
  std::optional<SesPoint> sample(Rng& rng) const;
  double totalWeight() const noexcept { return hist_.totalWeight(); }
  std::size_t detections() const noexcept { return hist_.detections(); }

  void save(const std::string& path) const { hist_.save(path); }
  /// Loads a distribution written by save(); throws std::runtime_error naming the file and the
  /// problem, including a histogram that is not a 2-D hemisphere histogram.
  static SpatialDistribution load(const std::string& path, double radius = 0.5);

  const Histogram& histogram() const noexcept { return hist_; }
  const SpatialDistributionParams& params() const noexcept { return params_; }

 private:
  SpatialDistribution(const SpatialDistributionParams& params, Histogram h);
  static Histogram::Params histogramParams(const SpatialDistributionParams& p);

  SpatialDistributionParams params_;
  Histogram hist_;
};

}  // namespace domo::attention

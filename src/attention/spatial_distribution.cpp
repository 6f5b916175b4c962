#include "domo/attention/spatial_distribution.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace domo::attention {

SpatialDistribution::Histogram::Params SpatialDistribution::histogramParams(const SpatialDistributionParams& p) {
  if (p.bins < 1) throw std::invalid_argument("SpatialDistributionParams: bins must be >= 1");
  if (!(p.radius > 0.0)) throw std::invalid_argument("SpatialDistributionParams: radius must be > 0");
  Histogram::Params h;
  h.axes = {Histogram::Axis{-M_PI / 2, M_PI / 2, p.bins}, Histogram::Axis{-M_PI / 2, M_PI / 2, p.bins}};
  h.decay_per_second = p.decay_per_second;
  h.min_weight = p.min_weight;
  h.capacity = p.capacity;
  return h;
}

SpatialDistribution::SpatialDistribution(const SpatialDistributionParams& params)
    : params_(params), hist_(histogramParams(params)) {}

SpatialDistribution::SpatialDistribution(const SpatialDistributionParams& params, Histogram h)
    : params_(params), hist_(std::move(h)) {}

bool SpatialDistribution::add(const SesPoint& x_S, double t, double w0) noexcept {
  if (!x_S.finite()) return false;
  return hist_.add(Eigen::Vector2d(x_S.theta, x_S.phi), t, w0);
}

double SpatialDistribution::probability(const SesPoint& x_S) const noexcept {
  if (!x_S.finite()) return 0.0;
  return hist_.probability(Eigen::Vector2d(x_S.theta, x_S.phi));
}

double SpatialDistribution::relativeToPeak(const SesPoint& x_S) const noexcept {
  const auto peak = hist_.argmax();
  const auto idx = x_S.finite() ? hist_.binOf(Eigen::Vector2d(x_S.theta, x_S.phi)) : std::nullopt;
  if (!peak || !idx) return 0.0;
  const double wmax = hist_.binWeight(*peak);
  return wmax > 0.0 ? hist_.binWeight(*idx) / wmax : 0.0;
}

std::optional<SesPoint> SpatialDistribution::argmax() const noexcept {
  const auto peak = hist_.argmax();
  if (!peak) return std::nullopt;
  const Eigen::Vector2d c = hist_.binCentre(*peak);
  return SesPoint{c.x(), c.y(), params_.radius};
}

std::optional<SesPoint> SpatialDistribution::sample(Rng& rng) const {
  const auto x = hist_.sample(rng);
  if (!x) return std::nullopt;
  return SesPoint{x->x(), x->y(), params_.radius};
}

SpatialDistribution SpatialDistribution::load(const std::string& path, double radius) {
  Histogram h = Histogram::load(path);
  const auto& a = h.params().axes;
  for (int d = 0; d < 2; ++d) {
    if (std::abs(a[std::size_t(d)].min + M_PI / 2) > 1e-9 || std::abs(a[std::size_t(d)].max - M_PI / 2) > 1e-9) {
      throw std::runtime_error("SpatialDistribution::load(" + path + "): axis " + std::to_string(d) +
                               " does not span [-pi/2, pi/2]");
    }
  }
  if (a[0].bins != a[1].bins) {
    throw std::runtime_error("SpatialDistribution::load(" + path + "): theta and phi have different bin counts");
  }
  SpatialDistributionParams p;
  p.bins = a[0].bins;
  p.decay_per_second = h.params().decay_per_second;
  p.min_weight = h.params().min_weight;
  p.capacity = h.params().capacity;
  p.radius = radius;
  if (!(radius > 0.0)) throw std::invalid_argument("SpatialDistribution::load: radius must be > 0");
  return SpatialDistribution(p, std::move(h));
}

}  // namespace domo::attention

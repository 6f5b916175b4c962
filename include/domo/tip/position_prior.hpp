#pragma once
// The prior p(x_t) of Eq. 9.5 (thesis §9.1.3): uniform, except approximately zero inside the
// robot's body or farther than 0.5 m from the centre of the hand. "Approximately zero" is a steep
// Gaussian fall-off of width `softness` at the boundary of the support, so that gradient-based and
// simplex optimisers both see a continuous objective.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "domo/core/types.hpp"

namespace domo::tip {

/// A part of the robot's body fixed in {H} (the palm, the fingers): the points within `radius` of
/// the segment a–b.
struct BodyCapsule {
  Vec3 a = Vec3::Zero();  // m, one end of the axis, in {H}
  Vec3 b = Vec3::Zero();  // m, other end of the axis, in {H}
  double radius = 0.0;    // m
};

struct PositionPriorParams {
  double max_distance = 0.5;      // m, p(x_t) ≈ 0 farther than this from the hand's centre (§9.1.3)
  double softness = 1e-4;         // m, width of the fall-off: log p = −½ (depth / softness)² outside
  std::vector<BodyCapsule> body;  // the robot's body in {H}; empty by default — the caller adds the
                                  // hand's own volume from its body model

  void validate() const {
    if (!(max_distance > 0.0) || !std::isfinite(max_distance))
      throw std::invalid_argument("PositionPriorParams: max_distance must be > 0");
    if (!(softness > 0.0) || !std::isfinite(softness))
      throw std::invalid_argument("PositionPriorParams: softness must be > 0");
    for (std::size_t i = 0; i < body.size(); ++i) {
      const BodyCapsule& c = body[i];
      if (!c.a.allFinite() || !c.b.allFinite() || !(c.radius >= 0.0) || !std::isfinite(c.radius)) {
        throw std::invalid_argument("PositionPriorParams: body capsule " + std::to_string(i) +
                                    " is not finite or has radius < 0");
      }
    }
  }
};

/// x minus its closest point on the segment a–b.
inline Vec3 offsetFromSegment(const Vec3& x, const Vec3& a, const Vec3& b) noexcept {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return x - (a + s * ab);
}

/// Distance from x to the segment a–b.
inline double distanceToSegment(const Vec3& x, const Vec3& a, const Vec3& b) noexcept {
  return offsetFromSegment(x, a, b).norm();
}

/// How far x lies outside the support of p(x_t), summed in quadrature over the violated
/// constraints (beyond max_distance, inside each capsule); 0 inside the support.
inline double supportViolation(const PositionPriorParams& p, const Vec3& x) noexcept {
  double v2 = 0.0;
  const double far = x.norm() - p.max_distance;
  if (far > 0.0) v2 += far * far;
  for (const BodyCapsule& c : p.body) {
    const double depth = c.radius - distanceToSegment(x, c.a, c.b);
    if (depth > 0.0) v2 += depth * depth;
  }
  return std::sqrt(v2);
}

/// log p(x_t) of Eq. 9.5 up to its normalising constant: 0 in the support, −½ (violation/softness)²
/// outside it.
inline double logPositionPrior(const PositionPriorParams& p, const Vec3& x) noexcept {
  // Eq. 9.5 (§9.1.3)
  // The prior p(x_t): uniform in the support, approximately zero outside it.
  const double v = supportViolation(p, x) / p.softness;
  return -0.5 * v * v;
}

}  // namespace domo::tip

#pragma once
// Detection rays in the hand frame {H} and their closest points: the ray-pair triangulation of
// thesis §9.4.1 (Fig. 9-12) and the closest point on a tracked ray of §9.2.2 (Fig. 9-8, right).
#include <cmath>
#include <optional>

#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip {

/// The half-line x_α = s + α u, α > 0.
struct Ray {
  Vec3 origin = Vec3::Zero();      // s: start point (the camera focal point)
  Vec3 direction = Vec3::UnitZ();  // u = p − s: direction (unit from handRay; closestPointsBetweenRays
                                   // accepts any length, closestPointOnRay needs a unit vector)
};

/// The ray in {H} through the focal point and the pixel of a detection, given T_C_H (§9.4.1).
inline Ray handRay(const vision::PinholeCamera& camera, const Vec2& pixel, const Iso3& T_C_H) noexcept {
  const Mat3 R_H_C = T_C_H.linear().transpose();
  Ray r;
  r.origin = -(R_H_C * T_C_H.translation());
  r.direction = R_H_C * camera.ray(pixel);
  return r;
}

/// The closest points of two rays (§9.4.1).
struct RayPairClosest {
  double alpha1 = 0.0;           // α of ray 1's closest point x_α1 (m for a unit direction)
  double alpha2 = 0.0;           // α of ray 2's closest point x_α2
  Vec3 midpoint = Vec3::Zero();  // x_m = (x_α1 + x_α2) / 2
  double distance = 0.0;         // ‖x_α1 − x_α2‖, m
};

/// Solves [p1 − s1, s2 − p2] [α1; α2] = s2 − s1 in the least-squares sense (§9.4.1). nullopt when
/// the rays are (nearly) parallel or a closest point lies behind its start point (α ≤ 0), i.e. it is
/// not a valid point on the ray.
inline std::optional<RayPairClosest> closestPointsBetweenRays(const Ray& r1, const Ray& r2,
                                                              double min_sin_angle = 1e-6) noexcept {
  const Vec3& u1 = r1.direction;
  const Vec3& u2 = r2.direction;
  const Vec3 b = r2.origin - r1.origin;
  // Normal equations of A α = b with A = [u1, −u2].
  const double a11 = u1.squaredNorm(), a22 = u2.squaredNorm(), a12 = -u1.dot(u2);
  const double det = a11 * a22 - a12 * a12;
  if (!(det > min_sin_angle * min_sin_angle * a11 * a22)) return std::nullopt;
  const double g1 = u1.dot(b), g2 = -u2.dot(b);
  RayPairClosest c;
  c.alpha1 = (a22 * g1 - a12 * g2) / det;
  c.alpha2 = (a11 * g2 - a12 * g1) / det;
  if (!(c.alpha1 > 0.0) || !(c.alpha2 > 0.0)) return std::nullopt;
  const Vec3 x1 = r1.origin + c.alpha1 * u1;
  const Vec3 x2 = r2.origin + c.alpha2 * u2;
  c.midpoint = 0.5 * (x1 + x2);
  c.distance = (x1 - x2).norm();
  return c;
}

/// The point of the ray closest to x (§9.2.2: y_t, the point on the tracked ray nearest x̂_t). The
/// start point when x lies behind it.
inline Vec3 closestPointOnRay(const Ray& r, const Vec3& x) noexcept {
  const double alpha = std::max(0.0, (x - r.origin).dot(r.direction));
  return r.origin + alpha * r.direction;
}

}  // namespace domo::tip

#pragma once
// Closed-form rotation subproblems used by the analytic IK (Paden–Kahan subproblems 1 and 2, as in
// Murray, Li & Sastry 1994, §3.3) and the swivel circle of Tolani et al. 2000 (thesis §4.3.3,
// Fig. 4-7). All functions are noexcept and allocation-free; axes are unit vectors through a
// common origin.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "domo/core/types.hpp"

namespace domo::kinematics {

/// Rotation by `angle` about the unit axis w (Rodrigues).
inline Mat3 axisAngle(const Vec3& w, double angle) noexcept { return Eigen::AngleAxisd(angle, w).toRotationMatrix(); }

/// Rot(w, θ) v for a unit axis w, from cos θ and sin θ (Rodrigues on a vector).
inline Vec3 rotateAbout(const Vec3& w, double c, double s, const Vec3& v) noexcept {
  return c * v + s * w.cross(v) + (1.0 - c) * w.dot(v) * w;
}
inline Vec3 rotateAbout(const Vec3& w, double angle, const Vec3& v) noexcept {
  return rotateAbout(w, std::cos(angle), std::sin(angle), v);
}

/// Subproblem 1: the angle θ with Rot(w, θ) p = q, for the components of p and q perpendicular to
/// w. Returns 0 when either component vanishes (θ is then undetermined).
inline double rotationAngleAbout(const Vec3& w, const Vec3& p, const Vec3& q) noexcept {
  const Vec3 pp = p - w * w.dot(p);
  const Vec3 qq = q - w * w.dot(q);
  return std::atan2(w.dot(pp.cross(qq)), pp.dot(qq));
}

/// Solutions of subproblem 2: Rot(w1, θ1) Rot(w2, θ2) p = q.
struct TwoAxisSolution {
  std::array<double, 2> theta1{};  // rad, solution a and b
  std::array<double, 2> theta2{};  // rad, solution a and b
  double residual = 0.0;           // how far q is from the reachable cone (0 when exact), same unit as p
  bool exact = true;               // false: no exact solution, the returned pair is the nearest one
};

/// Subproblem 2 for intersecting, non-parallel unit axes w1, w2 and ‖p‖ = ‖q‖. When no exact
/// solution exists (γ² < 0) both returned pairs are the one with γ = 0, the closest approach.
inline TwoAxisSolution rotationAnglesAbout(const Vec3& w1, const Vec3& w2, const Vec3& p, const Vec3& q) noexcept {
  TwoAxisSolution s;
  const double c = w1.dot(w2);
  const double den = c * c - 1.0;  // < 0 for non-parallel axes
  const double alpha = (c * w2.dot(p) - w1.dot(q)) / den;
  const double beta = (c * w1.dot(q) - w2.dot(p)) / den;
  const Vec3 n = w1.cross(w2);
  const double n2 = n.squaredNorm();
  double g2 = (p.squaredNorm() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c) / n2;
  if (g2 < 0.0) {
    s.exact = g2 > -1e-12;
    s.residual = std::sqrt(-g2 * n2);
    g2 = 0.0;
  }
  const double g = std::sqrt(g2);
  for (int k = 0; k < 2; ++k) {
    const Vec3 z = alpha * w1 + beta * w2 + (k == 0 ? g : -g) * n;
    s.theta2[static_cast<std::size_t>(k)] = rotationAngleAbout(w2, p, z);
    s.theta1[static_cast<std::size_t>(k)] = rotationAngleAbout(w1, z, q);
  }
  return s;
}

/// The swivel circle of Tolani et al. (thesis §4.3.3, Fig. 4-7): with the wrist held at x, the
/// elbow e lies on a circle of centre c and radius r about the shoulder–wrist axis n; u and v span
/// the circle's plane, and e(φ) = c + r(cos φ u + sin φ v).
struct SwivelCircle {
  Vec3 centre = Vec3::Zero();   // c (m, {W})
  Vec3 normal = Vec3::UnitX();  // n = (x − s)/‖x − s‖, unit
  Vec3 u = Vec3::UnitY();       // unit, ⊥ n: the direction of the elbow at φ = 0
  Vec3 v = Vec3::UnitZ();       // unit, ⊥ n and u: the direction of the elbow at φ = π/2
  double radius = 0.0;          // r (m)
  double distance = 0.0;        // ‖x − s‖ (m)

  /// e(φ) = c + r(cos φ u + sin φ v). Fig. 4-7.
  Vec3 elbow(double phi) const noexcept { return centre + radius * (std::cos(phi) * u + std::sin(phi) * v); }
  /// The swivel angle of an elbow position (its projection on the circle's plane).
  double angleOf(const Vec3& e) const noexcept {
    const Vec3 d = e - centre;
    return std::atan2(d.dot(v), d.dot(u));
  }
};

/// Area of a triangle from its sides (Kahan's rounding-stable Heron formula; 0 when degenerate).
inline double triangleArea(double a, double b, double c) noexcept {
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

/// The direction of the elbow at φ = 0 for the shoulder–wrist direction n: a tangent field on the
/// sphere of directions that vanishes only at n = `singular` (Möbius/dipole field). `singular` is
/// chosen where no target can be (on Domo: across the body toward the other shoulder), so u is
/// continuous over the whole workspace; `down` (⊥ singular) is the value of u for n ⊥ singular and
/// n ⊥ down, i.e. the elbow "hangs" toward it when reaching forward or out to the side.
///   u(n) ∝ (1 − p·n) e + (e·n)(p − n),  p = singular, e = down.
inline Vec3 swivelReference(const Vec3& n, const Vec3& singular, const Vec3& down) noexcept {
  Vec3 u = (1.0 - singular.dot(n)) * down + down.dot(n) * (singular - n);
  const double len = u.norm();
  if (!(len > 1e-12)) {  // n = singular: no target can be there; any unit vector ⊥ n
    u = n.unitOrthogonal();
    return u;
  }
  u /= len;
  return (u - n * n.dot(u)).normalized();  // remove rounding along n
}

/// c, r, u, v from the shoulder centre s, the link lengths l1 (shoulder → elbow), l2 (elbow →
/// wrist) and the wrist target x, with D = ‖x − s‖ clamped to [|l1 − l2|, l1 + l2].
/// u = swivelReference(n, singular, down), v = side · (n × u) (side = ±1 picks the sense of φ).
inline SwivelCircle swivelCircle(const Vec3& s, double l1, double l2, const Vec3& x, const Vec3& singular,
                                 const Vec3& down, double side) noexcept {
  SwivelCircle k;
  const Vec3 d = x - s;
  k.distance = d.norm();
  k.normal = k.distance > 0.0 ? Vec3(d / k.distance) : Vec3(down);
  const double D = std::clamp(k.distance, std::abs(l1 - l2), l1 + l2);
  // law of cosines at the shoulder: l1 cos α = (l1² + D² − l2²) / (2 D); r = l1 sin α = 2 area / D
  k.centre = s + (D > 0.0 ? (l1 * l1 + D * D - l2 * l2) / (2.0 * D) : l1) * k.normal;
  k.radius = D > 0.0 ? 2.0 * triangleArea(l1, l2, D) / D : 0.0;
  k.u = swivelReference(k.normal, singular, down);
  k.v = side * k.normal.cross(k.u);
  return k;
}

}  // namespace domo::kinematics

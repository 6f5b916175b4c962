#pragma once
// SE(3) helpers, the cross-product operator P(t) (Eq. 9.7) and the force-moment transform
// M(R, t) (Eq. 9.6, thesis §9.2.1, after Craig 1989). A transform from {A} to {B} is written
// T_B_A: p_B = T_B_A * p_A (thesis §4.1).
#include <cmath>

#include "domo/core/types.hpp"

namespace domo {

/// Cross-product operator P(t): P(t) v = t × v. Eq. 9.7, thesis §9.2.1.
inline Mat3 crossMatrix(const Vec3& t) noexcept {
  Mat3 P;
  P << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  return P;
}

/// Inverse of crossMatrix for a skew-symmetric matrix (the vee operator).
inline Vec3 crossVector(const Mat3& P) noexcept {
  return Vec3(0.5 * (P(2, 1) - P(1, 2)), 0.5 * (P(0, 2) - P(2, 0)), 0.5 * (P(1, 0) - P(0, 1)));
}

/// Force-moment transform M(R, t) = [R 0; P(t)R R]. Given T_A_B = [R | t], a wrench
/// [f; m] acting at the origin of {B}, expressed in {B}, becomes M(R, t) [f; m] about the origin
/// of {A}, expressed in {A}. Eq. 9.6, thesis §9.2.1.
inline Mat6 forceMomentTransform(const Mat3& R, const Vec3& t) noexcept {
  Mat6 M;
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 3>().setZero();
  M.bottomLeftCorner<3, 3>() = crossMatrix(t) * R;
  M.bottomRightCorner<3, 3>() = R;
  return M;
}

/// Force-moment transform of a rigid transform T_A_B.
inline Mat6 forceMomentTransform(const Iso3& T_A_B) noexcept {
  return forceMomentTransform(T_A_B.linear(), T_A_B.translation());
}

/// Builds T_B_A from a rotation and the origin of {A} in {B}.
inline Iso3 makeTransform(const Mat3& R, const Vec3& t) noexcept {
  Iso3 T = Iso3::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

inline Iso3 makeTranslation(const Vec3& t) noexcept { return makeTransform(Mat3::Identity(), t); }

/// Rotation by angle about a unit axis.
inline Mat3 rotationAbout(const Vec3& axis, double angle) noexcept {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}
inline Mat3 rotX(double a) noexcept { return rotationAbout(Vec3::UnitX(), a); }
inline Mat3 rotY(double a) noexcept { return rotationAbout(Vec3::UnitY(), a); }
inline Mat3 rotZ(double a) noexcept { return rotationAbout(Vec3::UnitZ(), a); }

/// Rotation from roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Mat3 rotationFromRpy(double roll, double pitch, double yaw) noexcept {
  return rotZ(yaw) * rotY(pitch) * rotX(roll);
}

/// Rotation vector (axis * angle) of R, via the matrix logarithm of SO(3).
inline Vec3 rotationLog(const Mat3& R) noexcept {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

/// Angle of the relative rotation between Ra and Rb, in [0, π].
inline double rotationDistance(const Mat3& Ra, const Mat3& Rb) noexcept {
  const double c = 0.5 * ((Ra.transpose() * Rb).trace() - 1.0);
  return std::acos(std::max(-1.0, std::min(1.0, c)));
}

/// Wraps an angle to (−π, π].
inline double wrapAngle(double a) noexcept {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// True if every coefficient is finite (no NaN, no Inf).
template <typename Derived>
inline bool allFinite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}

}  // namespace domo

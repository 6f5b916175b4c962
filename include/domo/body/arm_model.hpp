#pragma once
// ArmModel: the fixed-size fast path for one 6-DOF arm (thesis §4.3, Fig. 4-5), built once from a
// RobotModel. Forward kinematics of the hand frame {H}, the geometric Jacobian, gravity torques
// G(Θ) and the simplified dynamics τ = M(Θ)Θ̈ + G(Θ) (§4.3.2, §7.2.2) on Eigen fixed-size types:
// after construction nothing allocates, locks or throws (usable at 1 kHz / 100 Hz).
//
// The arm's bodies are the six links after its six joints; every link rigidly attached to one of
// them (the fixed {H} frame) and the whole hand (palm, fingers) are lumped into the last one at a
// reference finger posture given at construction (default: fingers open, spread 0). Gravity and
// inertia of the arm joints then equal the whole-model values whenever the fingers are at that
// posture; the fingers' 0.18 kg moving by a few centimetres is the only approximation.
#include <array>
#include <cmath>
#include <cstddef>

#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/se3.hpp"
#include "domo/core/types.hpp"

namespace domo::body {

class ArmModel {
 public:
  using ArmVec = Eigen::Matrix<double, 6, 1>;   // joint vector in arm order (joints.hpp)
  using HandVec = Eigen::Matrix<double, 4, 1>;  // finger0, finger1, finger2, spread (rad)

  /// Per-call kinematic results (all in {W}).
  struct Kinematics {
    Iso3 T_W_H = Iso3::Identity();    // hand frame {H}
    std::array<Vec3, 6> origins{};    // a point on each joint axis (the joint frame origin)
    std::array<Vec3, 6> axes{};       // each joint's unit axis
    std::array<Mat3, 6> rotations{};  // orientation of each of the six arm links
  };

  /// Throws std::invalid_argument if the model's arm chain is not six revolute joints.
  ArmModel(const RobotModel& model, Side side, const HandVec& hand_posture = HandVec::Zero());

  Side side() const noexcept { return side_; }

  /// Forward kinematics of the six joint frames and {H}. No allocation.
  void forwardKinematics(const ArmVec& q, Kinematics& k) const noexcept {
    Mat3 R = base_.linear();
    Vec3 p = base_.translation();
    for (std::size_t i = 0; i < 6; ++i) {
      p += R * offset_p_[i];
      if (!offset_identity_[i]) R = R * offset_R_[i];
      k.origins[i] = p;
      rotateAboutAxis(i, q[static_cast<Eigen::Index>(i)], R, k.axes[i]);
      k.rotations[i] = R;
    }
    k.T_W_H.linear() = R * tip_.linear();
    k.T_W_H.translation() = p + R * tip_.translation();
  }

  /// T_W_H for arm joint angles q.
  Iso3 handPose(const ArmVec& q) const noexcept {
    Kinematics k;
    forwardKinematics(q, k);
    return k.T_W_H;
  }

  /// T_W_H and the 6×6 geometric Jacobian of the {H} origin, rows [v; ω] in {W}. No allocation.
  void handPoseAndJacobian(const ArmVec& q, Iso3& T_W_H, Mat6& J) const noexcept {
    Kinematics k;
    forwardKinematics(q, k);
    T_W_H = k.T_W_H;
    jacobianAt(k, k.T_W_H.translation(), J);
  }

  /// The Jacobian of a point p_W rigidly attached to the hand, from computed kinematics.
  static void jacobianAt(const Kinematics& k, const Vec3& p_W, Mat6& J) noexcept {
    for (std::size_t i = 0; i < 6; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      J.block<3, 1>(0, c) = k.axes[i].cross(p_W - k.origins[i]);
      J.block<3, 1>(3, c) = k.axes[i];
    }
  }

  /// G(Θ) for the arm joints: point masses at the arm bodies' centres of mass (thesis §4.3.2,
  /// the "point mass estimates for the forearm and bicep"). No allocation.
  ArmVec gravityTorques(const ArmVec& q) const noexcept {
    Kinematics k;
    forwardKinematics(q, k);
    return gravityTorques(k);
  }
  ArmVec gravityTorques(const Kinematics& k) const noexcept {
    ArmVec G;
    double mass = 0.0;
    Vec3 moment = Vec3::Zero();
    for (std::size_t i = 6; i-- > 0;) {
      mass += mass_[i];
      moment += mass_[i] * (k.origins[i] + k.rotations[i] * com_[i]);
      // Eq. G_i = −(a_i × (Σ m c − M o_i))ᵀ g, thesis §4.3.2
      G[static_cast<Eigen::Index>(i)] = -k.axes[i].cross(moment - mass * k.origins[i]).dot(gravity_);
    }
    return G;
  }

  /// M(Θ) of the arm joints (composite rigid bodies: point masses plus link rotational inertia).
  Mat6 massMatrix(const ArmVec& q) const noexcept {
    Kinematics k;
    forwardKinematics(q, k);
    return massMatrix(k);
  }
  Mat6 massMatrix(const Kinematics& k) const noexcept {
    std::array<Vec6, 6> S;
    for (std::size_t i = 0; i < 6; ++i) S[i] << k.origins[i].cross(k.axes[i]), k.axes[i];
    Mat6 Ic = Mat6::Zero();
    Mat6 M;
    for (std::size_t i = 6; i-- > 0;) {
      const Vec3 c = k.origins[i] + k.rotations[i] * com_[i];
      const Mat3 C = crossMatrix(c);
      const Mat3 I = k.rotations[i] * inertia_[i] * k.rotations[i].transpose();
      Ic.topLeftCorner<3, 3>().diagonal().array() += mass_[i];
      Ic.topRightCorner<3, 3>() -= mass_[i] * C;
      Ic.bottomLeftCorner<3, 3>() += mass_[i] * C;
      Ic.bottomRightCorner<3, 3>() += I - mass_[i] * C * C;
      const Vec6 F = Ic * S[i];
      for (std::size_t j = 0; j <= i; ++j) {
        const double v = S[j].dot(F);
        M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
        M(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = v;
      }
    }
    return M;
  }

  /// τ = M(Θ)Θ̈ + G(Θ) with V(Θ, Θ̇) = 0 (thesis §7.2.2). No allocation.
  ArmVec inverseDynamics(const ArmVec& q, const ArmVec& qdd) const noexcept {
    Kinematics k;
    forwardKinematics(q, k);
    return massMatrix(k) * qdd + gravityTorques(k);
  }

  // Geometry for the swivel-angle IK (Tolani et al. 2000, thesis §4.3.3, Fig. 4-7).
  const Vec3& shoulderCentre() const noexcept { return shoulder_; }  ///< in {W}: pitch, roll, yaw axes meet here
  double upperArmLength() const noexcept { return l1_; }             ///< l1: shoulder centre → elbow (m)
  double forearmLength() const noexcept { return l2_; }              ///< l2: elbow → wrist centre (m)
  /// Elbow point (on the elbow axis) and wrist centre (wrist roll ∩ pitch) from kinematics.
  static const Vec3& elbow(const Kinematics& k) noexcept { return k.origins[3]; }
  static const Vec3& wristCentre(const Kinematics& k) noexcept { return k.origins[4]; }

  // The arm as a chain of fixed offsets and joint rotations, for building peers (e.g. KDL):
  // T_W_H(q) = base · Π_i (offset_i · Rot(axis_i, q_i)) · tip, with base = T_W_parent of joint 0.
  const Iso3& base() const noexcept { return base_; }
  Iso3 jointOffset(std::size_t i) const noexcept { return makeTransform(offset_R_[i], offset_p_[i]); }
  const Vec3& jointAxis(std::size_t i) const noexcept { return axis_[i]; }  ///< unit, in the joint frame
  const Iso3& tip() const noexcept { return tip_; }                         ///< T_link5_H
  const ArmVec& lowerLimits() const noexcept { return lower_; }
  const ArmVec& upperLimits() const noexcept { return upper_; }
  const ArmVec& velocityLimits() const noexcept { return velocity_; }
  const ArmVec& effortLimits() const noexcept { return effort_; }
  /// Lumped body i (the link after joint i): mass (kg), COM and inertia about it in the link frame.
  double bodyMass(std::size_t i) const noexcept { return mass_[i]; }
  const Vec3& bodyCom(std::size_t i) const noexcept { return com_[i]; }
  const Mat3& bodyInertia(std::size_t i) const noexcept { return inertia_[i]; }

 private:
  // R ← R · Rot(axis_i, angle); axis_W ← R axis_i. A coordinate axis (the usual case) turns two
  // columns of R; any other axis uses Rodrigues' formula R·(cI + s[a]× + (1 − c)aaᵀ).
  void rotateAboutAxis(std::size_t i, double angle, Mat3& R, Vec3& axis_W) const noexcept {
    const double s = std::sin(angle), c = std::cos(angle);
    const int k = coordinate_axis_[i];
    if (k >= 0) {
      const double ss = coordinate_sign_[i] * s;
      const int u = (k + 1) % 3, v = (k + 2) % 3;  // Rot_k(θ): col_u' = c col_u + s col_v, col_v' = −s col_u + c col_v
      axis_W = coordinate_sign_[i] * R.col(k);
      const Vec3 cu = R.col(u);
      R.col(u) = c * cu + ss * R.col(v);
      R.col(v) = c * R.col(v) - ss * cu;
      return;
    }
    const Vec3& a = axis_[i];
    axis_W = R * a;
    Mat3 A = (1.0 - c) * aat_[i];
    A.diagonal().array() += c;
    A(0, 1) -= s * a.z();
    A(1, 0) += s * a.z();
    A(0, 2) += s * a.y();
    A(2, 0) -= s * a.y();
    A(1, 2) -= s * a.x();
    A(2, 1) += s * a.x();
    R = R * A;
  }

  Side side_;
  Iso3 base_ = Iso3::Identity();
  std::array<Mat3, 6> offset_R_{};
  std::array<Vec3, 6> offset_p_{};
  std::array<Vec3, 6> axis_{};
  std::array<Mat3, 6> aat_{};
  std::array<bool, 6> offset_identity_{};  // offset_R_[i] is exactly the identity
  std::array<int, 6> coordinate_axis_{};   // 0, 1, 2 if axis_[i] is ±x, ±y, ±z; −1 otherwise
  std::array<double, 6> coordinate_sign_{};
  Iso3 tip_ = Iso3::Identity();
  std::array<double, 6> mass_{};
  std::array<Vec3, 6> com_{};
  std::array<Mat3, 6> inertia_{};
  Vec3 gravity_{0.0, 0.0, -9.81};
  Vec3 shoulder_ = Vec3::Zero();
  double l1_ = 0.0;
  double l2_ = 0.0;
  ArmVec lower_, upper_, velocity_, effort_;
};

}  // namespace domo::body

#pragma once
// SwivelIK: analytic position-only inverse kinematics of one 6-DOF arm (thesis §4.3.3, Fig. 4-7,
// after Tolani, Goswami & Badler 2000). With the wrist held at the target x, the elbow is free to
// swivel on a circle of centre c and radius r about the shoulder–wrist axis; the swivel angle φ
// picks e(φ) = c + r(cos φ u + sin φ v) on it, and then the shoulder pitch, roll, yaw and the
// elbow are unique:
//   1. the elbow angle from ‖x − s‖ (law of cosines on the elbow's rotation),
//   2. the shoulder rotation that carries the zero-posture triangle (s, e0, w0) onto (s, e, x),
//   3. its decomposition into the three shoulder joints (Paden–Kahan subproblems 2 and 1).
// The wrist roll and pitch do not move the {H} origin (it is the wrist centre on Domo); the solver
// leaves them at the angles given, and WristAim (wrist_aim.hpp) orients the hand.
//
// Everything comes from the body model (ArmModel): the shoulder centre, l1, l2, the joint axes and
// the limits. The construction checks the geometry the method needs (intersecting shoulder axes,
// an elbow axis perpendicular to both links, {H} at the wrist centre) and throws otherwise.
// solve() is noexcept and allocation-free (100 Hz sensorimotor loop, §5.1).
#include <array>
#include <cstdint>
#include <string_view>

#include "domo/body/arm_model.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/subproblems.hpp"

namespace domo::kinematics {

using ArmVec = body::ArmModel::ArmVec;

enum class IkStatus {
  ok,             // reachable and every joint within its limits
  too_far,        // ‖x − s‖ beyond the fully stretched arm; solved for the nearest reachable point
  too_close,      // ‖x − s‖ inside the most-flexed elbow's reach; solved for the nearest reachable point
  joint_limits,   // reachable, but some joints are outside their limits (see limit_violations)
  invalid_input,  // NaN / Inf target or swivel angle; nothing solved
};

inline std::string_view toString(IkStatus s) noexcept {
  switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::too_far: return "too_far";
    case IkStatus::too_close: return "too_close";
    case IkStatus::joint_limits: return "joint_limits";
    case IkStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

struct SwivelIkParams {
  double limit_tolerance = 1e-9;   // rad; a joint this far past a limit still counts as within it
  double reach_tolerance = 1e-12;  // m; targets this far outside the reachable shell count as reachable
};

/// The result of one solve. q is never clamped: joints past their limits are reported, not moved.
struct IkSolution {
  IkStatus status = IkStatus::invalid_input;
  ArmVec q = ArmVec::Zero();             // the six arm joints (rad), arm order; q[4], q[5] = the given wrist angles
  Vec3 target = Vec3::Zero();            // the requested wrist position x ({W}, m)
  Vec3 reached = Vec3::Zero();           // where q puts the wrist: x, or the nearest reachable point
  Vec3 elbow = Vec3::Zero();             // e(φ) ({W}, m)
  double phi = 0.0;                      // swivel angle used (rad)
  std::uint8_t limit_violations = 0;     // bit i set: joint i is outside [lower, upper]
  ArmVec limit_excess = ArmVec::Zero();  // rad past the violated limit (q − upper > 0 or q − lower < 0), else 0

  bool ok() const noexcept { return status == IkStatus::ok; }
  bool reachable() const noexcept { return status == IkStatus::ok || status == IkStatus::joint_limits; }
  bool withinLimits() const noexcept { return limit_violations == 0; }
  bool violates(std::size_t joint) const noexcept { return (limit_violations >> joint) & 1u; }
};

class SwivelIK {
 public:
  /// Throws std::invalid_argument naming the arm when its geometry is not a spherical shoulder, a
  /// revolute elbow perpendicular to both links and {H} at the wrist centre.
  explicit SwivelIK(const body::ArmModel& arm, const SwivelIkParams& params = {});
  /// The arm model is referenced, not copied: it must outlive the solver (no temporaries).
  explicit SwivelIK(const body::ArmModel&&, const SwivelIkParams& = {}) = delete;

  /// Joint angles that put the wrist centre ({H} origin) at x with swivel angle phi; the wrist
  /// joints are set to `wrist` (roll, pitch). Of the two shoulder solutions the one with fewer
  /// limit violations is returned, ties broken toward `reference` (if given) or the middle of the
  /// joint ranges. Unreachable targets are solved for the nearest reachable point and reported.
  IkSolution solve(const Vec3& x, double phi, const Vec2& wrist) const noexcept;
  IkSolution solve(const Vec3& x, double phi) const noexcept;  ///< wrist at zero
  IkSolution solve(const Vec3& x, double phi, const Vec2& wrist, const ArmVec& reference) const noexcept;

  /// Solves at phi, then at phi ± step, phi ± 2 step, ... up to ± max_deviation, and returns the
  /// first solution within the joint limits (the one at phi, with its violations, if none is).
  IkSolution solveWithinLimits(const Vec3& x, double phi, const Vec2& wrist, const ArmVec& reference,
                               double step = 0.0872664626, double max_deviation = 3.14159265358979) const noexcept;

  /// The swivel circle for a wrist target x (Fig. 4-7).
  SwivelCircle circle(const Vec3& x) const noexcept;
  /// The swivel angle of a posture: the angle of its elbow on the circle of its wrist.
  double swivelAngle(const ArmVec& q) const noexcept;
  double swivelAngle(const Vec3& elbow, const Vec3& wrist) const noexcept { return circle(wrist).angleOf(elbow); }

  /// Elbow and wrist positions of a posture (FK of the model).
  void elbowAndWrist(const ArmVec& q, Vec3& elbow, Vec3& wrist) const noexcept;

  const body::ArmModel& arm() const noexcept { return *arm_; }
  const SwivelIkParams& params() const noexcept { return params_; }
  const Vec3& shoulder() const noexcept { return s_; }
  double upperArmLength() const noexcept { return l1_; }
  double forearmLength() const noexcept { return l2_; }
  /// The reachable shell: minReach() ≤ ‖x − s‖ ≤ maxReach() within the elbow's limits.
  double minReach() const noexcept { return d_min_; }
  double maxReach() const noexcept { return d_max_; }
  /// The circle's reference directions: u vanishes only toward `singular` (across the body).
  const Vec3& singularDirection() const noexcept { return singular_; }
  const Vec3& downDirection() const noexcept { return down_; }
  /// +1 or −1: the sense of v chosen so that increasing φ swings the elbow away from the body.
  double side() const noexcept { return side_; }

 private:
  IkSolution solveImpl(const Vec3& x, double phi, const Vec2& wrist, const ArmVec* reference) const noexcept;

  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
  SwivelIkParams params_;
  Vec3 s_ = Vec3::Zero();         // shoulder centre ({W})
  std::array<Vec3, 4> w_{};       // shoulder pitch, roll, yaw and elbow axes at the zero posture ({W})
  Vec3 yaw_ref_ = Vec3::UnitX();  // unit vector ⊥ the yaw axis, for its subproblem 1
  Vec3 a_ = Vec3::Zero();         // e0 − s at the zero posture
  Vec3 b_ = Vec3::Zero();         // w0 − e0 at the zero posture
  Vec3 a_hat_ = Vec3::UnitZ();
  double l1_ = 0.0, l2_ = 0.0;
  double ea_ = 0.0, eb_ = 0.0, ec_ = 0.0;             // a·Rot(q)b = ea cos q + eb sin q + ec
  double elbow_amplitude_ = 0.0, elbow_phase_ = 0.0;  // ea cos q + eb sin q = amplitude cos(q − phase)
  double d_min_ = 0.0, d_max_ = 0.0;
  double normal_sign_ = 1.0;                  // sign of (a × w0)·ω_elbow inside the elbow's range
  bool single_branch_within_limits_ = false;  // at most one shoulder branch can be inside the limits
  Vec3 singular_ = Vec3::UnitY();
  Vec3 down_ = -Vec3::UnitZ();
  double side_ = 1.0;
  ArmVec lower_, upper_, middle_;
};

}  // namespace domo::kinematics

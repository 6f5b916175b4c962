#pragma once
// BimanualServo (thesis §10.2.1, Fig. 10-6): a box held between the two palms is kept near the
// person. The box centre x_b = (x_r + x_l)/2 is servoed to a point on an arc of radius r about the
// body at height z_b, facing the person's direction θ_p, and tangent to the arc; the box width d is
// inferred from the posture, d = ‖x_r − x_l‖, and the palms are sent to x̂_r,l = x_d ∓ (d/2) t̂ with
// t̂ the arc's tangent. Virtual springs f_r = −k_f(x_r − x_d), f_l = −k_f(x_l − x_d) squeeze the box;
// they enter the joint-angle controllers as bias errors Δθ = σJᵀf, so the commands are
// θ_desired = IK(x̂) + Δθ. The wrists keep each palm normal on the line x_r − x_l. The forces on the
// box decompose into the resultant f_b = f_l + f_r, the interaction (squeeze) t_b = f_l − f_r and
// the moment m_b (Williams & Khatib 1993).
//
// Frames: {W} x forward, y left, z up; θ_p is the azimuth of the person from +x toward +y. The
// thesis writes x_d = [r sin θ_p, r cos θ_p, z_b] and the palm offset (d/2)[cos θ_p, sin θ_p, 0]
// in its own frame; that offset is tangent to the arc only at θ_p = 0, so the tangent is used here
// (docs/control.md). step() is noexcept and allocation-free.
#include <array>

#include "domo/body/arm_model.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/control/arm_command.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/kinematics/wrist_aim.hpp"

namespace domo::control {

/// The desired box and palm positions of Fig. 10-6.
struct BimanualTargets {
  Vec3 box = Vec3::Zero();         // x_d ({W}, m)
  Vec3 tangent = Vec3::UnitY();    // t̂: unit tangent of the arc at x_d, from the right palm toward the left
  Vec3 right_palm = Vec3::Zero();  // x̂_r = x_d − (d/2) t̂
  Vec3 left_palm = Vec3::Zero();   // x̂_l = x_d + (d/2) t̂
  double width = 0.0;              // d (m)
  double heading = 0.0;            // θ_p used (rad)
};

/// x_d on the arc of radius r about the {W} z axis at height z_b, toward azimuth θ_p, and the palm
/// targets for a box of width d (§10.2.1).
inline BimanualTargets bimanualTargets(double heading, double radius, double height, double width) noexcept {
  BimanualTargets t;
  t.heading = heading;
  t.width = width;
  const double c = std::cos(heading), s = std::sin(heading);
  t.box = Vec3(radius * c, radius * s, height);
  t.tangent = Vec3(-s, c, 0.0);
  t.right_palm = t.box - 0.5 * width * t.tangent;
  t.left_palm = t.box + 0.5 * width * t.tangent;
  return t;
}

/// The squeezing springs f = −k_f (x − x_d) on each palm (§10.2.1).
struct PalmForces {
  Vec3 right = Vec3::Zero();  // f_r (N, {W})
  Vec3 left = Vec3::Zero();   // f_l
};
inline PalmForces squeezeForces(const Vec3& x_r, const Vec3& x_l, const Vec3& x_d, double k_f) noexcept {
  return PalmForces{-k_f * (x_r - x_d), -k_f * (x_l - x_d)};
}

/// Forces on the box from point contacts at the palms (Williams & Khatib 1993; §10.2.1).
struct BoxWrench {
  Vec3 resultant = Vec3::Zero();    // f_b = f_l + f_r: balances external loads such as gravity
  Vec3 interaction = Vec3::Zero();  // t_b = f_l − f_r: the squeeze
  Vec3 moment = Vec3::Zero();       // m_b about x_b = (x_r + x_l)/2
};
inline BoxWrench boxWrench(const Vec3& x_r, const Vec3& x_l, const Vec3& f_r, const Vec3& f_l) noexcept {
  const Vec3 x_b = 0.5 * (x_r + x_l);
  BoxWrench w;
  w.resultant = f_l + f_r;
  w.interaction = f_l - f_r;
  w.moment = (x_l - x_b).cross(f_l) + (x_r - x_b).cross(f_r);
  return w;
}

/// The thesis's m_b = M [f_l; f_r] in the box frame, whose x axis runs from the right palm to the
/// left palm (x_l at +d/2, x_r at −d/2 on it).
inline Eigen::Matrix<double, 3, 6> boxMomentMatrix(double d) noexcept {
  Eigen::Matrix<double, 3, 6> M = Eigen::Matrix<double, 3, 6>::Zero();
  M(1, 2) = -d / 2;
  M(2, 1) = d / 2;
  M(1, 5) = d / 2;
  M(2, 4) = -d / 2;
  return M;
}

struct BimanualServoParams {
  double radius = 0.40;         // r [m]: the box centre's distance from the torso's vertical axis (ours)
  double height = 0.20;         // z_b [m] of the box centre in {W} (ours)
  double squeeze_gain = 100.0;  // k_f [N/m] of f = −k_f (x − x_d) (ours; "large enough to support the box")
  double sigma = 0.01;          // σ [rad/(N m)] of the bias Δθ = σ Jᵀ f (ours)
  double stiffness = 0.3;       // Kps of the arm joints, kept low (§10.2.1; ours)
  double max_heading = 0.6;     // rad: |θ_p| is limited to what both arms can follow (ours)
  double min_width = 0.08;      // m: narrower inferred widths are clamped (ours)
  double max_width = 0.60;      // m: wider inferred widths are clamped (ours)
  // m: a box farther than this from x_d is servoed toward a point this far from it on the way to x_d
  // (the IK targets and the springs' centre), so that the restoring force stays below what the squeeze
  // holds by friction (ours; 0: no limit, the thesis's controller; docs/two-hands.md)
  double max_box_error = 0.0;
  kinematics::SwivelSmoothingParams swivel;  // smoothing of the canonical φ of each arm (§4.3.3)
};

/// What one step servoes to (§10.2.1): the person's azimuth θ_p, the box height z_b, and, for the
/// skills that use the same targets without a box (ours), a given palm width and the squeeze on or off.
struct BimanualInput {
  double heading = 0.0;  // θ_p (rad), limited to ±max_heading
  double height = 0.0;   // z_b (m)
  double width = 0.0;    // m: > 0 puts the palms this far apart; 0: d = ‖x_r − x_l‖ from the posture
  bool squeeze = true;   // false: no virtual springs (Δθ = 0), e.g. opening the palms or a cue posture
};

class BimanualServo {
 public:
  struct ArmResult {
    ArmCommand command{};              // θ_desired = IK(x̂) + Δθ with the wrist aimed, at the servo's stiffness
    kinematics::IkSolution ik;         // IK(x̂) (of the wrist point that puts the palm at x̂)
    kinematics::WristAimResult wrist;  // the palm-normal aim
    ArmVec bias = ArmVec::Zero();      // Δθ = σ Jᵀ f
    Vec3 palm = Vec3::Zero();          // the palm point now ({W})
    bool reached = false;              // IK(x̂) is inside the workspace and the limits
  };
  struct Result {
    Status status = Status::invalid_input;  // ok, invalid_input, or no_estimate (no canonical posture)
    ArmResult right, left;
    BimanualTargets targets;        // x_d and the palm targets of §10.2.1
    BimanualTargets servo_targets;  // what the arms were sent to: targets, moved within max_box_error of x_b
    PalmForces forces;
    BoxWrench wrench;
    bool ok() const noexcept { return status == Status::ok; }
  };

  /// The IK solvers and posture tables (right and left) must outlive the servo. The palm contact
  /// points come from `model` (the palm's collision box, on the side the palm normal x_H points to).
  /// Throws std::invalid_argument for bad params or mixed-up arms.
  BimanualServo(const body::RobotModel& model, const kinematics::SwivelIK& right_ik,
                const kinematics::SwivelIK& left_ik, const kinematics::CanonicalPostures& right_postures,
                const kinematics::CanonicalPostures& left_postures, const BimanualServoParams& params = {});

  /// One step: the arms at q_r, q_l, the person at azimuth θ_p, dt since the last step.
  Result step(const ArmVec& q_r, const ArmVec& q_l, double heading, double dt) noexcept;
  /// The same with the height, width and squeeze of `in` (NaN anywhere: invalid_input, no command).
  Result step(const ArmVec& q_r, const ArmVec& q_l, const BimanualInput& in, double dt) noexcept;

  /// The palm contact point of an arm in its {H}.
  const Vec3& palmPoint(body::Side s) const noexcept { return palm_H_[static_cast<std::size_t>(s)]; }
  const BimanualServoParams& params() const noexcept { return p_; }
  void reset() noexcept;

 private:
  ArmResult arm(std::size_t s, const ArmVec& q, const Vec3& palm_target, const Vec3& palm_normal_dir, const Vec3& force,
                double dt) noexcept;

  std::array<const kinematics::SwivelIK*, 2> ik_;
  std::array<kinematics::CanonicalSwivel, 2> swivel_;
  std::array<kinematics::WristAim, 2> aim_;
  std::array<Vec3, 2> palm_H_;
  BimanualServoParams p_;
};

/// The palm contact point in {H}: the centre of the palm's collision box moved to its face on the
/// palm-normal (x_H) side. Throws std::invalid_argument if the palm link has no box.
Vec3 palmContactPoint(const body::RobotModel& model, body::Side side);

}  // namespace domo::control

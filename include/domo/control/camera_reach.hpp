#pragma once
// CameraReach (thesis §7.4, SurfaceTest): with the head fixating a target and then held still, the
// hand is brought to [0, 0, z_start] in the camera frame {C} and extended along the ray toward
// [0, 0, z_end] with the inverse kinematic model (SwivelIK with the canonical swivel angle, §4.3.3),
// at low stiffness so that premature contact (the forearm meeting a shelf edge) is safe. On
// premature contact the caller (ContactDetect) calls retract(), which pulls the target back a
// fixed distance along the ray and holds it there. z_start and z_end are chosen so the arm starts
// close to the body and ends about an arm's length from the head. The ray defaults to the optical
// axis and may be any unit direction in {C} (e.g. through a pixel). After a retraction, reapproach()
// raises the ray and resume() extends the reach again to a fixed distance past the contact depth (ours:
// the "richer search strategy" the thesis leaves open, docs/surface.md).
//
// step() is noexcept and allocation-free; start() validates its input.
#include "domo/body/arm_model.hpp"
#include "domo/control/arm_command.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"

namespace domo::control {

struct CameraReachParams {
  double z_start = 0.30;           // m along the ray from the camera: the hand starts close to the body (ours)
  double z_end = 0.80;             // m: about an arm's length from the head (ours)
  double speed = 0.10;             // m/s of the target along the ray (ours)
  double stiffness = 0.3;          // Kps of the arm joints during the reach: "low stiffness" (§7.4; ours)
  double retract_distance = 0.05;  // m pulled back along the ray after premature contact (§7.4; ours)
  kinematics::SwivelSmoothingParams swivel;  // smoothing of the canonical φ (§4.3.3)
};

class CameraReach {
 public:
  enum class Phase {
    idle,          // not started
    reaching,      // the target advances along the ray
    reached,       // the target is at z_end
    out_of_reach,  // the ray leaves the arm's workspace before z_end: holding the last reachable target
    retracted,     // pulled back after contact; holding
  };
  struct Result {
    Status status = Status::invalid_input;  // ok, or invalid_input / no_estimate (no canonical posture)
    Phase phase = Phase::idle;
    ArmCommand command{};        // angle from the IK, the reach stiffness, no bias
    double depth = 0.0;          // z of the target along the ray (m)
    Vec3 target = Vec3::Zero();  // hand target ({W})
    kinematics::IkSolution ik;   // the solve behind the command
    bool ok() const noexcept { return status == Status::ok; }
  };

  /// `ik` and `postures` (the same arm) must outlive the controller. Throws std::invalid_argument
  /// for inconsistent params (z_end ≤ z_start, negative speed, stiffness outside [0, 1], ...).
  CameraReach(const kinematics::SwivelIK& ik, const kinematics::CanonicalPostures& postures,
              const CameraReachParams& params = {});

  /// Fixes the ray: the camera pose at fixation and a direction in {C} (default the optical axis);
  /// q is the arm's current posture (its wrist angles are kept during the reach).
  Status start(const Iso3& T_W_C, const ArmVec& q, const Vec3& ray_C = Vec3::UnitZ()) noexcept;
  /// One step of dt seconds.
  Result step(double dt) noexcept;
  /// Premature contact: pull the target back retract_distance along the ray and hold.
  void retract() noexcept;
  /// After retract(): the ray raised by `lift` ({W} z, m), the target held at the retracted depth on it
  /// until resume(), which extends it to `past` beyond the depth of the contact (capped at z_end).
  /// invalid_input unless retracted, or for a non-finite or negative lift / past.
  Status reapproach(double lift, double past) noexcept;
  /// Extends the reach again after reapproach() (phase reaching); invalid_input otherwise.
  Status resume() noexcept;
  void reset() noexcept { phase_ = Phase::idle; }

  Phase phase() const noexcept { return phase_; }
  double depth() const noexcept { return z_; }
  const CameraReachParams& params() const noexcept { return p_; }

 private:
  Result solveAt(double z) noexcept;

  const kinematics::SwivelIK* ik_;
  kinematics::CanonicalSwivel swivel_;
  CameraReachParams p_;
  Phase phase_ = Phase::idle;
  Vec3 origin_ = Vec3::Zero();      // camera focal point ({W})
  Vec3 direction_ = Vec3::UnitX();  // unit ray direction ({W})
  double z_ = 0.0;
  double limit_ = 0.0;      // the depth the reach extends to (z_end, or past the contact after reapproach)
  double contact_z_ = 0.0;  // the depth at the last retract()
  bool raised_ = false;     // reapproach() was called since the last retract()
  Vec2 wrist_ = Vec2::Zero();
  ArmVec last_q_ = ArmVec::Zero();
  double last_dt_ = 0.0;
};

}  // namespace domo::control

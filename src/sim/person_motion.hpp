#pragma once
// The person's motion helpers and timing (internal to domo::sim): shared by the person's set-up
// and body (person_model.cpp) and its behaviours (person_actions.cpp). No allocation.
#include "domo/core/types.hpp"
#include "person_model.hpp"  // minimumJerk
#include "world.hpp"

namespace domo::sim::detail {

// [s] the robot must hold the object this long before the person lets go
inline constexpr double kGraspHoldTime = 0.3;
inline constexpr double kStillTime = 0.5;         // [s] the robot's hand must be still this long before a hand-over
inline constexpr double kStillSpeed = 0.03;       // [m/s] "still" palm speed
inline constexpr double kStillAngular = 0.25;     // [rad/s] "still" palm angular speed
inline constexpr double kExtendedForward = 0.15;  // [m] an offered palm is at least this far in front of the torso
inline constexpr double kOpenAngle = 0.35;        // [rad] finger angles below this are "open"
inline constexpr double kClosedAngle = 0.25;      // [rad] mean finger angle above this is "closing on it"
inline constexpr double kApproachTime = 1.2;      // [s] hand moves to the pre-pose
inline constexpr double kInsertTime = 1.0;        // [s] from the pre-pose to the target
inline constexpr double kPrePoseDistance = 0.2;   // [m] the pre-pose, out along the palm normal from the target
inline constexpr double kRetractTime = 1.0;       // [s] back to the side
inline constexpr double kDisplaceTime = 1.0;      // [s] displace_object: the grip moved out over this
inline constexpr double kMaxForce = 60.0;         // [N] cap on any force the person applies to the robot or an object
inline constexpr double kPressAdmittance = 0.2;   // [m/(N s)] how fast the hand moves to correct its pressing force
inline constexpr double kMaxPressTravel = 0.10;   // [m] the farthest the hand follows a yielding palm
inline constexpr double kPressFeltTime = 0.02;    // [s] low-pass on the felt pressing force
inline constexpr double kRepressWait = 1.0;       // [s] after a press (or tug) the hand did not answer, press again

/// The force [N] a person presses with at time tp [s] into the press: a minimum-jerk rise to `peak`
/// over `rise`, held as long, relaxed over `rise` to `support`, then held at `support`.
inline double pressProfile(double tp, double peak, double rise, double support) noexcept {
  if (tp < rise) return peak * minimumJerk(tp / rise);
  if (tp < 2.0 * rise) return peak;
  return peak + (support - peak) * minimumJerk((tp - 2.0 * rise) / rise);
}

inline Quat headingQuat(double h) { return Quat(Eigen::AngleAxisd(h, Vec3::UnitZ())); }

inline void setMocap(World& w, int body, const Vec3& p, const Quat& q) noexcept {
  const int mid = w.mocapOf(body);
  if (mid < 0) return;
  mjtNum* mp = w.d()->mocap_pos + 3 * mid;
  mjtNum* mq = w.d()->mocap_quat + 4 * mid;
  mp[0] = p.x();
  mp[1] = p.y();
  mp[2] = p.z();
  mq[0] = q.w();
  mq[1] = q.x();
  mq[2] = q.y();
  mq[3] = q.z();
}

inline Vec3 bodyLinearVelocity(const World& w, int body, Vec3* angular = nullptr) noexcept {
  mjtNum v[6];
  mj_objectVelocity(w.m(), w.d(), mjOBJ_BODY, body, v, 0);
  if (angular) *angular = Vec3(v[0], v[1], v[2]);
  return Vec3(v[3], v[4], v[5]);
}

inline Quat slerp(const Quat& a, const Quat& b, double s) { return a.slerp(s, b); }

}  // namespace domo::sim::detail

#pragma once
// GraspDetect (thesis §7.3): a stable grasp is signalled from the sensory state of the hand in the
// world, not from the grasp controller's internal state (after Connell 1989). Three conditions:
//   1. the net torque of the fingers is closing (positive) and above a threshold — the controller
//      is forming a grasp;
//   2. the net angular velocity of the fingers is near zero — the fingers are in a stable state;
//   3. g_a(Θ) > 20 mm — the fingers are wrapped around an object, not resting on the palm.
// "If all three conditions are true, then GraspDetect signals a stable grasp." Ours: the three
// must hold for hold_time before the grasp is signalled and the signal is dropped as soon as one
// fails. update() is noexcept and allocation-free.
#include "domo/core/status.hpp"
#include "domo/learning/grasp_aperture.hpp"

namespace domo::learning {

struct GraspDetectParams {
  double min_net_torque = 0.12;  // N m: Σ of the three knuckle SEA torques (closing +) above this (ours)
  double max_net_speed = 0.3;    // rad/s: |Σ of the three knuckle velocities| below this (ours)
  double min_aperture = 0.020;   // m: g_a(Θ) above 20 mm (§7.3)
  double hold_time = 0.1;        // s: the conditions hold this long before a grasp is signalled (ours)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct GraspState {
  bool grasped = false;     // a stable grasp is signalled
  bool closing = false;     // condition 1
  bool still = false;       // condition 2
  bool wrapped = false;     // condition 3
  double net_torque = 0.0;  // N m
  double net_speed = 0.0;   // rad/s
  double aperture = 0.0;    // g_a(Θ), m
  double since = 0.0;       // s: when all three conditions started to hold (valid while they do)
};

class GraspDetect {
 public:
  explicit GraspDetect(GraspAperture aperture, const GraspDetectParams& params = {});
  static GraspDetect loadDefault(const GraspDetectParams& params = {});

  /// One sample of the hand (joints.hpp hand order) at time t (s): angles, velocities and sensed
  /// SEA torques. ok, or invalid_input (the state is kept, grasped becomes false) for non-finite input.
  Stamped<GraspState> update(const HandVec& q, const HandVec& qd, const HandVec& tau, double t) noexcept;
  void reset() noexcept {
    state_ = {};
    all_since_ = -1.0;
  }

  const Stamped<GraspState>& last() const noexcept { return last_; }
  const GraspAperture& aperture() const noexcept { return aperture_; }
  const GraspDetectParams& params() const noexcept { return params_; }

 private:
  GraspAperture aperture_;
  GraspDetectParams params_;
  GraspState state_;
  double all_since_ = -1.0;
  Stamped<GraspState> last_;
};

}  // namespace domo::learning

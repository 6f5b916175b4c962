#pragma once
// Gravity-compensated joint torque (thesis §4.3.2, "2. Gravity compensated joint torque").
//
// Sign convention (one G(Θ) across libdomo): G(Θ) = ∂U/∂Θ is the joint torque that HOLDS the arm
// still against gravity — the G of τ = M(Θ)Θ̈ + G(Θ), as computed by the body layer
// (body::computeGravityTorques, body::ArmModel::gravityTorques). An arm held out horizontally has
// G > 0 about the axis that lifts it. The controller commands τ_desired = τg_desired + G(Θ), so the
// actuators supply G and the net torque on the joint is the requested τg_desired.
//
// The thesis writes τ_desired = τg_desired − G(Θ) (§4.3.2; the same − G(Θ) ends Eq. 4.3 and
// Eq. 4.4) with its G the torque gravity exerts on the links, i.e. G_thesis = −G: the same physics,
// the opposite sign. A caller whose model gives the torque gravity exerts converts with
// gravityFromExertedTorque().
namespace domo::actuation {

/// τ_desired = τg_desired + G(Θ) (§4.3.2; the thesis's τg_desired − G_thesis(Θ)), per joint.
constexpr double gravityCompensatedTorque(double tau_g_desired, double gravity_torque) noexcept {
  return tau_g_desired + gravity_torque;
}

/// Converts the torque gravity exerts on a joint (the thesis's G) to the holding torque G this
/// layer takes.
constexpr double gravityFromExertedTorque(double exerted_torque) noexcept { return -exerted_torque; }

}  // namespace domo::actuation

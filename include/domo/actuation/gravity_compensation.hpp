#pragma once
// Gravity-compensated joint torque (thesis §4.3.2, "2. Gravity compensated joint torque").
//
// Sign convention (used everywhere in domo::actuation): G(Θ) is the joint torque that gravity
// exerts on the links at Θ — the generalised gravity force on the right-hand side of
// M(Θ)Θ̈ = τ + G(Θ). An arm held out horizontally has G pulling it down. The controller commands
// τ_desired = τg_desired − G(Θ), so the actuators supply −G(Θ) and the net joint torque is the
// requested τg_desired. A model written as τ = M(Θ)Θ̈ + g(Θ) (g = the torque needed to hold the
// arm) has G = −g: pass gravityFromHoldingTorque(g).
namespace domo::actuation {

/// τ_desired = τg_desired − G(Θ) (§4.3.2), per joint; G is the torque gravity exerts.
constexpr double gravityCompensatedTorque(double tau_g_desired, double gravity_torque) noexcept {
  return tau_g_desired - gravity_torque;
}

/// Converts a holding torque g(Θ) (τ = MΘ̈ + g convention) to the G(Θ) this layer takes.
constexpr double gravityFromHoldingTorque(double holding_torque) noexcept { return -holding_torque; }

}  // namespace domo::actuation

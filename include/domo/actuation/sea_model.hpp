#pragma once
// Series elastic actuator model (thesis §4.2, Fig. 4-3, Fig. 4-4, Eq. 4.1).
//
// Each SEA is described in its own linear coordinate x (m) at the spring: a motor of rotor inertia
// I_motor drives the spring through a transmission of ratio N (motor shaft radians per metre of
// actuator travel; for the arm's ballscrew N = 2π / pitch), and the spring of stiffness Ks drives
// the joint through a cable hub (or, in the hand, a lever) of radius r. So
//
//   spring force   F = Ks (x_motor − x_load)        (Hooke's law f = −Ks x of §4.2, as a tension)
//   joint torque   τ = r F,   joint angle θ = x_load / r,   joint stiffness k_θ = Ks r²
//   reflected motor mass at the spring  M = N² I_motor  (joint inertia  N² I_motor r²)
//
// The hand SEA of Fig. 4-3 (spring between motor housing and chassis) has the same transfer
// function ("the series ordering of the spring and motor does not affect the physical transfer
// function", §4.2.2), so it uses the same model with its own Ks, N and r.
#include <cmath>
#include <complex>

namespace domo::actuation {

/// Physical parameters of one SEA. Defaults: the arm SEA (§4.2.1); the rest are ours (docs/actuation.md).
struct SeaParams {
  double spring_stiffness = 91.0e3;  // Ks [N/m] spring stiffness; arm 91 kN/m, hand 21 kN/m (§4.2.1)
  // I_motor [kg m²] rotor + screw inertia at the motor shaft (ours: N² I = 12 kg, the Mrotor of Fig. 4-13)
  double motor_inertia = 6.84e-7;
  // N [rad/m] motor shaft angle per metre of actuator travel (ballscrew pitch 1.5 mm, §4.2.1)
  double gear_ratio = 2.0 * M_PI / 1.5e-3;
  double motor_damping = 0.0;  // b [N m s/rad] viscous friction at the motor shaft (ours; 0 = Eq. 4.1 exactly)
  double lever_arm = 0.03;     // r [m] cable hub radius mapping the linear SEA to its joint (ours)
  double max_force = 800.0;    // [N] actuator stall force at the spring (§4.2.1: ≈ 800 N for the arm)
};

/// Force-loop gains of Eq. 4.2, in the actuator's force units: F_motor = Kff F_d + Kfp E_f + Kfd Ė_f.
struct ForceGains {
  double kfp = 3.0;    // Kfp [-] proportional gain on the force error E_f (ours; thesis gives none)
  double kfd = 0.032;  // Kfd [s] derivative gain on Ė_f (ours: ζ ≈ 0.7 on the arm SEA with a fixed load)
  // Kff [-] feedforward of F_desired (ours; 0 = Eq. 4.2 as printed, which leaves a static error 1/(1+Kfp))
  double kff = 1.0;
  double derivative_cutoff_hz = 200.0;  // [Hz] first-order low-pass on Ė_f (ours; 0 = raw finite difference)
};

/// The SEA model: spring force, joint-space conversions and the output impedance of Eq. 4.1.
class SeaModel {
 public:
  SeaModel() = default;
  explicit SeaModel(const SeaParams& p) noexcept : p_(p) {}

  const SeaParams& params() const noexcept { return p_; }

  /// Spring tension for motor and load positions [m] (§4.2, f = −Ks x).
  double springForce(double x_motor, double x_load) const noexcept { return p_.spring_stiffness * (x_motor - x_load); }
  /// Rotational stiffness the spring gives the joint [N m/rad]: Ks r².
  double jointStiffness() const noexcept { return p_.spring_stiffness * p_.lever_arm * p_.lever_arm; }
  /// Motor inertia reflected to the spring [kg]: N² I_motor.
  double reflectedMass() const noexcept { return p_.gear_ratio * p_.gear_ratio * p_.motor_inertia; }
  /// Motor inertia reflected to the joint [kg m²]: N² I_motor r².
  double reflectedJointInertia() const noexcept { return reflectedMass() * p_.lever_arm * p_.lever_arm; }
  /// Motor viscous friction reflected to the spring [N s/m]: N² b.
  double reflectedDamping() const noexcept { return p_.gear_ratio * p_.gear_ratio * p_.motor_damping; }

  double torqueToForce(double joint_torque) const noexcept { return joint_torque / p_.lever_arm; }
  double forceToTorque(double force) const noexcept { return force * p_.lever_arm; }
  /// Motor shaft torque [N m] that produces an actuator force [N] through the transmission.
  double motorShaftTorque(double force) const noexcept { return force / p_.gear_ratio; }
  /// Maximum joint torque [N m]: r · max force.
  double maxJointTorque() const noexcept { return p_.lever_arm * p_.max_force; }

  /// N·D(s) of Eq. 4.1 for the force loop of Eq. 4.2: Kfp + Kfd s (times the derivative filter
  /// ωc / (s + ωc) when one is set). Eq. 4.1's D(s) maps force error to motor torque; with
  /// F_motor = N τ_motor, N·D(s) is the dimensionless loop gain Kfp + Kfd s.
  static std::complex<double> loopGain(const ForceGains& g, std::complex<double> s) noexcept {
    std::complex<double> d = g.kfd * s;
    if (g.derivative_cutoff_hz > 0.0) {
      const double wc = 2.0 * M_PI * g.derivative_cutoff_hz;
      d *= wc / (s + wc);
    }
    return g.kfp + d;
  }

  /// Output impedance F_load(s) / X_load(s) of Eq. 4.1 (Zinn et al. 2002): the force needed to move
  /// the load by X_load with F_desired = 0,
  ///   Z(s) = (s² N² I + s N² b) Ks / (s² N² I + s N² b + Ks (1 + N D(s))),
  /// which is Eq. 4.1 when the motor damping b is 0. The feedforward Kff does not enter (F_desired = 0).
  std::complex<double> outputImpedance(const ForceGains& g, std::complex<double> s) const noexcept {
    const std::complex<double> motor = s * s * reflectedMass() + s * reflectedDamping();
    return motor * p_.spring_stiffness / (motor + p_.spring_stiffness * (1.0 + loopGain(g, s)));
  }
  /// Eq. 4.1 at a real frequency f [Hz] (s = j 2π f).
  std::complex<double> outputImpedanceAt(const ForceGains& g, double frequency_hz) const noexcept {
    return outputImpedance(g, std::complex<double>(0.0, 2.0 * M_PI * frequency_hz));
  }

 private:
  SeaParams p_;
};

}  // namespace domo::actuation

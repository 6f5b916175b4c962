#pragma once
// The Head Injury Criterion for a compliant manipulator (thesis §4.6.1, Fig. 4-13; the modified
// form of Bicchi and Tonietti 2004):
//
//   HIC = 2 (2/π)^{3/2} (Kcov / Moper)^{3/4} (Mrob / (Mrob + Moper))^{7/4} v^{5/2}
//   Mrob = Mlink + Ks / (Ks + γ) Mrot
//
// Kcov: stiffness of the arm covering, Moper: mass of the operator's head, v: the end-effector
// speed at impact, Ks: drivetrain (SEA spring) stiffness, γ: the rigid joint stiffness, Mrot and
// Mlink: rotor and link mass. A stiff drivetrain ("non-SEA") is Ks = ∞, i.e. Mrob = Mlink + Mrot.
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace domo::safety {

namespace detail {
// Throws std::invalid_argument "<function>: <name> = <value> must be <rule>".
[[noreturn]] inline void badHicInput(const char* function, const char* name, double value, const char* rule) {
  throw std::invalid_argument(std::string(function) + ": " + name + " = " + std::to_string(value) + " must be " + rule);
}
inline void requirePositive(const char* function, const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) badHicInput(function, name, v, "finite and > 0");
}
inline void requireNonNegative(const char* function, const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) badHicInput(function, name, v, "finite and >= 0");
}
}  // namespace detail

/// Parameters of one manipulator configuration. Defaults: Domo, Fig. 4-13 caption.
struct HicParams {
  double covering_stiffness = 25.0e3;  // Kcov [N/m] stiffness of the arm covering
  double operator_mass = 4.0;          // Moper [kg] mass of the operator's head
  double drive_stiffness = 120.0e3;    // Ks [N/m] drivetrain stiffness (+inf: stiff drive, "non-SEA")
  double joint_stiffness = 3000.0e3;   // γ [N/m] rigid joint stiffness
  double rotor_mass = 12.0;            // Mrot [kg] reflected rotor mass
  double link_mass = 2.8;              // Mlink [kg] link mass (Domo's cable drive; 4.6 kg without)
  double robot_mass_override = 0.0;    // [kg] if > 0, Mrob directly (e.g. Puma 560 ≈ 25 kg) and the
                                       // Ks, γ, Mrot, Mlink fields are not used; 0: not used

  /// Throws std::invalid_argument naming the field: Kcov, Moper, γ finite and > 0; Ks > 0 (may be
  /// +inf); Mrot, Mlink finite and >= 0; the override 0 or finite and > 0 (NaN is an error, not
  /// "unused").
  void validate() const {
    detail::requirePositive("HicParams", "covering_stiffness", covering_stiffness);
    detail::requirePositive("HicParams", "operator_mass", operator_mass);
    if (robot_mass_override != 0.0) {
      detail::requirePositive("HicParams", "robot_mass_override", robot_mass_override);
      return;
    }
    if (!(drive_stiffness > 0.0)) detail::badHicInput("HicParams", "drive_stiffness", drive_stiffness, "> 0 (or +inf)");
    detail::requirePositive("HicParams", "joint_stiffness", joint_stiffness);
    detail::requireNonNegative("HicParams", "rotor_mass", rotor_mass);
    detail::requireNonNegative("HicParams", "link_mass", link_mass);
    if (!(link_mass + rotor_mass > 0.0))
      detail::badHicInput("HicParams", "link_mass + rotor_mass", link_mass + rotor_mass, "> 0");
  }
};

// Every function below throws std::invalid_argument, naming the argument, for a negative, zero
// (where the formula needs > 0) or non-finite input; it returns NaN only where documented (no
// solution exists for valid inputs).

/// Ks / (Ks + γ): the fraction of the rotor mass the drivetrain couples to the link (1 when Ks = ∞).
inline double rotorCoupling(double drive_stiffness, double joint_stiffness) {
  if (!(drive_stiffness >= 0.0))
    detail::badHicInput("rotorCoupling", "drive_stiffness", drive_stiffness, ">= 0 (or +inf)");
  detail::requirePositive("rotorCoupling", "joint_stiffness", joint_stiffness);
  if (std::isinf(drive_stiffness)) return 1.0;
  return drive_stiffness / (drive_stiffness + joint_stiffness);
}

/// Mrob = Mlink + Ks/(Ks + γ) Mrot (§4.6.1), or the override. Validates p (HicParams::validate()).
inline double effectiveRobotMass(const HicParams& p) {
  p.validate();
  if (p.robot_mass_override > 0.0) return p.robot_mass_override;
  return p.link_mass + rotorCoupling(p.drive_stiffness, p.joint_stiffness) * p.rotor_mass;
}

/// 2 (2/π)^{3/2} (Kcov/Moper)^{3/4}: the HIC per v^{5/2} of an infinitely heavy robot.
inline double hicScale(double covering_stiffness, double operator_mass) {
  detail::requirePositive("hicScale", "covering_stiffness", covering_stiffness);
  detail::requirePositive("hicScale", "operator_mass", operator_mass);
  return 2.0 * std::pow(2.0 / M_PI, 1.5) * std::pow(covering_stiffness / operator_mass, 0.75);
}

/// HIC / v^{5/2}: everything in the formula except the speed.
inline double hicPerSpeed(double robot_mass, double covering_stiffness, double operator_mass) {
  detail::requirePositive("hicPerSpeed", "robot_mass", robot_mass);
  return hicScale(covering_stiffness, operator_mass) * std::pow(robot_mass / (robot_mass + operator_mass), 1.75);
}

/// HIC at impact speed v [m/s] (§4.6.1); v finite and >= 0.
inline double headInjuryCriterion(double robot_mass, double covering_stiffness, double operator_mass, double speed) {
  detail::requireNonNegative("headInjuryCriterion", "speed", speed);
  return hicPerSpeed(robot_mass, covering_stiffness, operator_mass) * std::pow(speed, 2.5);
}
inline double headInjuryCriterion(const HicParams& p, double speed) {
  return headInjuryCriterion(effectiveRobotMass(p), p.covering_stiffness, p.operator_mass, speed);
}

/// The inverse: the impact speed [m/s] that gives a target HIC (finite, >= 0), v = (HIC / c(Mrob))^{2/5}.
inline double speedForHic(double robot_mass, double covering_stiffness, double operator_mass, double target_hic) {
  detail::requireNonNegative("speedForHic", "target_hic", target_hic);
  return std::pow(target_hic / hicPerSpeed(robot_mass, covering_stiffness, operator_mass), 0.4);
}
inline double speedForHic(const HicParams& p, double target_hic) {
  return speedForHic(effectiveRobotMass(p), p.covering_stiffness, p.operator_mass, target_hic);
}

/// The robot mass Mrob that gives a target HIC at a speed (closed form); NaN when no finite mass
/// can (the target is 0 or at or above the Mrob → ∞ limit). Used to say what a reported figure implies.
inline double robotMassForHic(double covering_stiffness, double operator_mass, double speed, double target_hic) {
  detail::requirePositive("robotMassForHic", "speed", speed);
  detail::requireNonNegative("robotMassForHic", "target_hic", target_hic);
  // (Mrob/(Mrob+Moper))^{7/4} = q  ⇒  Mrob = Moper q^{4/7} / (1 − q^{4/7}).
  const double q = target_hic / (hicScale(covering_stiffness, operator_mass) * std::pow(speed, 2.5));
  if (!(q > 0.0) || q >= 1.0) return std::numeric_limits<double>::quiet_NaN();
  const double ratio = std::pow(q, 1.0 / 1.75);
  return operator_mass * ratio / (1.0 - ratio);
}

/// The drivetrain stiffness Ks that gives a robot mass, given Mlink, Mrot and γ:
/// Ks/(Ks+γ) = (Mrob − Mlink)/Mrot. NaN when Mrob is outside [Mlink, Mlink + Mrot).
inline double driveStiffnessForMass(double robot_mass, double link_mass, double rotor_mass, double joint_stiffness) {
  detail::requirePositive("driveStiffnessForMass", "robot_mass", robot_mass);
  detail::requireNonNegative("driveStiffnessForMass", "link_mass", link_mass);
  detail::requirePositive("driveStiffnessForMass", "rotor_mass", rotor_mass);
  detail::requirePositive("driveStiffnessForMass", "joint_stiffness", joint_stiffness);
  const double f = (robot_mass - link_mass) / rotor_mass;
  if (!(f >= 0.0) || f >= 1.0) return std::numeric_limits<double>::quiet_NaN();
  return joint_stiffness * f / (1.0 - f);
}

/// One named configuration of Fig. 4-13.
struct HicConfiguration {
  std::string_view name;
  HicParams params;
  double thesis_hic_at_1ms;   // the thesis's HIC at v = 1 m/s (Fig. 4-13 table)
  double thesis_vmax_hic100;  // the thesis's vmax [m/s] for HIC = 100 (Fig. 4-13 table)
};

/// The five configurations of Fig. 4-13 with the caption's parameters. "non-SEA" is read as a stiff
/// drivetrain, Ks = ∞ (the whole rotor mass couples to the link); "non-cable-drive" has
/// Mlink = 4.6 kg; the Puma 560 has Mrob ≈ 25 kg directly (Zinn et al. 2004).
inline std::array<HicConfiguration, 5> fig413Configurations() {
  const double inf = std::numeric_limits<double>::infinity();
  HicParams domo;  // the defaults: Ks 120 kN/m, γ 3000 kN/m, Kcov 25 kN/m, Moper 4 kg, Mrot 12 kg, Mlink 2.8 kg
  HicParams non_cable = domo;
  non_cable.link_mass = 4.6;
  HicParams non_sea = domo;
  non_sea.drive_stiffness = inf;
  HicParams non_cable_non_sea = non_cable;
  non_cable_non_sea.drive_stiffness = inf;
  HicParams puma = domo;
  puma.robot_mass_override = 25.0;
  return {{
      {"Domo", domo, 167.0, 0.84},
      {"Domo, non-cable-drive", non_cable, 238.0, 0.70},
      {"Domo, non-SEA", non_sea, 469.0, 0.53},
      {"Domo, non-cable-drive, non-SEA", non_cable_non_sea, 489.0, 0.52},
      {"Puma 560", puma, 550.0, 0.50},
  }};
}

}  // namespace domo::safety

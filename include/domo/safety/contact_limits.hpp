#pragma once
// The transient-contact limits of ISO/TS 15066:2016 (Annex A, power and force limiting) for the
// body regions a hand-over robot can touch, and what they mean for a robot of a given effective
// mass (docs/safety.md, "ISO/TS 15066"): the body model of Table A.3 (effective mass m_H and
// spring constant k of each region), the quasi-static force limits of Table A.2, transient contact
// at twice those forces, and the two-body impact model of Annex A.3:
//
//   μ = (1/m_H + 1/m_R)^{-1}            the reduced mass of the contact
//   F = v √(μ k)                         the peak force of a transient contact at speed v
//   v_max = F_T / √(μ k)                 the speed at which F reaches the transient limit F_T
//   E = F² / (2k) = ½ μ v²               the energy the contact transfers
//
// m_R is the robot's effective mass at the contact; with an arm covering of stiffness Kcov in
// series with the body region, k becomes (1/k + 1/Kcov)^{-1} (ours: the HIC model's covering,
// §4.6.1, applied the same way to the body).
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "domo/safety/hic.hpp"

namespace domo::safety {

/// One body region of ISO/TS 15066 Annex A.
struct BodyRegion {
  std::string_view name;
  double effective_mass;      // m_H [kg], Table A.3
  double spring_constant;     // k [N/m], Table A.3
  double quasi_static_force;  // [N], Table A.2
  bool transient_allowed;     // false for the skull, forehead and face: contact must be prevented
  double transientForce() const noexcept { return 2.0 * quasi_static_force; }  // Annex A.3.2: 2× quasi-static
};

/// The regions of Tables A.2 and A.3 (the ones the arms can reach on a standing or seated person).
inline constexpr std::array<BodyRegion, 12> kBodyRegions = {{
    {"skull and forehead", 4.4, 150.0e3, 130.0, false},
    {"face", 4.4, 75.0e3, 65.0, false},
    {"neck", 1.2, 50.0e3, 150.0, true},
    {"back and shoulders", 40.0, 35.0e3, 210.0, true},
    {"chest", 40.0, 25.0e3, 140.0, true},
    {"abdomen", 40.0, 10.0e3, 110.0, true},
    {"pelvis", 40.0, 25.0e3, 180.0, true},
    {"upper arms and elbows", 3.0, 30.0e3, 150.0, true},
    {"lower arms and wrists", 2.0, 40.0e3, 160.0, true},
    {"hands and fingers", 0.6, 75.0e3, 140.0, true},
    {"thighs and knees", 75.0, 50.0e3, 220.0, true},
    {"lower legs", 75.0, 60.0e3, 130.0, true},
}};

/// The region called `name` (as in kBodyRegions); throws std::invalid_argument listing the names.
inline const BodyRegion& bodyRegion(std::string_view name) {
  std::string names;
  for (const BodyRegion& r : kBodyRegions) {
    if (r.name == name) return r;
    names += (names.empty() ? "" : ", ") + std::string(r.name);
  }
  throw std::invalid_argument("bodyRegion: unknown region '" + std::string(name) + "' (one of: " + names + ")");
}

/// μ = (1/m_H + 1/m_R)^{-1} [kg]. Throws std::invalid_argument for masses not finite and > 0.
inline double reducedMass(double body_mass, double robot_mass) {
  detail::requirePositive("reducedMass", "body_mass", body_mass);
  detail::requirePositive("reducedMass", "robot_mass", robot_mass);
  return 1.0 / (1.0 / body_mass + 1.0 / robot_mass);
}

/// The region's k in series with a covering of stiffness `covering` [N/m] (+inf: no covering).
inline double contactStiffness(const BodyRegion& r, double covering = INFINITY) {
  detail::requirePositive("contactStiffness", "spring_constant", r.spring_constant);
  if (!(covering > 0.0)) detail::badHicInput("contactStiffness", "covering", covering, "> 0 (or +inf)");
  if (std::isinf(covering)) return r.spring_constant;
  return 1.0 / (1.0 / r.spring_constant + 1.0 / covering);
}

/// F = v √(μ k): the peak force [N] of a transient contact at relative speed v [m/s] (Annex A.3).
inline double transientContactForce(const BodyRegion& r, double robot_mass, double speed, double covering = INFINITY) {
  detail::requireNonNegative("transientContactForce", "speed", speed);
  return speed * std::sqrt(reducedMass(r.effective_mass, robot_mass) * contactStiffness(r, covering));
}

/// v_max = F_T / √(μ k) [m/s]: the speed at which the contact reaches the transient force limit;
/// NaN for a region where transient contact is not allowed (the head: no speed is permitted).
inline double transientSpeedLimit(const BodyRegion& r, double robot_mass, double covering = INFINITY) {
  const double root = std::sqrt(reducedMass(r.effective_mass, robot_mass) * contactStiffness(r, covering));
  if (!r.transient_allowed) return NAN;
  return r.transientForce() / root;
}

/// E = ½ μ v² [J]: the energy a contact at speed v transfers (Annex A.3, Eq. A.5's left side).
inline double transferredEnergy(const BodyRegion& r, double robot_mass, double speed) {
  detail::requireNonNegative("transferredEnergy", "speed", speed);
  return 0.5 * reducedMass(r.effective_mass, robot_mass) * speed * speed;
}

/// The energy limit F_T² / (2k) [J] of a region (Annex A.3, Eq. A.5's right side); NaN where
/// transient contact is not allowed.
inline double transientEnergyLimit(const BodyRegion& r, double covering = INFINITY) {
  const double k = contactStiffness(r, covering);
  if (!r.transient_allowed) return NAN;
  return r.transientForce() * r.transientForce() / (2.0 * k);
}

}  // namespace domo::safety

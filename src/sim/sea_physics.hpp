#pragma once
// The physical layer of the SEA joints (thesis §4.2, Fig. 4-4), integrated in code at the physics
// rate next to MuJoCo's links: for each SEA a motor (angle, velocity, reflected inertia N² I r²,
// viscous and Coulomb friction) in joint-equivalent coordinates, and the spring torque
// k (θ_motor − θ_joint) with k = Ks r² that is applied to the MuJoCo joint. Semi-implicit Euler,
// the scheme MuJoCo uses for the links; viscous friction is implicit and Coulomb friction is a
// velocity clamp, both unconditionally stable. Allocation-free after construction.
#include <array>
#include <cmath>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/sim/sim_params.hpp"

namespace domo::sim::detail {

struct SeaJoint {
  bool is_sea = false;
  double stiffness = 0.0;  // k = Ks r² [N m/rad]
  double inertia = 0.0;    // N² I r² [kg m²]
  double viscous = 0.0;    // [N m s/rad] joint-equivalent viscous friction
  double coulomb = 0.0;    // [N m] joint-equivalent Coulomb friction
  double angle = 0.0;      // θ_motor = x_motor / r [rad]
  double velocity = 0.0;   // [rad/s]
};

class SeaPhysics {
 public:
  SeaPhysics(const actuation::JointControllerParams& params, const DriveFriction& friction) {
    for (std::size_t i = 0; i < body::kJointCount; ++i) {
      const actuation::JointParams& p = params.joints[i];
      SeaJoint& s = joints_[i];
      s.is_sea = p.is_sea;
      if (!p.is_sea) continue;
      const actuation::SeaModel model(p.sea);
      const double r = p.sea.lever_arm;
      const bool hand = body::isHand(static_cast<body::Joint>(i));
      s.stiffness = model.jointStiffness();
      s.inertia = model.reflectedJointInertia();
      s.viscous = model.reflectedDamping() * r * r + (hand ? friction.hand_viscous : friction.arm_viscous) * r * r;
      s.coulomb = (hand ? friction.hand_coulomb_force : friction.arm_coulomb_force) * r;
    }
  }

  /// Places a motor so that its spring holds `spring_torque` at joint angle q, at rest.
  void place(std::size_t j, double q, double spring_torque) noexcept {
    SeaJoint& s = joints_[j];
    if (!s.is_sea) return;
    s.angle = q + spring_torque / s.stiffness;
    s.velocity = 0.0;
  }

  /// Spring torque k (θ_motor − θ) [N m] (0 for stiff joints).
  double springTorque(std::size_t j, double q) const noexcept {
    const SeaJoint& s = joints_[j];
    return s.is_sea ? s.stiffness * (s.angle - q) : 0.0;
  }

  /// Integrates one motor over dt with motor command tau_m [N m, joint-equivalent] against the
  /// spring torque tau_s.
  void integrate(std::size_t j, double tau_m, double tau_s, double dt) noexcept {
    SeaJoint& s = joints_[j];
    if (!s.is_sea) return;
    // Implicit viscous friction: ω' = (ω + dt (τm − τs)/J) / (1 + dt b/J).
    double w = (s.velocity + dt * (tau_m - tau_s) / s.inertia) / (1.0 + dt * s.viscous / s.inertia);
    // Coulomb friction as a clamp: it can stop the motor within the step but never reverse it.
    const double dw = dt * s.coulomb / s.inertia;
    if (std::abs(w) <= dw) {
      w = 0.0;
    } else {
      w -= std::copysign(dw, w);
    }
    s.velocity = w;
    s.angle += dt * w;
  }

  const SeaJoint& joint(std::size_t j) const noexcept { return joints_[j]; }

 private:
  std::array<SeaJoint, body::kJointCount> joints_{};
};

}  // namespace domo::sim::detail

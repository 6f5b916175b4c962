#pragma once
// A one-joint SEA test rig: motor inertia with viscous and Coulomb friction, the series spring
// Ks r², and a link with inertia, gravity and joint friction, integrated with a small fixed step
// (semi-implicit Euler) between 1 kHz controller ticks. Joint-equivalent coordinates: the motor
// angle q_m = x_motor / r, the spring torque k (q_m − q) with k = Ks r², the motor inertia
// N² I_motor r², the motor command r F_motor.
#include <cmath>

#include "domo/actuation/joint_controller.hpp"
#include "domo/actuation/sea_model.hpp"

namespace domo::actuation::test {

struct RigParams {
  double link_inertia = 0.08;        // [kg m²] link inertia about the joint
  double gravity_moment = 3.2;       // m g l_c [N m]: gravity exerts G(q) = −m g l_c sin q (q = 0 hangs down)
  double link_damping = 0.05;        // [N m s/rad] viscous joint friction
  double link_coulomb = 0.05;        // [N m] Coulomb joint friction
  double motor_coulomb_force = 5.0;  // [N] Coulomb friction of the drive at the spring
  double substep = 1e-4;             // [s] integration step
};

class SeaRig {
 public:
  SeaRig(const SeaParams& sea, const RigParams& rig) : sea_(sea), rig_(rig) {
    k_ = model().jointStiffness();
    motor_inertia_ = model().reflectedJointInertia();
    motor_damping_ = model().reflectedDamping() * sea.lever_arm * sea.lever_arm;
  }

  SeaModel model() const { return SeaModel(sea_); }

  /// Places the link at q at rest with the spring holding it against gravity (or against nothing).
  void place(double q, bool spring_holds_gravity = true) {
    q_ = q;
    qd_ = 0.0;
    qm_ = q + (spring_holds_gravity ? -gravity(q) / k_ : 0.0);
    qdm_ = 0.0;
  }
  /// Locks the link at q (infinite inertia); unlock() frees it.
  void lock(double q) {
    locked_ = true;
    q_ = q;
    qd_ = 0.0;
  }
  void unlock() { locked_ = false; }

  /// The torque gravity exerts on the link (−m g l_c sin q; the thesis's G).
  double gravity(double q) const { return -rig_.gravity_moment * std::sin(q); }
  double gravity() const { return gravity(q_); }
  /// G(q) in libdomo's convention (gravity_compensation.hpp): the torque that holds the link.
  double holdingTorque() const { return -gravity(q_); }

  JointMeasurement measure() const { return JointMeasurement{q_, qd_, springTorque()}; }
  double springTorque() const { return k_ * (qm_ - q_); }
  double springForce() const { return springTorque() / sea_.lever_arm; }
  double angle() const { return q_; }
  double velocity() const { return qd_; }

  /// Advances duration [s] with a constant motor command [N m, joint-equivalent] and an external
  /// torque on the link [N m].
  void advance(double motor_command, double duration, double external_torque = 0.0) {
    const int n = static_cast<int>(std::lround(duration / rig_.substep));
    const double h = rig_.substep;
    const double motor_coulomb = rig_.motor_coulomb_force * sea_.lever_arm;
    for (int i = 0; i < n; ++i) {
      const double spring = k_ * (qm_ - q_);
      const double motor_friction = motor_damping_ * qdm_ + motor_coulomb * smoothSign(qdm_);
      qdm_ += h * (motor_command - spring - motor_friction) / motor_inertia_;
      qm_ += h * qdm_;
      if (!locked_) {
        const double link_friction = rig_.link_damping * qd_ + rig_.link_coulomb * smoothSign(qd_);
        qd_ += h * (spring + gravity(q_) - link_friction + external_torque) / rig_.link_inertia;
        q_ += h * qd_;
      }
    }
  }

 private:
  static double smoothSign(double v) { return std::tanh(v / 1e-3); }

  SeaParams sea_;
  RigParams rig_;
  double k_ = 0.0;
  double motor_inertia_ = 0.0;
  double motor_damping_ = 0.0;
  double q_ = 0.0, qd_ = 0.0, qm_ = 0.0, qdm_ = 0.0;
  bool locked_ = false;
};

/// Runs one joint's controller (the same stepJoint the 29-joint controller runs) on the rig.
class RigLoop {
 public:
  RigLoop(const JointParams& params, SeaRig& rig, double dt = 1e-3)
      : params_(params),
        rig_(rig),
        dt_(dt),
        angle_(params.angle, params.max_speed, dt),
        force_(params.force, dt, params.sea.max_force) {}

  /// One 1 kHz tick: controller step on the current measurement, then the rig advances dt.
  JointOutput tick(const JointCommand& cmd, double external_torque = 0.0, bool compensate_gravity = true) {
    const double g = compensate_gravity ? rig_.holdingTorque() : 0.0;
    const JointOutput out = stepJoint(params_, cmd, rig_.measure(), g, angle_, force_, last_gravity_);
    rig_.advance(out.motor_command, dt_, external_torque);
    return out;
  }
  const JointAngleController& angleController() const { return angle_; }

 private:
  JointParams params_;
  SeaRig& rig_;
  double dt_;
  JointAngleController angle_;
  SeaForceLoop force_;
  double last_gravity_ = 0.0;
};

}  // namespace domo::actuation::test

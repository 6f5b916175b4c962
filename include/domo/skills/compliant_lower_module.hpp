#pragma once
// CompliantLower as a Slate module on one arm (thesis §7.4, Appendix A 8: "Lowers the hand through force
// control"; its user here is SwitchHands, §10.1: "CompliantLowerL brings the left hand down onto the
// object"). The controller is control::CompliantLower (Kps = 0 with τ_bias = Jᵀ[0, 0, −f_z, 0, 0, 0]ᵀ);
// unlike SurfacePlace's lowering at Kps = 0 (docs/surface.md: the held load fed forward, damped), the arm
// here also follows a target descending at `speed` at low stiffness, so that the unmodelled hand does not
// swing. Every time it takes the arm it starts from the
// measured posture; the descent is measured by forward kinematics of the measured joints. Status on
// "CompliantLower.<side>.Status" (MotorStatus: moving while lowering, failed past max_descent) and
// "CompliantLower.<side>.Lower" (CompliantLowerStatus). A skill may name a point of {H} on
// "CompliantLower.<side>.Point" (ok: e.g. a held tool's tip x̂_t): the descending target then lowers that
// point straight down, the wrist angles and the swivel angle kept from the start (ours: ContainerInsert,
// whose utensil tip must go down into the opening rather than swing with the hand). Competes at fixed
// priority 0: acts only while a skill raises it. The tick never allocates.
#include "domo/control/compliant_lower.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/motor_module.hpp"

namespace domo::skills {

struct CompliantLowerModuleParams {
  control::CompliantLowerParams lower{};  // f_z, max_descent
  double speed = 0.04;                    // m/s of the descending target (ours)
  // Kps of the shoulder and elbow while lowering (ours: twice SurfacePlace's 0.2; under the 4 N bias the
  // empty hand drops faster than the target when the lowering starts: measured 0.25-0.48 m/s at 0.2,
  // ~0.27 m/s at 0.4)
  double arm_stiffness = 0.4;
  double wrist_stiffness = 0.4;  // Kps of the wrist while lowering (ours)
  double fixed_priority = 0.0;   // on the arm arbitrator: acts only when raised
  double stiffness_priority = 2.0;
  int period_ms = 10;
  void validate() const;
};

struct CompliantLowerStatus {
  control::CompliantLower::Phase phase = control::CompliantLower::Phase::idle;
  double descent = 0.0;        // m the hand is below where the lowering started
  double hand_speed_z = 0.0;   // m/s of the {H} origin, measured (positive up)
  Vec3 hand_W = Vec3::Zero();  // {H} origin
  double since = -1.0;         // process time the lowering started, s
};

class CompliantLowerModule final : public MotorModule {
 public:
  CompliantLowerModule(slate::Process& p, const BodyModules& body, body::Side side,
                       const CompliantLowerModuleParams& params = {});
  slate::Wire<CompliantLowerStatus>& lowerStatus() noexcept { return *lower_wire_; }
  /// The point of {H} to lower ("<name>.Point"; not ok: the {H} origin).
  slate::Wire<Stamped<Vec3>>& pointWire() noexcept { return *point_wire_; }
  const CompliantLowerModuleParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;

  CompliantLowerModuleParams params_;
  const kinematics::ArmKit& kit_;
  control::CompliantLower lower_;
  control::ArmStiffnessRequest stiffness_;
  slate::Writer<robot::ArmCommand> arm_;
  slate::Wire<CompliantLowerStatus>* lower_wire_ = nullptr;
  slate::Writer<CompliantLowerStatus> lower_out_;
  slate::Wire<Stamped<Vec3>>* point_wire_ = nullptr;
  slate::Reader<Stamped<Vec3>> point_;
  CompliantLowerStatus ls_;
  ArmVec start_q_ = ArmVec::Zero();
  Vec3 start_x_ = Vec3::Zero();
  double last_z_ = 0.0;
  double start_phi_ = 0.0;
  Vec3 point_H_ = Vec3::Zero();  // the lowered point ({H}); its start in {W}:
  Vec3 start_point_ = Vec3::Zero();
  bool lower_point_ = false;
};

}  // namespace domo::skills

#pragma once
// WatchHand (thesis Appendix A 38: "Servo the eye gaze to the hand"; §6.3.1: "a WatchHand module can
// direct the gaze to the robot's hand if it has the highest dynamic priority of all writers to the SES
// arbitrator"; §9.5.4: "WatchHand servos the eye gaze to the hand frame {H}").
//
// A head module for one arm. The gaze target is a point of the hand frame {H} (its origin by default)
// placed in {W} by forward kinematics of the measured arm joint angles (body model), and the head
// servos it to the image centre with the gaze controller of §4.5.2 (HeadController), as ShelfSeek and
// PersonSeek do — except that the command integrates the controller's joint velocities instead of
// adding one step to the measured angles (ours): looking down at the hand, the neck and head pitch
// carry the head's weight and sag behind any command that leads them by only θ̇·dt, so the gaze would
// stall; the integrated command leads the measured angle by at most max_lead. The image refinement the thesis's attention system allows (the motion model's hand
// prediction, §6.1) is not part of this module.
//
// Wiring: it competes on the Head arbitrator at a fixed priority below PersonSeek's (and ShelfSeek's),
// and acts only while some module raises it there (a skill's precondition: TipUse, SwitchHands,
// §9.5.4, §10): while it was raised in the last arbitration it requests the head and commands it;
// otherwise it releases the head and commands nothing. The tick never allocates, locks or throws.
#include <cstdint>

#include "domo/core/types.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

/// WatchHand's output ("WatchHand.<side>.Status").
struct WatchHandStatus {
  bool active = false;            // raised: commanding the head this cycle
  bool centred = false;           // the target projects within centre_tolerance of the right image centre (model)
  Vec3 target_W = Vec3::Zero();   // the gaze target: point_H of {H}, by forward kinematics of the measured arm
  Vec2 error_px = Vec2::Zero();   // its pixel in the right eye relative to the image centre (model), px
  std::uint64_t activations = 0;  // times it became active
};

struct WatchHandParams {
  int period_ms = 10;                       // ms
  double fixed_priority = 0.4;              // on the Head arbitrator: below ShelfSeek's 0.5 and PersonSeek's 1.0 (ours)
  Vec3 point_H = Vec3::Zero();              // m: the point of the hand watched, in {H} (the frame's origin)
  double centre_tolerance = 0.08;           // of the image width: "centred" (ours, as ShelfSeek)
  double head_stiffness = 1.0;              // Kps of the head joints
  double max_lead = 0.15;                   // rad: how far the integrated command may lead the measured angle (ours)
  kinematics::HeadControllerParams head{};  // the gaze controller (§4.5.2); image size of the eyes

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class WatchHand final : public slate::Module {
 public:
  /// `arm` (the watched arm's kit) must outlive the module. Throws std::invalid_argument for bad params.
  WatchHand(slate::Process& p, robot::RobotBridge& bridge, const kinematics::ArmKit& arm,
            const WatchHandParams& params = {});
  WatchHand(slate::Process&, robot::RobotBridge&, const kinematics::ArmKit&&, const WatchHandParams& = {}) = delete;

  slate::Wire<WatchHandStatus>& status() noexcept { return *status_wire_; }
  /// The point of {H} to watch ("<name>.Point"; ok and finite: it replaces params().point_H), written
  /// by the skill that raises WatchHand (TipUse watches the middle of the grasped object).
  slate::Wire<Stamped<Vec3>>& pointWire() noexcept { return *point_wire_; }
  const WatchHandStatus& lastStatus() const noexcept { return s_; }
  body::Side side() const noexcept { return side_; }
  const WatchHandParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;
  void idle() noexcept;

  WatchHandParams params_;
  robot::RobotBridge& bridge_;
  const body::ArmModel& arm_;
  body::Side side_;
  slate::Writer<robot::HeadCommand> head_;
  slate::Wire<WatchHandStatus>* status_wire_ = nullptr;
  slate::Writer<WatchHandStatus> status_;
  slate::Wire<Stamped<Vec3>>* point_wire_ = nullptr;
  slate::Reader<Stamped<Vec3>> point_;
  kinematics::HeadController controller_;
  WatchHandStatus s_;
  kinematics::HeadVec command_ = kinematics::HeadVec::Zero();  // the integrated head command
  kinematics::HeadVec lower_ = kinematics::HeadVec::Zero(), upper_ = kinematics::HeadVec::Zero();  // limits
};

}  // namespace domo::skills

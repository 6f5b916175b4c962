#pragma once
// The hand primitives, as Slate modules on one hand (thesis Appendix A):
//
//   GraspRelease.<side>  (14: "Opens the fingers on a hand") — the hand's default module: it always
//                        requests the hand at a fixed priority and holds the fingers open. A skill
//                        that gives an object away raises it above PowerGrasp (AssistedGive, §8.2).
//   PowerGrasp.<side>    (21: "Forms a power grasp with the hand") — force-controlled closing
//                        (hand_commands.hpp). Its fixed priority is below GraspRelease's: it closes
//                        when a skill raises it (AssistedGrasp's Control stage), and while GraspDetect
//                        signals a grasp it raises itself (hold_boost) so that the object stays held
//                        after the skill has finished, until a module raises GraspRelease higher; the
//                        hold outlasts a drop-out of GraspDetect shorter than hold_grace (an object
//                        shifting in the hand is not "still" for a moment).
//
// Status on "<name>.Status" (MotorStatus): PowerGrasp is arrived once the fingers have stopped
// closing, GraspRelease once they are open. The ticks never allocate.
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/hand_commands.hpp"
#include "domo/skills/motor_module.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct PowerGraspModuleParams {
  PowerGraspParams grasp{};     // the closing command
  double fixed_priority = 0.5;  // on the hand arbitrator: below GraspRelease
  double hold_boost = 1.0;      // raised by this while GraspDetect signals a grasp (keeps a held object)
  double hold_grace = 0.5;      // s: ... and for this long after it stopped signalling (ours)
  double still_speed = 0.3;     // rad/s: the fingers have stopped when |Σ knuckle velocities| is below this ...
  double still_time = 0.2;      // s: ... for this long
  int period_ms = 10;
};

class PowerGrasp final : public MotorModule {
 public:
  PowerGrasp(slate::Process& p, robot::RobotBridge& bridge, body::Side side, slate::Wire<GraspPercept>& grasp,
             const PowerGraspModuleParams& params = {});

 private:
  void update() noexcept;

  PowerGraspModuleParams params_;
  slate::Reader<GraspPercept> grasp_;
  slate::Writer<robot::HandCommand> hand_;
  slate::Raise hold_;  // itself on the hand while GraspDetect signals a grasp
  double still_since_ = -1.0;
  double grasped_at_ = -1.0;  // the last time GraspDetect signalled a grasp
};

struct GraspReleaseModuleParams {
  GraspReleaseParams release{};  // the opening command
  double fixed_priority = 1.0;   // on the hand arbitrator: the default hand module
  double open_angle = 0.3;       // rad: arrived when every knuckle is below this
  int period_ms = 10;
};

class GraspRelease final : public MotorModule {
 public:
  GraspRelease(slate::Process& p, robot::RobotBridge& bridge, body::Side side,
               const GraspReleaseModuleParams& params = {});

 private:
  void update() noexcept;

  GraspReleaseModuleParams params_;
  slate::Writer<robot::HandCommand> hand_;
};

}  // namespace domo::skills

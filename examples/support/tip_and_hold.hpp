#pragma once
// A stand-in for what SurfacePlace gets from the rest of the system in PuttingStuffAway (§10.3):
// the held object's tip (TipEstimate's role, thesis ch. 9) and a raised PowerGrasp that keeps the
// object in the hand until SurfacePlace takes over.
#include "domo/core/types.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/module.hpp"

namespace domo::examples {

/// Feeds SurfacePlace the object's tip while `tip_valid` and raises PowerGrasp's claim on the right
/// hand (priority 5) while `hold`, every 10 ms.
class TipAndHold final : public slate::Module {
 public:
  TipAndHold(slate::Process& p, robot::RobotBridge& bridge, skills::SurfacePlace& place,
             const skills::PowerGrasp& grasp);

  bool tip_valid = false;     // send tip_H to SurfacePlace
  bool hold = false;          // raise PowerGrasp on the right hand
  Vec3 tip_H = Vec3::Zero();  // the object's tip in the hand frame {H}, m

 private:
  slate::Raise grasp_;  // PowerGrasp on the right hand
  slate::Writer<skills::ObjectTip> tip_;
};

}  // namespace domo::examples

#include "support/tip_and_hold.hpp"

namespace domo::examples {

TipAndHold::TipAndHold(slate::Process& p, robot::RobotBridge& bridge, skills::SurfacePlace& place,
                       const skills::PowerGrasp& grasp)
    : Module(p, "TipAndHold"),
      grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the placed object")) {
  tip_ = writes(place.tipWire());
  addThread("feed", 10, [this] {
    if (tip_valid) tip_.write(skills::ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H}});
    if (hold) grasp_.raise();
  });
}

}  // namespace domo::examples

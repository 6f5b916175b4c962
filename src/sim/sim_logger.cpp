#include "sim_logger.hpp"

#include <nlohmann/json.hpp>

namespace domo::sim::detail {

std::string StateLogger::line() const {
  using nlohmann::json;
  const actuation::JointArray<actuation::JointMeasurement>& meas = physics_.measurements();
  const actuation::JointArray<actuation::JointOutput>& out = physics_.outputs();
  const World& world = physics_.world();
  json j;
  j["t"] = physics_.time();
  json joints = json::object();
  for (std::size_t k = 0; k < body::kJointCount; ++k) {
    const SeaJoint& s = physics_.sea().joint(k);
    json jj = json::array({meas[k].angle, meas[k].velocity, meas[k].spring_torque, s.is_sea ? s.angle : meas[k].angle,
                           out[k].motor_command});
    joints[std::string(body::kJointNames[k])] = jj;
  }
  j["joints"] = joints;  // [angle, velocity, spring torque, motor angle, motor command]
  json objects = json::object();
  for (const ObjectIds& o : world.objects()) {
    const mjtNum* q = world.d()->qpos + o.qpos;
    objects[o.name] = json::array({q[0], q[1], q[2], q[3], q[4], q[5], q[6]});
  }
  j["objects"] = objects;  // [x, y, z, qw, qx, qy, qz]
  const PersonModel& p = script_.person();
  const Vec3 head = p.headPosition();
  j["person"] = {{"action", p.currentName()},
                 {"head", {head.x(), head.y(), head.z()}},
                 {"right_hand", {p.handPosition(0).x(), p.handPosition(0).y(), p.handPosition(0).z()}},
                 {"left_hand", {p.handPosition(1).x(), p.handPosition(1).y(), p.handPosition(1).z()}},
                 {"holding",
                  {p.holdingObject(0) >= 0 ? p.objectName(p.holdingObject(0)) : "",
                   p.holdingObject(1) >= 0 ? p.objectName(p.holdingObject(1)) : ""}}};
  j["watchdog_expired"] = physics_.watchdogExpired();
  j["contacts"] = world.d()->ncon;
  j["constraints"] = world.d()->nefc;
  return j.dump();
}

}  // namespace domo::sim::detail

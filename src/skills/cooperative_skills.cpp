// The chapter 8 module graph on one process (Fig. 8-8).
#include "domo/skills/cooperative_skills.hpp"

#include <string>
#include <utility>

namespace domo::skills {

CooperativeSkills CooperativeSkills::declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& arm,
                                             LatestValue<PersonPercept>& percepts, CooperativeSkillsParams params) {
  const Vec3 origin = egoSphereOrigin(body.kit.model());
  params.person_detect.ses.origin_W = origin;
  params.person_seek.ses.origin_W = origin;
  params.reach.ses.origin_W = origin;
  const std::string S = arm.side == body::Side::right ? "Right" : "Left";

  CooperativeSkills s;
  s.pointAt(body, arm);
  s.reach_orientation = &p.wire<ReachOrientation>(S + "ReachOrientation");
  s.person_detect = &p.add<PersonDetect>(percepts, params.person_detect);
  s.person_seek = &p.add<PersonSeek>(body.bridge, s.person_detect->output(), body.kit.model(), params.person_seek);
  s.reach = &p.add<PersonReach>(body, arm.side, s.person_detect->output(), params.reach, s.reach_orientation);
  const HandOverModules m{arm, s.person_detect->output(), *s.person_seek, *s.reach};
  s.assisted_grasp = &p.add<AssistedGrasp>(m, params.assisted_grasp);
  s.assisted_give = &p.add<AssistedGive>(m, params.assisted_give);
  return s;
}

CooperativeSkills CooperativeSkills::declare(slate::Process& p, robot::RobotBridge& bridge,
                                             const kinematics::BodyKit& kit, LatestValue<PersonPercept>& percepts,
                                             CooperativeSkillsParams params) {
  const body::ArmModel& arm = kit.arm(params.side).arm();
  return declare(p, bridge, kit, percepts,
                 learning::ContactDetect::loadDefault(arm, params.primitives.contact_detector),
                 learning::GraspDetect::loadDefault(params.primitives.grasp_detector), std::move(params));
}

CooperativeSkills CooperativeSkills::declare(slate::Process& p, robot::RobotBridge& bridge,
                                             const kinematics::BodyKit& kit, LatestValue<PersonPercept>& percepts,
                                             learning::ContactDetect contact, learning::GraspDetect grasp,
                                             CooperativeSkillsParams params) {
  const BodyModules body = BodyModules::declare(p, bridge, kit, params.stiffness);
  const ArmPrimitives arm =
      ArmPrimitives::declare(p, body, params.side, std::move(contact), std::move(grasp), params.primitives);
  return declare(p, body, arm, percepts, std::move(params));
}

TaskRequest::TaskRequest(slate::Process& p, std::string name, slate::Arbitrator& task, const slate::Module& skill,
                         double increment, int period_ms)
    : Module(p, std::move(name)), request_(raises(task, skill, increment, "request the skill")) {
  addThread("request", period_ms, [this] {
    if (active_) request_.raise();  // the dynamic priority of §5.2.1, for this cycle
  });
}

}  // namespace domo::skills

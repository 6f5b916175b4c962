// The chapter 8 module graph on one process (Fig. 8-8).
#include "domo/skills/cooperative_skills.hpp"

#include <string>

#include "domo/body/kinematics.hpp"

namespace domo::skills {

Vec3 egoSphereOrigin(const body::RobotModel& model) {
  body::RobotData data(model);
  body::forwardKinematics(model, data, VecX::Zero(static_cast<Eigen::Index>(body::kJointCount)));
  return 0.5 * (body::framePose(model, data, "right_camera").translation() + body::framePose(model, data, "left_camera").translation());
}

CooperativeSkills CooperativeSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
                                             LatestValue<PersonPercept>& percepts, CooperativeSkillsParams params) {
  const body::ArmModel arm(model, params.side);
  return declare(p, bridge, model, percepts, learning::ContactDetect::loadDefault(arm, params.contact_detector),
                 learning::GraspDetect::loadDefault(params.grasp_detector), params);
}

CooperativeSkills CooperativeSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
                                             LatestValue<PersonPercept>& percepts, learning::ContactDetect contact,
                                             learning::GraspDetect grasp, CooperativeSkillsParams params) {
  const Vec3 origin = egoSphereOrigin(model);
  params.person_detect.ses.origin_W = origin;
  params.person_seek.ses.origin_W = origin;
  params.reach.ses.origin_W = origin;
  const body::Side side = params.side;
  const std::string S = side == body::Side::right ? "Right" : "Left";

  CooperativeSkills s;
  s.stiffness_wires = control::StiffnessWires::declare(p, params.stiffness);
  s.task = &p.arbitrator(S + "ArmTask");
  s.reach_orientation = &p.wire<ReachOrientation>(S + "ReachOrientation");
  s.stiffness_adapt = &p.add<control::StiffnessAdapt>(s.stiffness_wires, params.stiffness);
  ArmResources res{&bridge, s.stiffness_wires, &s.stiffness_adapt->output()};

  s.person_detect = &p.add<PersonDetect>(percepts, params.person_detect);
  s.person_seek = &p.add<PersonSeek>(bridge, s.person_detect->output(), model, params.person_seek);
  s.contact = &p.add<ContactDetect>(bridge, side, std::move(contact), s.stiffness_adapt->output(), params.contact);
  s.grasp = &p.add<GraspDetect>(bridge, side, std::move(grasp), params.grasp);
  s.retract = &p.add<RetractArm>(res, side, params.retract);
  s.reach = &p.add<PersonReach>(res, side, model, s.person_detect->output(), params.reach, s.reach_orientation);
  s.release = &p.add<GraspRelease>(bridge, side, params.release);
  s.power_grasp = &p.add<PowerGrasp>(bridge, side, s.grasp->output(), params.power_grasp);

  HandOverModules m;
  m.bridge = &bridge;
  m.side = side;
  m.task = s.task;
  m.stiffness = s.stiffness_wires;
  m.person = &s.person_detect->output();
  m.seek = s.person_seek;
  m.contact = s.contact;
  m.grasp = s.grasp;
  m.reach = s.reach;
  m.power_grasp = s.power_grasp;
  m.release = s.release;
  s.assisted_grasp = &p.add<AssistedGrasp>(m, params.assisted_grasp);
  s.assisted_give = &p.add<AssistedGive>(m, params.assisted_give);
  return s;
}

TaskRequest::TaskRequest(slate::Process& p, std::string name, slate::Arbitrator& task, const slate::Module& skill,
                         double increment, int period_ms)
    : Module(p, std::move(name)), task_(task), skill_(skill.id()), increment_(increment) {
  addThread("request", period_ms, [this] {
    if (active_) task_.adjust(skill_, increment_);  // the dynamic priority of §5.2.1, for this cycle
  });
}

}  // namespace domo::skills

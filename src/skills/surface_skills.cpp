// The surface skills' module graph (thesis §7.4-7.5, Fig. 7-6, Fig. 7-9).
#include "domo/skills/surface_skills.hpp"

#include <string>

namespace domo::skills {

SurfaceSkills SurfaceSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
                                     LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params) {
  const body::Side side = params.side;
  const std::string S = side == body::Side::right ? "Right" : "Left";
  params.shelf_seek.origin_W = egoSphereOrigin(model);
  const body::ArmModel arm(model, side);

  SurfaceSkills s;
  s.stiffness_wires = control::StiffnessWires::declare(p, params.stiffness);
  s.task = &p.arbitrator(S + "ArmTask");
  s.stiffness_adapt = &p.add<control::StiffnessAdapt>(s.stiffness_wires, params.stiffness);
  ArmResources res{&bridge, s.stiffness_wires, &s.stiffness_adapt->output()};
  s.shelf_detect = &p.add<ShelfDetect>(shelf, params.shelf_detect);
  s.shelf_seek = &p.add<ShelfSeek>(bridge, s.shelf_detect->output(), model, params.shelf_seek);
  s.contact = &p.add<ContactDetect>(bridge, side, learning::ContactDetect::loadDefault(arm, params.contact_detector),
                                    s.stiffness_adapt->output(), params.contact);
  s.grasp = &p.add<GraspDetect>(bridge, side, learning::GraspDetect::loadDefault(params.grasp_detector), params.grasp);
  s.retract = &p.add<RetractArm>(res, side, params.retract);
  s.release = &p.add<GraspRelease>(bridge, side, params.release);
  s.power_grasp = &p.add<PowerGrasp>(bridge, side, s.grasp->output(), params.power_grasp);

  SurfaceModules m;
  m.bridge = &bridge;
  m.side = side;
  m.task = s.task;
  m.stiffness = s.stiffness_wires;
  m.shelf = &s.shelf_detect->output();
  m.seek = s.shelf_seek;
  m.contact = s.contact;
  m.grasp = s.grasp;
  m.release = s.release;
  s.surface_test = &p.add<SurfaceTest>(m, model, params.surface_test);
  s.surface_place = &p.add<SurfacePlace>(m, model, s.surface_test->output(), params.surface_place);
  return s;
}

}  // namespace domo::skills

// The surface skills' module graph (thesis §7.4-7.5, Fig. 7-6, Fig. 7-9).
#include "domo/skills/surface_skills.hpp"

#include <utility>

namespace domo::skills {

SurfaceSkills SurfaceSkills::declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& arm,
                                     LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params) {
  params.shelf_seek.origin_W = egoSphereOrigin(body.kit.model());
  SurfaceSkills s;
  s.pointAt(body, arm);
  s.shelf_detect = &p.add<ShelfDetect>(shelf, params.shelf_detect);
  s.shelf_seek = &p.add<ShelfSeek>(body.bridge, s.shelf_detect->output(), body.kit.model(), params.shelf_seek);
  const SurfaceModules m{arm, s.shelf_detect->output(), *s.shelf_seek};
  s.surface_test = &p.add<SurfaceTest>(m, params.surface_test);
  s.surface_reach = &p.add<SurfaceReach>(body, arm.side, s.surface_test->output(), params.surface_reach);
  s.surface_place = &p.add<SurfacePlace>(m, s.surface_test->output(), *s.surface_reach, params.surface_place);
  return s;
}

SurfaceSkills SurfaceSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                     LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params) {
  const BodyModules body = BodyModules::declare(p, bridge, kit, params.stiffness);
  const ArmPrimitives arm = ArmPrimitives::declare(p, body, params.side, params.primitives);
  return declare(p, body, arm, shelf, std::move(params));
}

}  // namespace domo::skills

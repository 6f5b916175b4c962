// HelpWithChores' module graph (thesis §10.5, Fig. 10-21) on one process.
#include "domo/skills/chores_skills.hpp"

#include <stdexcept>

namespace domo::skills {

using speech::Command;

speech::VocalRequestParams ChoresSkillsParams::vocalDefaults() {
  speech::VocalRequestParams v;
  v.request_ms = 300000;
  return v;
}

ChoresRequests::ChoresRequests(slate::Process& p, speech::VocalRequest& vocal, int period_ms)
    : Module(p, "ChoresRequests"), vocal_(vocal) {
  addThread("complete", period_ms, [this] {
    for (Watched& w : watched_) {
      const std::uint64_t finished = w.skill->successes() + w.skill->failures();
      if (finished == w.finished) continue;
      w.finished = finished;
      if (vocal_.requested(w.command)) {
        vocal_.complete(w.command);
        ++completed_;
      }
    }
  });
}

void ChoresRequests::watch(Command command, const slate::ManualSkill& skill) {
  if (process().started()) throw slate::DeclarationError("ChoresRequests.watch: the process has started");
  watched_.push_back(Watched{command, &skill, skill.successes() + skill.failures()});
}

ChoresSkills ChoresSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                   robot::Robot& robot, LatestValue<PersonPercept>& persons,
                                   LatestValue<ShelfPercept>& shelves, const ChoresSkillsParams& params) {
  if (params.putting_stuff_away)
    throw std::invalid_argument("ChoresSkillsParams.putting_stuff_away: PuttingStuffAway is not in this library yet");
  const BodyModules body = BodyModules::declare(p, bridge, kit, params.stiffness);
  const ArmPrimitives right = ArmPrimitives::declare(p, body, body::Side::right, params.right_primitives);
  const ArmPrimitives left = ArmPrimitives::declare(p, body, body::Side::left, params.left_primitives);
  CooperativeSkillsParams cp = params.cooperative;
  cp.side = body::Side::right;
  const CooperativeSkills chapter8 = CooperativeSkills::declare(p, body, right, persons, cp);
  SurfaceSkillsParams sp = params.surface;
  sp.side = body::Side::right;
  const SurfaceSkills surface = SurfaceSkills::declare(p, body, right, shelves, sp);
  const BimanualSkills bimanual =
      BimanualSkills::declare(p, body, right, left, chapter8.person_detect->output(), params.bimanual);
  // PuttingStuffAway (§10.4) goes here, declared on `chapter8` and `surface`, before VocalRequest so that
  // bindDefaults() binds "shelf" to it (its name is the first of speech::defaultModules(Command::shelf)).

  auto& vocal = p.add<speech::VocalRequest>(bridge, robot, params.vocal);
  // BimanualFixture is requested on the right arm's task arbitrator and lowers the box while also raised on
  // the left arm's: "lower" keeps the request that "box" made (a new command ends the previous one's raise).
  BimanualFixture& fixture = *bimanual.fixture;
  vocal.bind(Command::box, right.task, fixture);
  vocal.bind(Command::lower, right.task, fixture);
  vocal.bind(Command::lower, left.task, fixture);
  const std::size_t bound = vocal.bindDefaults();

  auto& requests = p.add<ChoresRequests>(vocal);
  requests.watch(Command::take, *chapter8.assisted_grasp);
  requests.watch(Command::hold, *chapter8.assisted_grasp);
  requests.watch(Command::help, *chapter8.assisted_grasp);
  requests.watch(Command::give, *chapter8.assisted_give);
  requests.watch(Command::shelf, *surface.surface_place);
  requests.watch(Command::box, fixture);
  requests.watch(Command::lower, fixture);
  return ChoresSkills{body, right, left, chapter8, surface, bimanual, &vocal, &requests, bound};
}

}  // namespace domo::skills

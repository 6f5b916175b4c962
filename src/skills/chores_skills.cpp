// HelpWithChores' module graph (thesis §10.5, Fig. 10-21) on one process.
#include "domo/skills/chores_skills.hpp"

#include <cmath>
#include <stdexcept>

namespace domo::skills {

using speech::Command;

speech::VocalRequestParams ChoresSkillsParams::vocalDefaults() {
  speech::VocalRequestParams v;
  v.request_ms = 300000;
  return v;
}

void ChoresRequestsParams::validate() const {
  if (period_ms <= 0) throw std::invalid_argument("ChoresRequestsParams.period_ms must be positive");
  if (!(grab_time >= 0.0) || !std::isfinite(grab_time))
    throw std::invalid_argument("ChoresRequestsParams.grab_time must be finite and >= 0");
}

ChoresRequests::ChoresRequests(slate::Process& p, speech::VocalRequest& vocal, const ChoresRequestsParams& params)
    : Module(p, "ChoresRequests"), vocal_(vocal), params_(params) {
  params_.validate();
  addThread("requests", params_.period_ms, [this] { update(); });
}

void ChoresRequests::watch(Command command, const slate::ManualSkill& skill) {
  if (process().started()) throw slate::DeclarationError("ChoresRequests.watch: the process has started");
  watched_.push_back(Watched{command, &skill, skill.successes() + skill.failures()});
}

void ChoresRequests::interruptOnContact(Command command, const slate::ManualSkill& skill,
                                        slate::Wire<ContactState>& contact, slate::Wire<MotorStatus>& reach) {
  if (process().started()) throw slate::DeclarationError("ChoresRequests.interruptOnContact: the process has started");
  interrupts_.push_back(Interrupt{command, &skill, reads(contact), reads(reach), -1.0, -1.0});
}

void ChoresRequests::update() noexcept {
  for (Watched& w : watched_) {
    const std::uint64_t finished = w.skill->successes() + w.skill->failures();
    if (finished == w.finished) continue;
    w.finished = finished;
    if (vocal_.requested(w.command)) {
      vocal_.complete(w.command);
      ++completed_;
    }
  }
  if (!params_.contact_interrupts) return;
  const double t = now();
  for (Interrupt& i : interrupts_) {
    const ContactState& c = *i.contact;
    if (i.skill->stage() != slate::Stage::precondition) {
      i.entered = -1.0;
    } else if (i.entered < 0.0) {
      i.entered = t;
    }
    // A contact that began during the reach: one signalled since before (e.g. the untared weight of an
    // object already in the hand) is no grab.
    const bool reaching = i.entered >= 0.0 && i.reach->phase != MotorPhase::arrived;
    const bool grabbed = reaching && c.status == Status::ok && c.contact && c.since >= i.entered;
    if (!grabbed) {
      i.since = -1.0;
      continue;
    }
    if (i.since < 0.0) i.since = t;
    if (t - i.since >= params_.grab_time && vocal_.requested(i.command)) {
      vocal_.complete(i.command);
      ++interrupted_;
    }
  }
}

ChoresSkills ChoresSkills::declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                   robot::Robot& robot, LatestValue<PersonPercept>& persons,
                                   LatestValue<ShelfPercept>& shelves, const ChoresSkillsParams& params) {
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
  // PuttingStuffAway (§10.4) on `chapter8` and `surface` (one arm: the shelf within the right arm's reach),
  // before VocalRequest so that bindDefaults() binds "shelf" to it (the first of defaultModules(shelf)).
  PuttingStuffAway* put = nullptr;
  if (params.putting_stuff_away)
    put = &PuttingStuffAway::declare(p, right, chapter8, surface, params.put_away, params.put_away_tip);

  auto& vocal = p.add<speech::VocalRequest>(bridge, robot, params.vocal);
  // BimanualFixture is requested on the right arm's task arbitrator and lowers the box while also raised on
  // the left arm's: "lower" keeps the request that "box" made (a new command ends the previous one's raise).
  BimanualFixture& fixture = *bimanual.fixture;
  vocal.bind(Command::box, right.task, fixture);
  vocal.bind(Command::lower, right.task, fixture);
  vocal.bind(Command::lower, left.task, fixture);
  const std::size_t bound = vocal.bindDefaults();

  auto& requests = p.add<ChoresRequests>(vocal, params.requests);
  requests.watch(Command::take, *chapter8.assisted_grasp);
  requests.watch(Command::hold, *chapter8.assisted_grasp);
  requests.watch(Command::help, *chapter8.assisted_grasp);
  requests.watch(Command::give, *chapter8.assisted_give);
  if (put)
    requests.watch(Command::shelf, *put);
  else
    requests.watch(Command::shelf, *surface.surface_place);
  requests.watch(Command::box, fixture);
  requests.watch(Command::lower, fixture);
  slate::Wire<MotorStatus>& reach = chapter8.reach->status();
  for (Command c : {Command::take, Command::hold, Command::help})
    requests.interruptOnContact(c, *chapter8.assisted_grasp, right.contact.output(), reach);
  requests.interruptOnContact(Command::give, *chapter8.assisted_give, right.contact.output(), reach);
  // Not BimanualFixture's cue: after a hand-over, ContactDetect on the right arm (its tare taken with the
  // object in the hand) signals false contacts of up to a second while the cue posture moves (measured in
  // help_with_chores.json); "stop" interrupts it.
  return ChoresSkills{body, right, left, chapter8, surface, bimanual, &vocal, &requests, bound, put};
}

}  // namespace domo::skills

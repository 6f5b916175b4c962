// The steps of a HelpWithChores run (chores_steps.hpp).
#include "support/chores_steps.hpp"

#include <cstdio>

#include "domo/speech/vocal_request.hpp"

namespace domo::examples {

namespace {
std::string at(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", t);
  return b;
}
bool idle(slate::Stage s) noexcept { return s == slate::Stage::wait; }
}  // namespace

ChoresSteps::ChoresSteps(ChoresRig& rig, double stop_timeout) : rig_(rig), stop_timeout_(stop_timeout) {
  // Every task skill of the process (the manual skills of Fig. 10-21), in declaration order.
  const slate::Process& p = *rig_.process;
  for (std::size_t i = 0; i < p.moduleCount(); ++i) {
    const auto* skill = dynamic_cast<const slate::ManualSkill*>(&p.module(static_cast<slate::ModuleId>(i)));
    if (skill)
      watched_.push_back({p.moduleName(static_cast<slate::ModuleId>(i)), skill, skill->stage(), skill->successes(),
                          skill->failures()});
  }
}

const slate::ManualSkill* ChoresSteps::skillFor(speech::Command c, std::string& name) const {
  // The module the command raises by default (speech::defaultModules, as VocalRequest::bindDefaults finds it) ...
  for (std::string_view want : speech::defaultModules(c)) {
    if (want.empty()) continue;
    for (const Watched& w : watched_) {
      if (w.name == want ||
          (w.name.size() > want.size() && w.name.compare(0, want.size(), want) == 0 && w.name[want.size()] == '.')) {
        name = w.name;
        return w.skill;
      }
    }
  }
  // ... else the task skill already running, which the command steers (e.g. "lower the box" asks
  // BimanualFixture to put the box down); else the first to start (set in observe()).
  for (const Watched& w : watched_) {
    if (!idle(w.skill->stage())) {
      name = w.name;
      return w.skill;
    }
  }
  return nullptr;
}

std::string ChoresSteps::percepts() const {
  const skills::ChoresSkills& s = rig_.skills();
  const auto flag = [](bool b) { return b ? "yes" : "no"; };
  std::string r = "contact R ";
  r += flag(s.right.contact.output().value().contact);
  r += ", L ";
  r += flag(s.left.contact.output().value().contact);
  r += "; grasp R ";
  r += flag(s.right.grasp.output().value().grasped);
  r += ", L ";
  r += flag(s.left.grasp.output().value().grasped);
  r += "; face ";
  r += flag(s.chapter8.person_detect->output().value().face.ok());
  return r;
}

void ChoresSteps::close(ChoresStep& s, const std::string& outcome, double t) {
  s.outcome = outcome;
  s.ended = t;
  open_ = false;
  changed_ = true;
  events_.push_back(
      {t, "step " + std::to_string(s.index) + " (" + std::string(speech::name(s.command)) + "): " + outcome});
}

void ChoresSteps::observe() {
  const double t = rig_.process->now();
  const speech::VocalRequest& vocal = *rig_.skills().vocal;

  // What the person does and says, what the robot says, speech that is not a command.
  const std::string person = rig_.robot.person().currentAction();
  if (person != last_person_) {
    events_.push_back({t, "the person: " + (person.empty() ? std::string("idle") : person)});
    last_person_ = person;
  }
  const std::vector<sim::RobotSpeech> said = rig_.robot.robotSpeech();
  for (; robot_said_ < said.size(); ++robot_said_)
    events_.push_back({t, "Domo says \"" + said[robot_said_].text + "\""});
  const std::size_t rejected =
      vocal.rejected(speech::Rejection::not_addressed) + vocal.rejected(speech::Rejection::not_in_vocabulary);
  if (rejected != rejected_) {
    events_.push_back(
        {t, "VocalRequest: speech that is not a command (not addressed to Domo, or not in the vocabulary)"});
    rejected_ = rejected;
    changed_ = true;
  }

  // A new command opens a step and ends the open one.
  const speech::VocalCommand& heard = vocal.last();
  if (heard.sequence != last_sequence_) {
    last_sequence_ = heard.sequence;
    ChoresStep s;
    s.index = static_cast<int>(steps_.size()) + 1;
    s.command = heard.command;
    s.phrase = heard.phrase_text.chars.data();
    s.heard = t;
    const slate::ManualSkill* skill =
        heard.command != speech::Command::stop ? skillFor(heard.command, s.skill) : nullptr;
    if (skill && !idle(skill->stage())) s.started = t;  // the command steers a skill already running
    if (open_) {
      ChoresStep& prev = steps_.back();
      if (heard.command == speech::Command::stop) {
        close(prev, "stopped by the person", t);
      } else if (skill && prev.skill == s.skill && prev.reached_control) {
        // the same skill goes on under the new command (e.g. BimanualFixture holds the box until "lower the
        // box"): the step did what it was asked
        close(prev, "succeeded, continued by '" + s.phrase + "'", t);
      } else {
        close(prev, "redirected by '" + s.phrase + "'", t);
      }
    }
    events_.push_back({t, "VocalRequest heard \"domo " + s.phrase + "\" (" + std::string(speech::name(s.command)) +
                              (heard.from_text ? ", text" : "") + ")"});
    steps_.push_back(s);
    open_ = true;
    changed_ = true;
  }

  // Every task skill's stage changes; the open step's skill decides its outcome.
  ChoresStep* step = open_ ? &steps_.back() : nullptr;
  bool any_active = false;
  for (Watched& w : watched_) {
    const slate::Stage st = w.skill->stage();
    if (!idle(st)) any_active = true;
    if (st != w.stage) {
      const std::string change =
          w.name + ": " + std::string(slate::toString(w.stage)) + " → " + std::string(slate::toString(st));
      events_.push_back({t, change});
      changed_ = true;
      if (step && step->command != speech::Command::stop) {
        if (step->skill.empty() && idle(w.stage)) step->skill = w.name;  // the first to start
        if (w.name == step->skill) {
          step->transitions.push_back(at(t) + " " + std::string(slate::toString(w.stage)) + " → " +
                                      std::string(slate::toString(st)) + " [" + percepts() + "]");
          if (step->started < 0.0 && idle(w.stage)) step->started = t;
          if (st == slate::Stage::control || st == slate::Stage::success) step->reached_control = true;
        }
      }
      w.stage = st;
    }
    if (step && w.name == step->skill && open_) {
      if (w.skill->successes() > w.successes)
        close(*step, "succeeded", t);
      else if (w.skill->failures() > w.failures)
        close(*step, "failed", t);
    }
    w.successes = w.skill->successes();
    w.failures = w.skill->failures();
  }
  if (open_ && step->command == speech::Command::stop) {
    if (!any_active)
      close(*step, "succeeded", t);
    else if (t - step->heard > stop_timeout_)
      close(*step, "failed: a task skill still runs", t);
  }

  // Who drives the limbs.
  const std::string right = rig_.owner(robot::Resource::right_arm);
  const std::string left = rig_.owner(robot::Resource::left_arm);
  const std::string head = rig_.owner(robot::Resource::head);
  if (right != last_right_) events_.push_back({t, "right arm: " + right});
  if (left != last_left_) events_.push_back({t, "left arm: " + left});
  if (head != last_head_) events_.push_back({t, "head: " + head});
  last_right_ = right;
  last_left_ = left;
  last_head_ = head;
}

void ChoresSteps::finish() {
  if (!open_) return;
  ChoresStep& s = steps_.back();
  close(s, s.started < 0.0 && s.command != speech::Command::stop ? "not started" : "not finished when the run ended",
        rig_.process->now());
}

const ChoresStep* ChoresSteps::current() const noexcept { return open_ ? &steps_.back() : nullptr; }

std::string ChoresSteps::activity() const {
  for (const Watched& w : watched_) {
    if (!idle(w.skill->stage())) return w.name + ": " + std::string(slate::toString(w.skill->stage()));
  }
  return "no task skill (" + rig_.owner(robot::Resource::right_arm) + ")";
}

int ChoresSteps::succeeded() const noexcept {
  int n = 0;
  for (const ChoresStep& s : steps_) n += s.succeeded() ? 1 : 0;
  return n;
}

int ChoresSteps::failed() const noexcept {
  int n = 0;
  for (const ChoresStep& s : steps_) n += s.failed() ? 1 : 0;
  return n;
}

bool ChoresSteps::changed() noexcept {
  const bool c = changed_;
  changed_ = false;
  return c;
}

double runChoresScenario(ChoresRig& rig, ChoresSteps& steps, double duration, const std::function<void()>& each_cycle,
                         double linger) {
  const int cycles = static_cast<int>(duration * 100 + 0.5);
  double done_since = -1.0;
  for (int i = 0; i < cycles; ++i) {
    rig.cycle();
    steps.observe();
    if (each_cycle) each_cycle();
    const double t = rig.process->now();
    if (rig.robot.person().idle() && !steps.current()) {
      if (done_since < 0.0) done_since = t;
      if (t - done_since > linger) break;
    } else {
      done_since = -1.0;
    }
  }
  steps.finish();
  return rig.process->now();
}

}  // namespace domo::examples

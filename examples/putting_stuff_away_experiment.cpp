// domo_putting_stuff_away_experiment: the PuttingStuffAway experiment of thesis §10.4.1 (Fig. 10-19) on the
// simulated Domo. Two simulated subjects with different presentation habits (the first experienced: the
// bottle held out within a few degrees and pressed firmly into the palm; the second: a larger orientation
// error and a lighter, slower press) each hand Domo three bottles (Ø 40-75 mm, 100-200 mm long, as Fig.
// 10-18's) three times; PuttingStuffAway (the one-arm path: no SwitchHands) tests the shelf, takes the
// bottle and puts it on the shelf. Counted as in the thesis from the simulator's truth: Grasp (a stable
// grasp after the hand-over), Place (left on the shelf), Stand (left standing upright). Each trial is its
// own run with its own realistic calibration error and its own SurfaceTest (the thesis tested the shelf once
// per subject). Writes putting_stuff_away.md and putting_stuff_away.jsonl into the report folder
// (docs/experiments by default).
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "domo/core/data_path.hpp"
#include "support/cli.hpp"
#include "support/output.hpp"
#include "support/putting_stuff_away_rig.hpp"
#include "support/records.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct Subject {
  const char* name;
  double orientation_sigma_deg;  // σ of the hand-over's orientation error (§8.3.1 measured about 9°)
  std::array<double, 2> press_force;
  std::array<double, 2> press_time;
  const char* thesis;  // Fig. 10-19: Grasp, Transfer, PlaceA, StandA, PlaceB, StandB, PlaceC, StandC
};

struct Bottle {
  const char* name;
  double diameter, length, mass;  // m, m, kg
};

constexpr Subject kSubjects[] = {
    {"Subject 1", 4.0, {{5.0, 8.0}}, {{0.2, 0.4}}, "9/9 | 9/9 | 3/3 | 3/3 | 3/3 | 3/3 | 3/3 | 2/3"},
    {"Subject 2", 15.0, {{2.0, 4.0}}, {{0.4, 0.8}}, "9/9 | 8/9 | 2/3 | 2/3 | 3/3 | 2/3 | 2/3 | 1/3"},
};
// Fig. 10-18's range: "The bottles vary in diameter from 40-75mm and length from 100-200mm".
constexpr Bottle kBottles[] = {{"A", 0.075, 0.200, 0.45}, {"B", 0.055, 0.150, 0.30}, {"C", 0.040, 0.100, 0.12}};

struct Spec {
  std::size_t trial = 0;
  const Subject* subject = nullptr;
  const Bottle* bottle = nullptr;
  int rep = 0;
  std::uint64_t seed = 0;
};

json runTrial(const Spec& spec) {
  sim::Scenario sc = sim::loadScenario(dataPath("skills/scenarios/putting_stuff_away.json"));
  sc.seed = spec.seed;  // the person's draws (orientation error, press)
  for (sim::ObjectSpec& o : sc.objects)
    if (o.name == "bottle") {
      o.diameter = spec.bottle->diameter;
      o.length = spec.bottle->length;
      o.mass = spec.bottle->mass;
    }
  sim::SimParams sp = examples::puttingStuffAwaySimParams();
  sp.calibration.seed = spec.seed;
  examples::PuttingStuffAwayRig r(sc, sp);
  r.presentation.orientation_error_deg = spec.subject->orientation_sigma_deg;
  r.presentation.press_force = spec.subject->press_force;
  r.presentation.press_time = spec.subject->press_time;
  json rec = {{"trial", spec.trial},
              {"subject", spec.subject->name},
              {"bottle", spec.bottle->name},
              {"rep", spec.rep},
              {"seed", spec.seed},
              {"diameter_mm", 1000 * spec.bottle->diameter},
              {"length_mm", 1000 * spec.bottle->length}};
  bool grasp_scored = false, grasp = false;
  r.after_cycle = [&] {
    // Grasp: when the skill leaves AssistedGrasp's stage the first time with the bottle, is it held (truth)?
    if (!grasp_scored && r.skill->stage() == slate::Stage::detect) {
      grasp_scored = true;
      grasp = r.inHand() && r.arm->grasp.output().value().grasped;
    }
  };
  r.request->set(true);
  const bool finished = r.runUntil([&] { return r.finished(); }, 150.0);
  rec["duration_s"] = r.process->now();
  r.request->set(false);
  r.run(2.0);
  const double tilt = r.tiltDeg();
  const bool place = r.onTheBoard() && !r.inHand();
  rec["finished"] = finished;
  rec["outcome"] = skills::toString(r.skill->outcome());
  rec["tests"] = r.skill->tests();
  rec["takes"] = r.skill->takes();
  rec["places"] = r.skill->places();
  rec["items_lost"] = r.skill->itemsLost();
  rec["hand_overs"] = r.hand_overs;
  // The orientation error the person's last hand-over drew (none without one).
  rec["handover_error_deg"] = r.hand_overs > 0 ? r.robot.person().lastHandOverError() * 180.0 / M_PI : -1.0;
  rec["placement"] =
      r.s.surface_place->decision().ok() ? skills::toString(r.s.surface_place->decision().placement) : "none";
  rec["eta"] = r.s.surface_place->decision().stability;
  rec["grasp"] = grasp;
  rec["place"] = place;
  rec["stand"] = place && tilt < 20.0;
  rec["tilt_deg"] = tilt;
  return rec;
}

std::string fraction(int a, int n) { return std::to_string(a) + "/" + std::to_string(n); }

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  struct Tally {
    int trials = 0, grasp = 0, place = 0, stand = 0;
  };
  std::map<std::string, Tally> by;  // "<subject>" and "<subject>/<bottle>"
  std::map<std::string, int> outcomes;
  for (const json& r : recs) {
    const std::string s = r.at("subject"), b = r.at("bottle");
    for (const std::string& k : {s, s + "/" + b}) {
      Tally& t = by[k];
      ++t.trials;
      t.grasp += r.at("grasp").get<bool>() ? 1 : 0;
      t.place += r.at("place").get<bool>() ? 1 : 0;
      t.stand += r.at("stand").get<bool>() ? 1 : 0;
    }
    ++outcomes[r.at("outcome").get<std::string>()];
  }
  std::ostringstream md;
  md << "# PuttingStuffAway: two subjects, three bottles (thesis §10.4.1, Fig. 10-19)\n\n"
     << "Generated by `" << command << "` from " << recs.size()
     << " trial records (`putting_stuff_away.jsonl`, one JSON line per trial; `--from` remakes this page from them)"
     << (wall > 0 ? ", in " + examples::fixed(wall / 60.0, 1) + " min wall" : std::string()) << ".\n\n"
     << "## What is simulated, and how\n\n"
     << "PuttingStuffAway on the simulated Domo (docs/putting-stuff-away.md) in the one-arm setting "
        "(`data/skills/scenarios/putting_stuff_away.json`: the shelf in front of the right arm). Each trial: "
        "ShelfDetect finds the shelf, SurfaceTest touches it, AssistedGrasp takes the bottle the simulated "
        "person holds out when the robot's hand reaches toward them, SurfacePlace stands it on the shelf (its tip "
        "from GraspTipPrior: the measured grasp and the bottle's length as the prior). Subject 1 (experienced) "
        "presents the bottle with an orientation error drawn from N(0, 4°) and presses it into the palm with "
        "5-8 N; subject 2 with N(0, 15°) and 2-4 N, more slowly. Bottles (Fig. 10-18's range): A Ø 75 × 200 mm "
        "0.45 kg, B Ø 55 × 150 mm 0.30 kg, C Ø 40 × 100 mm 0.12 kg. Each trial draws its own realistic "
        "calibration error and runs its own SurfaceTest (the thesis tested the shelf once per subject). "
        "Scored from the simulator's truth: **Grasp** — the bottle in the hand and GraspDetect on when the skill "
        "leaves its hand-over stage; **Place** — at the end, on the shelf's board and out of the hand; **Stand** — "
        "placed and upright (tilt < 20°). **Transfer** is not run: the trials use the one-arm setting, since in "
        "the two-arm one SwitchHands does not pass a bottle yet (docs/putting-stuff-away.md). A tilt near 180° is "
        "a bottle stood on its top: GraspTipPrior took the wrong end of the grasp axis as the top (it takes the "
        "end that is higher when the grasp forms).\n\n"
     << "| | Grasp | Transfer | PlaceA | StandA | PlaceB | StandB | PlaceC | StandC |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Subject& s : kSubjects) {
    const Tally& t = by[s.name];
    if (t.trials == 0) continue;
    md << "| " << s.name << " (here) | " << fraction(t.grasp, t.trials) << " | — |";
    for (const Bottle& b : kBottles) {
      const Tally& u = by[std::string(s.name) + "/" + b.name];
      md << " " << fraction(u.place, u.trials) << " | " << fraction(u.stand, u.trials) << " |";
    }
    md << "\n| " << s.name << " (thesis) | " << s.thesis << " |\n";
  }
  md << "\nOutcomes reported by the skill:";
  for (const auto& [k, n] : outcomes) md << " " << k << " " << n << ";";
  md << "\n\n## Trials\n\nhand-overs: the person's; takes: AssistedGrasp runs (each up to three cues); lost: "
        "the bottle lost from the hand after a take; hand-over error: the last hand-over's drawn orientation error.\n\n"
        "| trial | subject | bottle | hand-overs | takes | lost | hand-over error (°) | grasp | placement (η) | "
        "tilt (°) | place | stand | skill outcome | time (s) "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs)
    md << "| " << r.at("trial").get<int>() << " | " << r.at("subject").get<std::string>() << " | "
       << r.at("bottle").get<std::string>() << " | " << r.at("hand_overs").get<int>() << " | "
       << r.at("takes").get<int>() << " | " << r.at("items_lost").get<int>() << " | "
       << (r.at("handover_error_deg").get<double>() < 0 ? std::string("—")
                                                        : examples::fixed(r.at("handover_error_deg").get<double>(), 1))
       << " | " << (r.at("grasp").get<bool>() ? "yes" : "no") << " | " << r.at("placement").get<std::string>() << " ("
       << examples::fixed(r.at("eta").get<double>(), 2) << ") | " << examples::fixed(r.at("tilt_deg").get<double>(), 0)
       << " | " << (r.at("place").get<bool>() ? "yes" : "no") << " | " << (r.at("stand").get<bool>() ? "yes" : "no")
       << " | " << r.at("outcome").get<std::string>() << " | " << examples::fixed(r.at("duration_s").get<double>(), 0)
       << " |\n";
  out.writeText("putting_stuff_away.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3;
  std::uint64_t seed = 41;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  std::string only;
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "PuttingStuffAway with two simulated subjects and three bottles (thesis §10.4.1, Fig. 10-19): writes "
      "putting_stuff_away.md and putting_stuff_away.jsonl into the report folder.",
      "domo_putting_stuff_away_experiment"};
  app.add_option("--reps", reps, "trials per subject and bottle")
      ->check(examples::wholeWithin(1, 20))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the people's draws and the calibration errors")->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  app.add_option("--only", only, "run only the bottle of this name (A, B or C)");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_putting_stuff_away_experiment", [&] {
    const examples::OutputDir out(report);
    std::vector<Spec> specs;
    for (const Subject& s : kSubjects)
      for (const Bottle& b : kBottles)
        for (int r = 0; r < reps; ++r) {
          if (!only.empty() && only != b.name) continue;
          Spec sp;
          sp.trial = specs.size();
          sp.subject = &s;
          sp.bottle = &b;
          sp.rep = r;
          sp.seed = seed + 7919 * std::uint64_t(sp.trial);
          specs.push_back(sp);
        }
    if (specs.empty()) throw std::invalid_argument("--only \"" + only + "\" matches no bottle");
    const examples::TrialRun run = examples::runOrReadTrials(
        trials, specs.size(), out.file("putting_stuff_away.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(specs[k]);
          std::fprintf(stderr, "trial %zu: %s %s %d: %s, grasp %d place %d stand %d\n", k, specs[k].subject->name,
                       specs[k].bottle->name, specs[k].rep, r.at("outcome").get<std::string>().c_str(),
                       r.at("grasp").get<bool>(), r.at("place").get<bool>(), r.at("stand").get<bool>());
          return r.dump();
        });
    const std::vector<json> recs = examples::parseRecords(run.lines);
    std::ostringstream cmd;
    cmd << "domo_putting_stuff_away_experiment --reps " << reps << " --seed " << seed;
    if (!only.empty()) cmd << " --only " << only;
    writeReport(recs, cmd.str(), run.wall_seconds, out);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("putting_stuff_away.md").c_str());
    return 0;
  });
}

// domo_container_experiment: the Fig. 10-14 programme of ContainerInsert (thesis §10.3.2) on the
// simulated Domo — utensils into the paper cup and the mixing spoon into other containers, each trial with
// the grasp turned by up to ±20° about the palm normal and moved by up to ±50 mm along the utensil
// ("the object was handed to the robot in an orientation that was deliberately varied between ±20° along
// the axis of the hand's power grasp. The grasp location on the object was varied by approximately
// ±50mm along its length"). Each trial: the fixture's grasp, TipEstimate on the fixture's wiggle,
// ContainerInsert (container_rig.hpp); scored by the truth: the true tip ≥ 20 mm below the rim and
// within 85 % of the rim radius of the container's axis when the skill ends.
//
//   domo_container_experiment --report DIR [--reps N] [--seed S] [--realistic-calibration] [--quick]
//                             [--jobs J] [--shard i/n] [--records FILE] [--from FILE...]
//
// Writes DIR/container_insert.jsonl (one record per trial) and DIR/container_insert.md (made from them).
// Not in the programme yet: the box (the simulator's box has no opening) and "prior only" (the tip from
// TipPriors, visual tip detection off).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/container_rig.hpp"
#include "support/output.hpp"
#include "support/records.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct Spec {
  std::string utensil;
  std::string container;
  int rep = 0;
  double tilt = 0.0;   // rad
  double shift = 0.0;  // m from the default 8 cm
  std::uint64_t seed = 1;
};

std::vector<Spec> plan(int reps, std::uint64_t seed, bool quick, bool realistic) {
  std::vector<std::pair<std::string, std::string>> pairs = {{"mixing_spoon", "paper_cup"}, {"paint_brush", "paper_cup"},
                                                            {"paint_roller", "paper_cup"}, {"bottle", "paper_cup"},
                                                            {"mixing_spoon", "bowl"},      {"mixing_spoon", "mug"},
                                                            {"mixing_spoon", "jar"}};
  if (quick) pairs.resize(1);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tilt(-20.0 * M_PI / 180.0, 20.0 * M_PI / 180.0), shift(-0.05, 0.05);
  std::vector<Spec> specs;
  for (const auto& [u, c] : pairs) {
    for (int k = 0; k < reps; ++k) {
      Spec s;
      s.utensil = u;
      s.container = c;
      s.rep = k;
      s.tilt = tilt(rng);
      s.shift = shift(rng);
      s.seed = realistic ? seed + specs.size() : 1;
      specs.push_back(s);
    }
  }
  return specs;
}

json runTrial(std::size_t k, const Spec& s, bool realistic) {
  const auto wall0 = std::chrono::steady_clock::now();
  examples::ContainerSetup setup;
  setup.kind = s.utensil;
  setup.diameter = s.utensil == "bottle" ? 0.0 : 0.026;  // GraspDetect's 20 mm aperture rule (§7.3)
  setup.container = s.container;
  setup.tilt = s.tilt;
  setup.shift = 0.08 + s.shift;
  setup.perfect_calibration = !realistic;
  setup.calibration_seed = s.seed;
  examples::ContainerRig r(setup);
  json rec = {{"trial", k},
              {"utensil", s.utensil},
              {"container", s.container},
              {"rep", s.rep},
              {"tilt_deg", s.tilt * 180.0 / M_PI},
              {"shift_mm", 1000 * s.shift}};
  const bool estimated = r.estimateTip();
  rec["estimate"] = estimated;
  if (estimated) rec["x_t_error_mm"] = 1000 * (r.rig.estimate->latest().tip_H.value - r.rig.trueTipH()).norm();
  bool inserted = false;
  const bool started = estimated && r.request();
  rec["started"] = started;  // false: ContainerInsert did not become ready within 2 s of the request
  rec["grasp_detected"] = r.grasp->value().grasped;
  if (started) {
    r.untilOutcome(45.0);
    inserted = r.insert->outcome() == skills::ContainerInsertOutcome::inserted;
  }
  double radius = 0.04;
  for (const sim::ObjectSpec& o : r.rig.robot.scenario().objects)
    if (o.name == "container") radius = 0.5 * o.diameter;
  const double depth = r.tipDepth(), from_axis = r.tipFromAxis();
  rec["outcome"] = skills::toString(r.insert->outcome());
  rec["attempts"] = r.insert->attempts();
  rec["tip_depth_mm"] = 1000 * depth;
  rec["tip_from_axis_mm"] = 1000 * from_axis;
  rec["container_tilt"] = r.containerTilt();
  rec["in_container"] = depth > 0.02 && from_axis < 0.85 * radius;
  rec["success"] = inserted && depth > 0.02 && from_axis < 0.85 * radius;
  rec["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  std::map<std::string, std::map<std::string, std::pair<int, int>>> table;  // utensil → container → (ok, n)
  std::map<std::string, int> outcomes;
  for (const json& r : recs) {
    auto& cell = table[r.at("utensil").get<std::string>()][r.at("container").get<std::string>()];
    cell.first += r.at("success").get<bool>() ? 1 : 0;
    ++cell.second;
    ++outcomes[r.at("outcome").get<std::string>()];
  }
  std::ostringstream md;
  md << "# ContainerInsert over grasps, utensils and containers (Fig. 10-14 programme)\n\n"
     << "`" << command << "`: " << recs.size() << " trials";
  if (wall > 0) md << " in " << examples::fixed(wall, 0) << " s of wall time";
  md << ". Each trial: the utensil put into the right hand by the fixture with the grasp turned by a seeded "
        "angle in ±20° about the palm normal and moved by ±50 mm along it, x̂_t from TipEstimate on the "
        "fixture's wiggle, then ContainerInsert (docs/containers.md). Success (the simulator's truth): the skill "
        "reports inserted and the true tip is ≥ 20 mm below the rim, within 85 % of the rim radius of the "
        "axis. The thesis's Fig. 10-14: 7/7 spoon into cup, bowl, box, jar, 6/7 mug; bottle 6/7, brush 6/7, roller "
        "5/7; prior only 1/7.\n\n| utensil \\ container | paper_cup | bowl | mug | jar |\n|---|---|---|---|---|\n";
  for (const auto& [u, row] : table) {
    md << "| " << u << " |";
    for (const char* c : {"paper_cup", "bowl", "mug", "jar"}) {
      const auto it = row.find(c);
      md << " "
         << (it == row.end() ? std::string("—")
                             : std::to_string(it->second.first) + "/" + std::to_string(it->second.second))
         << " |";
    }
    md << "\n";
  }
  int not_started = 0;
  for (const json& r : recs) not_started += r.value("started", true) ? 0 : 1;
  md << "\nNot started (not ready within 2 s of the request: no x̂_t, or GraspDetect not signalling): " << not_started
     << ". Outcomes:";
  for (const auto& [o, n] : outcomes) md << " " << o << " " << n << ";";
  md << " (\"none\": the skill had no outcome, including the trials not started; the tip's depth and distance "
        "from the axis are where the true tip was at the end)";
  md << "\n\n| trial | utensil | container | tilt (°) | shift (mm) | x̂_t error (mm) | grasp detected | outcome | "
        "attempts | tip depth (mm) | from axis (mm) | success |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs) {
    md << "| " << r.at("trial").get<int>() << " | " << r.at("utensil").get<std::string>() << " | "
       << r.at("container").get<std::string>() << " | " << examples::fixed(r.at("tilt_deg").get<double>(), 1) << " | "
       << examples::fixed(r.at("shift_mm").get<double>(), 0) << " | "
       << (r.contains("x_t_error_mm") ? examples::fixed(r.at("x_t_error_mm").get<double>(), 1) : std::string("—"))
       << " | " << (r.value("grasp_detected", false) ? "yes" : "no") << " | "
       << (r.value("started", true) ? r.at("outcome").get<std::string>() : std::string("not started")) << " | "
       << r.at("attempts").get<int>() << " | " << examples::fixed(r.at("tip_depth_mm").get<double>(), 1) << " | "
       << examples::fixed(r.at("tip_from_axis_mm").get<double>(), 1) << " | "
       << (r.at("success").get<bool>() ? "yes" : "no") << " |\n";
  }
  out.writeText("container_insert.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 7;
  std::uint64_t seed = 5;
  bool realistic = false, quick = false;
  std::string report;
  examples::TrialOptions trials;
  CLI::App app{
      "ContainerInsert on the simulated Domo over seeded grasps, utensils and containers (thesis §10.3.2, "
      "Fig. 10-14): writes container_insert.md and container_insert.jsonl into the report folder.",
      "domo_container_experiment"};
  app.add_option("--report", report, "report folder")->required();
  app.add_option("--reps", reps, "trials per utensil and container")
      ->check(examples::wholeWithin(1, 50))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the grasp variations (and of the calibration errors)")->capture_default_str();
  app.add_flag("--realistic-calibration", realistic, "the realistic camera calibration error (default: perfect)");
  app.add_flag("--quick", quick, "the spoon into the cup only");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_container_experiment", [&] {
    const examples::OutputDir out(report);
    const std::vector<Spec> specs = plan(reps, seed, quick, realistic);
    const examples::TrialRun run = examples::runOrReadTrials(
        trials, specs.size(), out.file("container_insert.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(k, specs[k], realistic);
          std::fprintf(stderr, "trial %zu: %s → %s: %s\n", k, specs[k].utensil.c_str(), specs[k].container.c_str(),
                       r.at("outcome").get<std::string>().c_str());
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_container_experiment --reps " << reps << " --seed " << seed
        << (realistic ? " --realistic-calibration" : "") << (quick ? " --quick" : "");
    writeReport(recs, cmd.str(), wall, out);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("container_insert.md").c_str());
    return 0;
  });
}

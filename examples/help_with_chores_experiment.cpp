// domo_help_with_chores_experiment: HelpWithChores (thesis §10.5) over seeded runs of a scenario on the
// simulated Domo — each step's success rate and duration across the runs. A run is the main job's
// (domo_help_with_chores) without its videos: the same rig (support/chores_rig.hpp) and the same steps
// (support/chores_steps.hpp); the seed changes the person's hand-overs, the perception's noise and the
// calibration error's draw. Trials run on threads (--jobs) and shards (--shard i/n); each run is one JSON
// line in the records, and the report is made from the records.
//
//   domo_help_with_chores_experiment [--runs 10] [--seed 1] [--scenario FILE] [--report DIR] [--text]
//                                    [--jobs N] [--shard i/n] [--records FILE] [--from FILE...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "support/cli.hpp"

#if defined(DOMO_HAVE_SPEECH)
#include <nlohmann/json.hpp>

#include "domo/core/data_path.hpp"
#include "support/chores_rig.hpp"
#include "support/chores_steps.hpp"
#include "support/output.hpp"
#include "support/records.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct Options {
  int runs = 10;
  std::uint64_t seed = 1;
  std::string scenario;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  bool text = false;
  examples::TrialOptions trials;
};

json runTrial(const Options& opt, std::size_t k) {
  const auto wall0 = std::chrono::steady_clock::now();
  examples::ChoresSetup setup;
  if (!opt.scenario.empty()) setup.scenario = std::filesystem::absolute(opt.scenario).string();
  setup.seed = static_cast<std::int64_t>(opt.seed + k);
  setup.person_script = true;
  setup.skills.vocal.listen = !opt.text;
  examples::ChoresRig rig(setup);
  examples::ChoresSteps steps(rig);
  const double sim = examples::runChoresScenario(rig, steps, rig.robot.scenario().duration);
  json r;
  r["trial"] = k;
  r["seed"] = setup.seed;
  r["scenario"] = rig.robot.scenario().name;
  r["sim_seconds"] = sim;
  r["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r["person_finished"] = rig.robot.person().idle();
  r["person_gave_up"] = rig.robot.person().failedCount();
  r["steps"] = json::array();
  for (const examples::ChoresStep& s : steps.steps()) {
    r["steps"].push_back({{"index", s.index},
                          {"command", std::string(speech::name(s.command))},
                          {"phrase", s.phrase},
                          {"skill", s.skill},
                          {"heard", s.heard},
                          {"started", s.started},
                          {"ended", s.ended},
                          {"outcome", s.outcome},
                          {"succeeded", s.succeeded()},
                          {"failed", s.failed()}});
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void writeReport(const std::vector<json>& recs, const Options& opt, double wall, const examples::OutputDir& out) {
  // The steps by what the person said (each scenario asks in a fixed order; a run that heard a command
  // twice, or missed one, shows up as a different count).
  struct Row {
    int first_index = 1 << 30;
    std::string phrase, skills;
    int n = 0, ok = 0, failed = 0;
    std::vector<double> took;
    std::map<std::string, int> outcomes;
  };
  std::map<std::string, Row> rows;
  int all_ok = 0, heard_total = 0;
  std::vector<double> sims, walls;
  for (const json& r : recs) {
    bool ok = !r.at("steps").empty();
    for (const json& s : r.at("steps")) {
      Row& row = rows[s.at("phrase").get<std::string>()];
      row.phrase = s.at("phrase").get<std::string>();
      row.first_index = std::min(row.first_index, s.at("index").get<int>());
      const std::string skill = s.at("skill").get<std::string>();
      if (!skill.empty() && row.skills.find(skill) == std::string::npos)
        row.skills += (row.skills.empty() ? "" : ", ") + skill;
      ++row.n;
      ++heard_total;
      if (s.at("succeeded").get<bool>()) {
        ++row.ok;
        row.took.push_back(s.at("ended").get<double>() - s.at("heard").get<double>());
      }
      if (s.at("failed").get<bool>()) {
        ++row.failed;
        ok = false;
      }
      row.outcomes[s.at("outcome").get<std::string>()]++;
    }
    all_ok += ok ? 1 : 0;
    sims.push_back(r.at("sim_seconds").get<double>());
    walls.push_back(r.at("wall_seconds").get<double>());
  }
  std::vector<const Row*> ordered;
  for (const auto& [k, row] : rows) ordered.push_back(&row);
  std::sort(ordered.begin(), ordered.end(), [](const Row* a, const Row* b) { return a->first_index < b->first_index; });

  const std::size_t n = recs.size();
  std::string md;
  md += "# HelpWithChores over seeded runs (thesis §10.5)\n\n";
  md += "Generated by `domo_help_with_chores_experiment --runs " + std::to_string(recs.size()) + " --seed " +
        std::to_string(opt.seed) + (opt.scenario.empty() ? "" : " --scenario " + opt.scenario) +
        (opt.text ? " --text" : "") + "` (examples/help_with_chores_experiment.cpp) from the per-run records in " +
        "`help_with_chores.jsonl`. Do not edit by hand.\n\n";
  md += "**What is measured.** Each run is the main job (`domo_help_with_chores`) on scenario `" +
        (recs.empty() ? std::string("?") : recs.front().at("scenario").get<std::string>()) +
        "` with its own seed: the person's hand-overs (where and how they present the object), the perception's "
        "noise and the draw of the camera calibration error change; the person's script (what they say and when "
        "they wait) does not. A step is a command VocalRequest accepted (decoded by pocketsphinx from espeak-ng "
        "audio" +
        std::string(opt.text ? "; here the text channel instead" : "") +
        "), judged by the task skill it raised: it succeeded when that skill succeeded (or, holding the box, went "
        "on under the next command); the person stopping or redirecting a step is not a failure. The box is put "
        "between the palms by the rig's fixture (the simulated person cannot hand a box over), so the box steps "
        "measure holding and lowering, not the hand-over of the box.\n\n";
  md += "**Result: " + std::to_string(all_ok) + " of " + std::to_string(n) + " runs had no failed step**; median " +
        examples::fixed(median(sims), 1) + " s simulated, " + examples::fixed(median(walls), 1) +
        " s of wall time per run" + (wall > 0.0 ? " (" + examples::fixed(wall, 1) + " s for all)" : std::string()) +
        ".\n\n";
  md += "| the person said | skill | heard in runs | succeeded | failed | median time to success (s) | outcomes |\n";
  md += "|---|---|---:|---:|---:|---:|---|\n";
  for (const Row* r : ordered) {
    std::string outcomes;
    for (const auto& [o, c] : r->outcomes) outcomes += (outcomes.empty() ? "" : "; ") + o + " ×" + std::to_string(c);
    md += "| domo " + r->phrase + " | " + (r->skills.empty() ? "—" : r->skills) + " | " + std::to_string(r->n) + " | " +
          std::to_string(r->ok) + " | " + std::to_string(r->failed) + " | " +
          (r->took.empty() ? "—" : examples::fixed(median(r->took), 1)) + " | " + outcomes + " |\n";
  }
  md += "\n## Runs\n\n| run | seed | steps | succeeded | failed | simulated (s) | wall (s) | the person |\n";
  md += "|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const json& r : recs) {
    int ok = 0, failed = 0;
    for (const json& s : r.at("steps")) {
      ok += s.at("succeeded").get<bool>() ? 1 : 0;
      failed += s.at("failed").get<bool>() ? 1 : 0;
    }
    md += "| " + std::to_string(r.at("trial").get<int>()) + " | " + std::to_string(r.at("seed").get<std::int64_t>()) +
          " | " + std::to_string(r.at("steps").size()) + " | " + std::to_string(ok) + " | " + std::to_string(failed) +
          " | " + examples::fixed(r.at("sim_seconds").get<double>(), 1) + " | " +
          examples::fixed(r.at("wall_seconds").get<double>(), 1) + " | " +
          (r.at("person_finished").get<bool>() ? "finished" : "not finished") +
          (r.at("person_gave_up").get<int>()
               ? ", gave up waiting " + std::to_string(r.at("person_gave_up").get<int>()) + "×"
               : std::string()) +
          " |\n";
  }
  out.writeText("help_with_chores.md", md);
  std::printf("%d of %zu runs had no failed step (%d steps heard); report %s\n", all_ok, n, heard_total,
              out.file("help_with_chores.md").string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  opt.trials.jobs = 2;
  CLI::App app{
      "HelpWithChores (thesis §10.5) over seeded runs on the simulated Domo: each step's success rate and "
      "duration; writes help_with_chores.md and help_with_chores.jsonl.",
      "domo_help_with_chores_experiment"};
  app.add_option("--runs", opt.runs, "seeded runs")->check(examples::wholeWithin(1, 1000))->capture_default_str();
  examples::addSeed(app, opt.seed, "the first run's seed (run k: seed + k)");
  app.add_option("--scenario", opt.scenario, "scenario file (default: data/sim/scenarios/help_with_chores.json)");
  app.add_option("--report", opt.report, "report folder")->capture_default_str();
  app.add_flag("--text", opt.text, "the person's words on the text channel instead of the microphone");
  examples::addTrialOptions(app, opt.trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_help_with_chores_experiment", [&] {
    const examples::OutputDir out(opt.report);
    const examples::TrialRun run =
        examples::runOrReadTrials(opt.trials, static_cast<std::size_t>(opt.runs),
                                  out.file("help_with_chores.jsonl").string(), [&](std::size_t k) {
                                    const json r = runTrial(opt, k);
                                    int ok = 0;
                                    for (const json& s : r.at("steps")) ok += s.at("succeeded").get<bool>() ? 1 : 0;
                                    std::fprintf(stderr, "run %zu (seed %lld): %d of %zu steps succeeded in %.1f s\n",
                                                 k, static_cast<long long>(r.at("seed").get<std::int64_t>()), ok,
                                                 r.at("steps").size(), r.at("wall_seconds").get<double>());
                                    return r.dump();
                                  });
    writeReport(examples::parseRecords(run.lines), opt, run.wall_seconds, out);
    return 0;
  });
}

#else
int main() {
  std::fprintf(stderr, "domo_help_with_chores_experiment: built without the speech layer (DOMO_WITH_SPEECH=OFF)\n");
  return 2;
}
#endif

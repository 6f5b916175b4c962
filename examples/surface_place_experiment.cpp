// domo_surface_place_experiment: the SurfacePlace robustness experiment of thesis §7.5.1 (Fig. 7-10) on the
// simulated Domo: "we measured the success of SurfacePlace in placing a bottle upright on a shelf as the
// wrist stiffness, Kps, and misalignment angle, θs, are varied ... We tested −40° ≤ θs ≤ 40° in 5 degree
// increments and wrist stiffness Kps ∈ [0.0, 0.5, 1.0]. We conducted two trials of each of the 51
// parameter combinations." Writes surface_place_sweep.md, surface_place_sweep.png (the 2D histogram) and the
// per-trial records surface_place_sweep.jsonl into the report folder.
//
// Each trial is a fresh simulated Domo with the shelf fixed (examples/support/surface_rig.hpp, perfect
// camera calibration: "the shelf location was fixed"): SurfaceTest with the empty hand, then the bottle
// (60 mm, 180 mm) put into the hand by the fixture ("repeatedly handed to the robot in a near identical
// pose": a seeded shift of ±1 cm along its axis) and SurfacePlace with the wrist at the trial's Kps. The misalignment: SurfacePlace is given the
// bottle's true top (fixture for TipEstimate) turned by θs about the palm normal x_H around the grasp
// centre, so SurfaceReach aligns that axis with the surface normal and the bottle's base meets the board
// θs off. θs is recorded as set and as reached (the bottle's axis to the vertical when the lowering starts,
// from the simulator). A trial succeeds if the bottle is left standing (within 20° of upright) on the board.
// The ideal tolerance of Fig. 7-10 (left), θs < π/2 − atan(h/r), with r the base radius and h the grasp
// height above the base (measured at the grasp), is shown beside the result.
//
//   domo_surface_place_experiment [--reps 2] [--quick] [--jobs 2] [--shard i/n] [--records FILE]
//                                 [--from FILE...] [--report docs/experiments]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/core/random.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/records.hpp"
#include "support/surface_rig.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

constexpr double kDeg = M_PI / 180.0;
const double kKps[3] = {0.0, 0.5, 1.0};

struct TrialSpec {
  double theta_deg = 0.0;
  double kps = 0.0;
  int rep = 1;
  std::uint64_t seed = 1;
};

std::vector<TrialSpec> plan(int reps, bool quick) {
  std::vector<TrialSpec> out;
  if (quick) {  // the smoke test at Kps 0.5: inside the ideal tolerance (reached about 12°) and far outside it
    for (double th : {-15.0, 35.0}) out.push_back({th, 0.5, 1, 7000 + out.size()});
    return out;
  }
  for (double k : kKps)
    for (int th = -40; th <= 40; th += 5)
      for (int r = 1; r <= reps; ++r) out.push_back({double(th), k, r, 7000 + out.size()});
  return out;
}

json runTrial(const TrialSpec& spec) {
  skills::SurfaceSkillsParams params;
  params.surface_place.wrist_stiffness = spec.kps;
  // A finer wrist search than SurfaceReach's default 17 × 17 (about 10° steps), so that the misalignment set
  // is reached within a few degrees.
  params.surface_reach.wrist_steps = 64;
  examples::SurfaceRig rig(examples::shelfScene(), examples::shelfSimParams(160, 120, true), params);
  json rec = {{"theta_set_deg", spec.theta_deg}, {"kps", spec.kps}, {"rep", spec.rep}};
  const bool tested = rig.surfaceTest();
  rec["surface_found"] = tested;
  // "the bottle was repeatedly handed to the robot in a near identical pose": a seeded shift of ±1 cm along
  // its axis in the grasp, so that the repetitions differ.
  Rng rng(spec.seed);
  const double shift = rng.uniform(-0.01, 0.01);
  rec["grasp_shift_m"] = shift;
  const bool held = tested && rig.putInHand("bottle", 0.03, shift);
  rec["held"] = held;
  rec["success"] = false;
  if (!held) return rec;
  // The grasp height h above the base and the base radius r (truth at the grasp, for the ideal tolerance).
  const sim::ObjectSpec& bottle = *rig.scenario.findObject("bottle");
  const Iso3 B = rig.robot.objectPose("bottle");
  const Vec3 grasp_W = rig.robot.graspPoint(body::Side::right, 0.5 * bottle.diameter);
  const double h = (grasp_W - B.translation()).dot(B.linear().col(2)) + 0.5 * bottle.length;
  rec["grasp_height_m"] = h;
  rec["base_radius_m"] = 0.5 * bottle.diameter;
  // The misaligned tip: the true top turned by θs about x_H around the grasp centre.
  const skills::SurfacePlaceParams& pp = rig.s.surface_place->params();
  const double g_a = rig.s.grasp->output().value().aperture;
  const Vec3 centre_H = pp.palm_point_H + 0.5 * g_a * Vec3::UnitX();
  const Vec3 tip_H =
      centre_H + Eigen::AngleAxisd(spec.theta_deg * kDeg, Vec3::UnitX()) * (rig.trueTipH("bottle") - centre_H);
  double theta_reached = NAN;
  const skills::SurfacePlace& place = *rig.s.surface_place;
  rig.after_cycle = [&] {
    if (std::isnan(theta_reached) && place.stage() == slate::Stage::control) {
      theta_reached = rig.tiltDeg("bottle");  // the bottle's axis to the vertical as the lowering starts
    }
  };
  const bool placed = rig.place(tip_H);
  rig.after_cycle = nullptr;
  rec["placed"] = placed;
  rec["failed_in"] = placed ? "—" : std::string(slate::toString(place.failedIn()));
  rec["theta_reached_deg"] = theta_reached;
  rec["alignment_error_deg"] = place.alignmentError() / kDeg;
  rec["eta"] = place.decision().stability;
  rec["placement"] = skills::toString(place.decision().placement);
  const double tilt = rig.tiltDeg("bottle");
  rec["final_tilt_deg"] = tilt;
  rec["on_board"] = rig.onTheBoard("bottle");
  rec["in_hand"] = rig.robot.objectInHand("bottle", body::Side::right, 1);
  rec["success"] = tilt < 20.0 && rig.onTheBoard("bottle") && !rig.robot.objectInHand("bottle", body::Side::right, 1);
  return rec;
}

// --- the report, from the records --------------------------------------------------------------------

std::string num(double v, int digits = 1) { return std::isfinite(v) ? examples::fixed(v, digits) : "—"; }

/// A record's number, or `fallback` when it is missing or null (a NaN is written as null).
double number(const json& r, const char* key, double fallback = NAN) {
  const auto it = r.find(key);
  return it != r.end() && it->is_number() ? it->get<double>() : fallback;
}

struct Cell {
  int n = 0, ok = 0;
};

void drawFigure(const std::map<std::pair<double, int>, Cell>& cells, double tolerance_deg, int reps,
                const std::filesystem::path& file) {
  const int cw = 34, ch = 60, x0 = 70, y0 = 40;
  cv::Mat img(y0 + 3 * ch + 70, x0 + 17 * cw + 30, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 17; ++i) {
      const double th = -40.0 + 5.0 * i;
      const auto it = cells.find({kKps[k], int(th)});
      const cv::Rect r(x0 + i * cw, y0 + (2 - k) * ch, cw, ch);
      if (it == cells.end()) {  // not run: hatched
        cv::rectangle(img, r, cv::Scalar(120, 120, 120), 1);
        cv::line(img, r.tl(), r.br(), cv::Scalar(120, 120, 120), 1);
        continue;
      }
      const int v = int(std::lround(255.0 * it->second.ok / std::max(1, reps)));
      cv::rectangle(img, r, cv::Scalar(v, v, v), cv::FILLED);
      cv::rectangle(img, r, cv::Scalar(120, 120, 120), 1);
    }
    cv::putText(img, "Kps " + examples::fixed(kKps[k], 1), cv::Point(8, y0 + (2 - k) * ch + ch / 2 + 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  for (int i = 0; i < 17; i += 2)
    cv::putText(img, std::to_string(-40 + 5 * i), cv::Point(x0 + i * cw + 4, y0 + 3 * ch + 16),
                cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0));
  for (double s : {-1.0, 1.0}) {
    const int x = x0 + int((s * tolerance_deg + 42.5) / 5.0 * cw);
    cv::line(img, cv::Point(x, y0 - 6), cv::Point(x, y0 + 3 * ch + 4), cv::Scalar(0, 0, 220), 2);
  }
  cv::putText(img, "SurfacePlace: bottles left standing (black 0, grey 1, white 2) vs theta_s (deg) and wrist Kps",
              cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  cv::putText(img, "red: the ideal tolerance pi/2 - atan(h/r)", cv::Point(8, y0 + 3 * ch + 44),
              cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 200));
  examples::writeImage(file, img);
}

/// π/2 − atan(h/r) in degrees with h the median grasp height of the records (NaN without one).
double idealToleranceDeg(const std::vector<json>& recs) {
  std::vector<double> hs;
  double radius = NAN;
  for (const json& r : recs) {
    if (!r.contains("grasp_height_m")) continue;
    hs.push_back(r.at("grasp_height_m").get<double>());
    radius = r.at("base_radius_m").get<double>();
  }
  if (hs.empty()) return NAN;
  std::sort(hs.begin(), hs.end());
  return 90.0 - std::atan2(hs[hs.size() / 2], radius) / kDeg;
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall, int reps,
                 const examples::OutputDir& out) {
  std::map<std::pair<double, int>, Cell> cells;
  std::vector<double> hs, rs;
  std::map<int, std::pair<double, int>> reached;  // θs set → (Σ θs reached, count)
  int n = 0, ok = 0;
  for (const json& r : recs) {
    const double th_r = number(r, "theta_reached_deg", NAN);
    if (std::isfinite(th_r)) {
      auto& acc = reached[int(std::lround(r.at("theta_set_deg").get<double>()))];
      acc.first += th_r;
      ++acc.second;
    }
    Cell& c = cells[{r.at("kps").get<double>(), int(std::lround(r.at("theta_set_deg").get<double>()))}];
    ++c.n;
    ++n;
    c.ok += r.at("success").get<bool>();
    ok += r.at("success").get<bool>();
    if (r.contains("grasp_height_m")) {
      hs.push_back(r.at("grasp_height_m").get<double>());
      rs.push_back(r.at("base_radius_m").get<double>());
    }
  }
  double h = NAN, radius = NAN;
  if (!hs.empty()) {
    std::sort(hs.begin(), hs.end());
    h = hs[hs.size() / 2];
    radius = rs.front();
  }
  const double tolerance = std::isfinite(h) ? 90.0 - std::atan2(h, radius) / kDeg : NAN;
  drawFigure(cells, std::isfinite(tolerance) ? tolerance : 0.0, reps, out.file("surface_place_sweep.png"));
  std::ofstream md = out.open("surface_place_sweep.md");
  md << "# SurfacePlace robustness on the simulated Domo (thesis §7.5.1, Fig. 7-10)\n\n"
     << "Written by `" << command << "` (examples/surface_place_experiment.cpp) from " << n
     << " trial records (`surface_place_sweep.jsonl`; `--from` remakes this page from them)"
     << (wall > 0 ? " in " + examples::fixed(wall, 0) + " s of wall time" : "") << ".\n\n"
     << "**Set-up.** The shelf fixed (edge 0.50 m in front, top 0.12 m below the shoulder), perfect camera "
        "calibration; per trial SurfaceTest with the empty hand, the 60 × 180 mm bottle put into the hand by the "
        "fixture (shifted a seeded ±1 cm along its axis: \"a near identical pose\"), and SurfacePlace (SurfaceReach's "
        "wrist search on a 65 × 65 grid) with the wrist "
        "at the trial's Kps, given the bottle's true top turned by θs "
        "about the palm normal (so the base meets the board θs off); CompliantLower at Kps = 0 with the held load "
        "fed forward (docs/surface.md). Success: the bottle left standing within 20° of upright on the board.\n\n"
     << "![success histogram](surface_place_sweep.png)\n\n"
     << "**The ideal tolerance** (Fig. 7-10 left): θs < π/2 − atan(h/r) = " << num(tolerance)
     << "° for r = " << num(1000.0 * radius, 0) << " mm and the measured grasp height h = " << num(1000.0 * h, 0)
     << " mm (the thesis's bottle: r = 35 mm, h ≈ 90 mm, 21.2°; \"For Kps = 0, the tolerance is roughly ±20 degrees "
        "as predicted\").\n\n"
     << "## Successes by θs and wrist Kps\n\n| θs (°) |";
  for (double k : kKps) md << " Kps " << num(k, 1) << " |";
  md << " inside the ideal tolerance | θs reached, unsigned mean (°) |\n|---|---|---|---|---|---|\n";
  for (int th = -40; th <= 40; th += 5) {
    md << "| " << th << " |";
    for (double k : kKps) {
      const auto it = cells.find({k, th});
      md << " "
         << (it == cells.end() ? std::string("—") : std::to_string(it->second.ok) + "/" + std::to_string(it->second.n))
         << " |";
    }
    md << " " << (std::isfinite(tolerance) ? (std::abs(th) < tolerance ? "yes" : "no") : "—") << " | "
       << num(reached.count(th) ? reached[th].first / std::max(1, reached[th].second) : NAN) << " |\n";
  }
  // By the misalignment reached (the bottle's axis to the vertical as the lowering starts, 5° bins): the
  // grasp itself tilts the bottle, so the angle set and the angle reached differ.
  std::map<int, std::array<Cell, 3>> by_reached;
  for (const json& r : recs) {
    const double th_r = number(r, "theta_reached_deg", NAN);
    if (!std::isfinite(th_r)) continue;
    const double kps = r.at("kps").get<double>();
    const std::size_t k = kps < 0.25 ? 0 : (kps < 0.75 ? 1 : 2);
    Cell& c = by_reached[int(th_r / 5.0)][k];
    ++c.n;
    c.ok += r.at("success").get<bool>();
  }
  md << "\n"
     << ok << " of " << n << " trials succeeded.\n\n## Successes by the misalignment reached\n\n"
     << "The grasp itself tilts the bottle, so the angle reached as the lowering starts differs from the one set "
        "(5° bins, unsigned).\n\n| θs reached (°) | Kps 0.0 | Kps 0.5 | Kps 1.0 | inside the ideal tolerance "
        "|\n|---|---|---|---|---|\n";
  for (const auto& [bin, cs] : by_reached) {
    md << "| " << 5 * bin << "-" << 5 * bin + 5 << " |";
    for (const Cell& c : cs)
      md << " " << (c.n ? std::to_string(c.ok) + "/" + std::to_string(c.n) : std::string("—")) << " |";
    const char* inside = !std::isfinite(tolerance)      ? "—"
                         : 5.0 * bin + 5.0 <= tolerance ? "yes"
                         : 5.0 * bin >= tolerance       ? "no"
                                                        : "partly";
    md << " " << inside << " |\n";
  }
  md << "\n## Trials\n\n"
     << "| θs set (°) | Kps | rep | θs reached, unsigned (°) | placed | final tilt (°) | on the board | success |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs) {
    md << "| " << num(r.at("theta_set_deg").get<double>(), 0) << " | " << num(r.at("kps").get<double>(), 1) << " | "
       << r.at("rep").get<int>() << " | " << num(number(r, "theta_reached_deg", NAN)) << " | "
       << (r.value("placed", false) ? "yes" : "no (" + r.value("failed_in", std::string("set-up")) + ")") << " | "
       << num(number(r, "final_tilt_deg", NAN)) << " | " << (r.value("on_board", false) ? "yes" : "no") << " | "
       << (r.at("success").get<bool>() ? "yes" : "no") << " |\n";
  }
  std::printf("%d of %d trials succeeded; ideal tolerance %.1f deg\n", ok, n, tolerance);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 2;
  bool quick = false, require_inside = false;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  examples::TrialOptions trials;
  trials.jobs = 2;
  CLI::App app{
      "The SurfacePlace robustness experiment of thesis §7.5.1 (Fig. 7-10) on the simulated Domo: success over "
      "the misalignment θs and the wrist stiffness; writes surface_place_sweep.md, .png and .jsonl.",
      "domo_surface_place_experiment"};
  app.add_option("--reps", reps, "trials per θs and Kps")->check(examples::wholeWithin(1, 10))->capture_default_str();
  app.add_flag("--quick", quick, "two trials (θs −15° and 35° at Kps 0.5) instead of the sweep");
  app.add_flag("--require-inside", require_inside,
               "exit 1 unless every trial whose reached θs is 5° or more inside the ideal tolerance succeeded");
  app.add_option("--report", report, "report folder")->capture_default_str();
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_surface_place_experiment", [&] {
    const examples::OutputDir out(report);
    const std::vector<TrialSpec> specs = plan(reps, quick);
    const examples::TrialRun run = examples::runOrReadTrials(
        trials, specs.size(), out.file("surface_place_sweep.jsonl").string(), [&](std::size_t k) {
          json r = runTrial(specs[k]);
          r["trial"] = k;
          std::fprintf(stderr, "trial %zu: theta %+.0f, Kps %.1f: %s\n", k, specs[k].theta_deg, specs[k].kps,
                       r.at("success").get<bool>() ? "standing" : "not standing");
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    std::ostringstream cmd;
    cmd << "domo_surface_place_experiment " << (quick ? "--quick" : "--reps " + std::to_string(reps));
    writeReport(recs, cmd.str(), wall, quick ? 1 : reps, out);
    if (require_inside) {
      const double tol = idealToleranceDeg(recs);
      for (const json& r : recs)
        if (number(r, "theta_reached_deg", 90.0) < tol - 5.0 && !r.at("success").get<bool>()) return 1;
    }
    return 0;
  });
}

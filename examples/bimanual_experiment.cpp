// domo_bimanual_experiment: the Fig. 10-8 experiment of thesis §10.2.2 on the simulated Domo. For boxes of
// several sizes and masses, BimanualFixture holds the box between the palms toward the person, the servo
// keeps it at a fixed position, and the simulated person disturbs it (moves it toward themselves and lets go,
// or pulls on it). Over time it records the magnitudes of the springs' equilibrating force ‖f_b‖ and moment
// ‖m_b‖ and of the interaction (squeeze) force ‖t_b‖ — BimanualServo's commanded virtual-spring forces,
// not measured ones — the servo's measured box error ‖x_b − x_d‖ and the box's true displacement from its
// rest position; whether the position was restored and whether the box stayed held (the simulator's truth
// scores both). Writes bimanual.md, bimanual.png (the Fig. 10-8 panels, one column per box) and
// bimanual.jsonl into the report folder; --from remakes the report from records.
//
//   domo_bimanual_experiment [--report DIR] [--quick] [--jobs N] [--shard i/n] [--records F] [--from F...]
//
// --quick: the scenario's box and one disturbance; exits non-zero unless the box is held, its position
// restored and the box still held at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "support/bimanual_rig.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/records.hpp"
#include "support/text.hpp"
#include "support/trials.hpp"

using namespace domo;
using json = nlohmann::json;

namespace {

struct Box {
  const char* name;
  Vec3 size;  // m: x (toward the person), y (across the palms), z
  double mass;
};
// The scenario's box and a smaller, lighter and a larger, heavier one within the cue's 0.30 m opening and
// above BimanualServo's min_box_width of 0.12 m.
const Box kBoxes[] = {{"small", Vec3(0.22, 0.16, 0.12), 0.25},
                      {"scenario", Vec3(0.30, 0.22, 0.16), 0.5},
                      {"large", Vec3(0.34, 0.26, 0.20), 0.9}};

struct Disturbance {
  const char* name;
  sim::PersonAction::Type type;
  double distance;  // m (displace_object)
  double force;     // N (pull_object)
};
// Up to the thesis's 0.2 m ("disturbances of the box of up to 0.2m", §10.2.2).
const Disturbance kDisturbances[] = {{"displace 0.10 m", sim::PersonAction::Type::displace_object, 0.10, 0.0},
                                     {"displace 0.15 m", sim::PersonAction::Type::displace_object, 0.15, 0.0},
                                     {"displace 0.20 m", sim::PersonAction::Type::displace_object, 0.20, 0.0},
                                     {"pull 10 N", sim::PersonAction::Type::pull_object, 0.0, 10.0}};
constexpr int kColours = 4;
const cv::Scalar kColour[kColours] = {cv::Scalar(200, 0, 0), cv::Scalar(0, 150, 0), cv::Scalar(0, 0, 200),
                                      cv::Scalar(160, 0, 160)};

struct Spec {
  std::size_t trial = 0;
  Box box{};
  Disturbance disturbance{};
  double height = 0.0;  // z_b (0: the servo's)
};

std::vector<Spec> plan(bool quick, double height) {
  std::vector<Spec> specs;
  if (quick) {
    specs.push_back(Spec{0, kBoxes[0], kDisturbances[3], height});
    return specs;
  }
  for (const Box& b : kBoxes)
    for (const Disturbance& d : kDisturbances) specs.push_back(Spec{specs.size(), b, d, height});
  return specs;
}

constexpr double kSettle = 1.0;     // s held before the rest window
constexpr double kRest = 1.0;       // s of rest before the disturbance (its mean is the rest value)
constexpr double kAfter = 8.0;      // s recorded from the disturbance on (Fig. 10-8: 8 s)
constexpr double kFinal = 0.5;      // s at the end whose mean is the final value
constexpr double kSample = 0.05;    // s between samples
constexpr double kRestored = 0.02;  // m: the box within this of its rest position counts as restored (ours)
constexpr double kSlip = 0.03;      // m: the box moved this far in the palms is no longer the same grasp (ours)

double mean(const std::vector<double>& v, std::size_t from) {
  double s = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) s += v[i];
  return v.size() > from ? s / double(v.size() - from) : 0.0;
}

json runTrial(const Spec& spec) {
  examples::BimanualSetup setup;
  if (spec.height > 0) setup.servo.servo.height = spec.height;
  setup.box_size = spec.box.size;
  setup.box_mass = spec.box.mass;
  examples::BimanualRig r(setup);
  json rec = {{"trial", spec.trial},
              {"box", spec.box.name},
              {"size_m", {spec.box.size.x(), spec.box.size.y(), spec.box.size.z()}},
              {"mass_kg", spec.box.mass},
              {"disturbance", spec.disturbance.name},
              {"z_b_m", spec.height > 0 ? spec.height : setup.servo.servo.height}};
  const bool held = r.untilHolding(25.0);
  rec["held"] = held;
  if (!held) {
    rec["outcome"] = skills::toString(r.fixture->outcome());
    rec["stage"] = slate::toString(r.fixture->stage());
    rec["attempts"] = r.fixture->attempts();
    return rec;
  }
  rec["held_at_s"] = r.process->now();
  r.runUntil(kSettle, [] { return false; });

  std::vector<double> t, err, fb, mb, tb;
  std::vector<Vec3> box, in_palms;  // the true box centre and box centre from the palms' midpoint
  const double t0 = r.process->now() + kRest;
  int cycle = 0;
  r.after_cycle = [&] {
    if (++cycle % static_cast<int>(kSample * 100 + 0.5) != 0) return;
    const skills::BimanualServoStatus& s = r.servo->lastStatus();
    t.push_back(r.process->now() - t0);
    box.push_back(r.boxW());
    in_palms.push_back(r.boxFromPalms());
    err.push_back(s.error);
    fb.push_back(s.resultant);
    mb.push_back(s.moment);
    tb.push_back(s.interaction);
  };
  r.runUntil(kRest, [] { return false; });
  const std::size_t n_rest = t.size();
  // The rest window: its mean box centre is the rest position, its mean grasp the grasp, its mean servo
  // error the rest error.
  Vec3 rest = Vec3::Zero(), grasp = Vec3::Zero();
  for (std::size_t i = 0; i < n_rest; ++i) {
    rest += box[i] / double(n_rest);
    grasp += in_palms[i] / double(n_rest);
  }
  const double rest_error = mean(err, 0);

  sim::PersonAction a;
  a.type = spec.disturbance.type;
  a.object = setup.box;
  a.hand = "right";
  a.duration = 2.0;
  a.distance = spec.disturbance.distance;
  a.stiffness = 1000.0;
  a.force = spec.disturbance.force;
  r.robot.person().enqueue(a);
  r.runUntil(kAfter, [] { return false; });
  r.after_cycle = nullptr;
  std::vector<double> disp, slip;
  for (std::size_t i = 0; i < t.size(); ++i) {
    disp.push_back((box[i] - rest).norm());
    slip.push_back((in_palms[i] - grasp).norm());
  }

  const std::size_t n_final = t.size() - static_cast<std::size_t>(kFinal / kSample + 0.5);
  const double final_disp = mean(disp, n_final);
  const double final_error = mean(err, n_final);
  // When the box came back for good: the first sample after which it stays within kRestored of rest.
  double restored_at = -1.0;
  for (std::size_t i = t.size(); i-- > n_rest;) {
    if (disp[i] > kRestored) break;
    restored_at = t[i];
  }
  const skills::BimanualServoStatus& s = r.servo->lastStatus();
  // The box's bottom above the table top at rest (0: the table carries it) and at the end.
  const double table_top = r.robot.scenario().table.position.z();
  const double rest_clearance = rest.z() - 0.5 * spec.box.size.z() - table_top;
  const double end_clearance = r.boxW().z() - 0.5 * spec.box.size.z() - table_top;
  const bool still_held = s.phase == skills::BimanualPhase::holding && r.fixture->stage() == slate::Stage::success &&
                          r.fixture->attempts() == 1 && slip.back() < kSlip;
  const auto mm = [](double v) { return 1000.0 * v; };
  rec["rest_error_mm"] = mm(rest_error);
  rec["peak_displacement_mm"] = mm(*std::max_element(disp.begin(), disp.end()));
  rec["peak_error_mm"] = mm(*std::max_element(err.begin(), err.end()));
  rec["final_displacement_mm"] = mm(final_disp);
  rec["final_error_mm"] = mm(final_error);
  rec["max_slip_mm"] = mm(*std::max_element(slip.begin(), slip.end()));
  rec["final_slip_mm"] = mm(slip.back());
  rec["restored"] = final_disp < kRestored;
  rec["restored_at_s"] = restored_at;
  rec["still_held"] = still_held;
  rec["rest_clearance_mm"] = mm(rest_clearance);
  rec["end_clearance_mm"] = mm(end_clearance);
  rec["attempts"] = r.fixture->attempts();
  rec["phase_end"] = skills::toString(s.phase);
  rec["rest_t_b_N"] = mean(std::vector<double>(tb.begin(), tb.begin() + long(n_rest)), 0);
  rec["min_t_b_N"] = *std::min_element(tb.begin() + long(n_rest), tb.end());
  rec["peak_f_b_N"] = *std::max_element(fb.begin(), fb.end());
  rec["peak_m_b_Nm"] = *std::max_element(mb.begin(), mb.end());
  const auto rounded = [](const std::vector<double>& v, double scale, int digits) {
    json a = json::array();
    const double k = std::pow(10.0, digits);
    for (double x : v) a.push_back(std::round(x * scale * k) / k);
    return a;
  };
  rec["series"] = {{"t_s", rounded(t, 1.0, 2)},           {"displacement_mm", rounded(disp, 1000.0, 1)},
                   {"error_mm", rounded(err, 1000.0, 1)}, {"f_b_N", rounded(fb, 1.0, 2)},
                   {"m_b_Nm", rounded(mb, 1.0, 3)},       {"t_b_N", rounded(tb, 1.0, 2)},
                   {"slip_mm", rounded(slip, 1000.0, 1)}};
  return rec;
}

// One panel of the figure: the series `key` of every record of one box against time, one colour per
// disturbance.
cv::Mat panel(const std::vector<const json*>& recs, const std::string& key, const std::string& title) {
  const int W = 420, H = 150;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(48, 22, W - 60, H - 46);
  double t_min = -kRest, t_max = kAfter, y_max = 0.0;
  for (const json* r : recs)
    for (double v : r->at("series").at(key)) y_max = std::max(y_max, v);
  y_max = y_max > 0 ? y_max * 1.1 : 1.0;
  const auto px = [&](double tt) { return plot.x + int((tt - t_min) / (t_max - t_min) * plot.width); };
  const auto py = [&](double v) { return plot.y + plot.height - int(v / y_max * plot.height); };
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0));
  cv::line(img, cv::Point(px(0), plot.y), cv::Point(px(0), plot.y + plot.height), cv::Scalar(180, 180, 180));
  for (int s = 0; s <= int(kAfter); s += 2)
    cv::putText(img, std::to_string(s), cv::Point(px(s) - 4, plot.y + plot.height + 14), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(0, 0, 0));
  cv::putText(img, examples::fixed(y_max, y_max < 1 ? 2 : 0), cv::Point(2, plot.y + 8), cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "0", cv::Point(36, plot.y + plot.height), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
  cv::putText(img, title, cv::Point(plot.x, 15), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  for (std::size_t k = 0; k < recs.size(); ++k) {
    const json& s = recs[k]->at("series");
    const auto& ts = s.at("t_s");
    const auto& vs = s.at(key);
    for (std::size_t i = 1; i < ts.size(); ++i)
      cv::line(img, cv::Point(px(ts[i - 1]), py(vs[i - 1])), cv::Point(px(ts[i]), py(vs[i])), kColour[k % kColours], 1,
               cv::LINE_AA);
  }
  return img;
}

void drawFigure(const std::vector<json>& recs, const std::filesystem::path& path) {
  std::map<std::string, std::vector<const json*>> by;
  std::vector<std::string> order;
  for (const json& r : recs) {
    if (!r.at("held").get<bool>()) continue;
    const std::string b = r.at("box");
    if (!by.count(b)) order.push_back(b);
    by[b].push_back(&r);
  }
  if (order.empty()) return;
  std::vector<cv::Mat> columns;
  for (const std::string& b : order) {
    const json& first = *by[b].front();
    cv::Mat head(46, 420, CV_8UC3, cv::Scalar(255, 255, 255));
    const auto& sz = first.at("size_m");
    cv::putText(head,
                b + " box " + examples::fixed(sz[0], 2) + " x " + examples::fixed(sz[1], 2) + " x " +
                    examples::fixed(sz[2], 2) + " m, " + examples::fixed(first.at("mass_kg"), 2) + " kg",
                cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    int x = 10;
    for (std::size_t k = 0; k < by[b].size(); ++k) {
      const std::string d = by[b][k]->at("disturbance");
      cv::putText(head, d, cv::Point(x, 40), cv::FONT_HERSHEY_SIMPLEX, 0.36, kColour[k % kColours]);
      x += 102;
    }
    std::vector<cv::Mat> parts{head, panel(by[b], "displacement_mm", "box displacement from rest (mm, truth)"),
                               panel(by[b], "error_mm", "servo's box error |x_b - x_d| (mm, measured)"),
                               panel(by[b], "f_b_N", "|f_b| equilibrating force (N, commanded)"),
                               panel(by[b], "t_b_N", "|t_b| interaction force (N, commanded)")};
    cv::Mat col;
    cv::vconcat(parts, col);
    columns.push_back(col);
  }
  cv::Mat fig;
  cv::hconcat(columns, fig);
  cv::Mat foot(24, fig.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(foot, "time from the disturbance (s); grey: the disturbance begins", cv::Point(10, 16),
              cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  cv::vconcat(std::vector<cv::Mat>{fig, foot}, fig);
  examples::writeImage(path, fig);
}

std::string num(const json& r, const char* key, int digits = 0) {
  return r.contains(key) ? examples::fixed(r.at(key).get<double>(), digits) : "—";
}

void writeReport(const std::vector<json>& recs, const std::string& command, double wall,
                 const examples::OutputDir& out) {
  std::ostringstream md;
  int held = 0, restored = 0, kept = 0;
  for (const json& r : recs) {
    held += r.at("held").get<bool>();
    restored += r.value("restored", false);
    kept += r.value("still_held", false);
  }
  md << "# BimanualServo under a person's disturbance on the simulated Domo (thesis §10.2.2, Fig. 10-8)\n\n"
     << "Generated by `" << command << "` from " << recs.size()
     << " trial records (`bimanual.jsonl`, one JSON line per trial with its time series; `--from` remakes this "
        "page and the figure from them)"
     << (wall > 0 ? ", in " + examples::fixed(wall / 60.0, 1) + " min wall" : std::string()) << ".\n\n"
     << "## What is simulated, and how\n\n"
     << "Each trial is BimanualFixture on the simulated Domo as `domo_bimanual_fixture` runs it (the shared "
        "set-up of examples/support/bimanual_rig): the person stands 1.25 m in front, PersonDetect finds the face "
        "on the rendered right-eye frames, \"hold this\" raises the skill, BimanualCue raises both arms, and a "
        "fixture puts the box between the palms of the cue posture (pressed 1 cm into the right palm and held "
        "there until BimanualServo holds it, in place of the person's hand). From then on only the palms hold "
        "the box: BimanualServo squeezes it with the virtual springs (k_f 150 N/m, Δθ = σJᵀf) and servoes its "
        "centre to the fixed point toward the person. After "
     << examples::fixed(kSettle, 0) << " s of holding and " << examples::fixed(kRest, 0)
     << " s of rest (the rest position and rest error are that second's), the simulated person disturbs the box "
        "with the right hand: **displace** grips it with a 1000 N/m spring, moves it toward themselves by the "
        "distance over 2 s and lets go; **pull** pulls it toward themselves with 10 N for 2 s. "
     << examples::fixed(kAfter, 0)
     << " s are recorded from the disturbance on.\n\n"
        "The forces are BimanualServo's **commanded** virtual-spring forces (its result each tick: ‖f_b‖ and "
        "‖m_b‖ the resultant and moment of the two palm springs, ‖t_b‖ their interaction, the squeeze), not "
        "measured ones — the simulated Domo's joint torque sensing is not resolved into palm forces here. The "
        "box error ‖x_b − x_d‖ is the servo's, from the forward kinematics of the measured joints. The box's "
        "**displacement** from its rest position and its **slip** in the palms (the box centre relative to the "
        "palms' midpoint) are the simulator's truth and only score. **Restored**: the box's mean displacement "
        "over the last "
     << examples::fixed(kFinal, 1) << " s below " << examples::fixed(1000 * kRestored, 0)
     << " mm; **restored at**: the time after which it stayed below that (0.0: it never left that band). **Still "
        "held**: at the end "
        "BimanualServo still holds in the same grasp (no re-grasp), the box has slipped less than "
     << examples::fixed(1000 * kSlip, 0)
     << " mm in the palms. **Bottom above the table**: the box's bottom above the table top at rest (truth): 0 "
        "says the table, not the palms alone, carries the held box.\n\n"
     << "z_b (the held box's target height) "
     << examples::fixed(recs.empty() ? 0.0 : recs.front().value("z_b_m", 0.0), 2) << " m.\n\n"
     << "| box | size (m) | mass (kg) | disturbance | held | rest error (mm) | peak displacement (mm) | peak servo "
        "error (mm) | final displacement (mm) | final error (mm) | restored (at, s) | max slip (mm) | still held | "
        "bottom above the table at rest (mm) | ‖t_b‖ at rest (N) | min ‖t_b‖ after (N) | peak ‖f_b‖ (N) | peak ‖m_b‖ "
        "(N m) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& r : recs) {
    const auto& sz = r.at("size_m");
    md << "| " << r.at("box").get<std::string>() << " | " << examples::fixed(sz[0], 2) << " × "
       << examples::fixed(sz[1], 2) << " × " << examples::fixed(sz[2], 2) << " | "
       << examples::fixed(r.at("mass_kg"), 2) << " | " << r.at("disturbance").get<std::string>() << " | "
       << (r.at("held").get<bool>() ? "yes" : "**no**") << " | ";
    if (r.at("held").get<bool>()) {
      md << num(r, "rest_error_mm") << " | " << num(r, "peak_displacement_mm") << " | " << num(r, "peak_error_mm")
         << " | " << num(r, "final_displacement_mm") << " | " << num(r, "final_error_mm") << " | "
         << (r.at("restored").get<bool>() ? "yes (" + num(r, "restored_at_s", 1) + ")" : std::string("**no**")) << " | "
         << num(r, "max_slip_mm") << " | " << (r.at("still_held").get<bool>() ? "yes" : "**no**") << " | "
         << num(r, "rest_clearance_mm") << " | " << num(r, "rest_t_b_N", 1) << " | " << num(r, "min_t_b_N", 1) << " | "
         << num(r, "peak_f_b_N", 1) << " | " << num(r, "peak_m_b_Nm", 2) << " |\n";
    } else {
      md << "— (" << r.value("stage", std::string("?")) << ", attempt " << r.value("attempts", 0)
         << ") | — | — | — | — | — | — | — | — | — | — | — | — |\n";
    }
  }
  md << "\n"
     << held << " of " << recs.size() << " boxes held, " << restored << " restored to their rest position, " << kept
     << " still held in the same grasp at the end.\n\n"
     << "## The thesis\n\n"
     << "§10.2.2: three boxes of different sizes (Fig. 10-7) were each \"grasped and servoed to a fixed position "
        "for 8-10 seconds. A person applied external disturbances of the box of up to 0.2m while the controller "
        "maintained its grasp and restored the box position.\" Fig. 10-8 is a plot without printed values, for "
        "one of the boxes over 8 s: (top) the person displaced the box from its rest position by up to 0.2 m; "
        "(middle) the controller responded with equilibrating moments ‖m_b‖ and forces ‖f_b‖ to restore its "
        "position; (bottom) the interaction force ‖t_b‖ was maintained throughout, although it \"momentarily "
        "approach[es] zero in several places\", and the grasp stayed stable, \"likely due to adaptation of the "
        "fingers and wrist to the displaced surface\". The thesis's forces are the controller's (the virtual "
        "springs entered as joint biases), as ours are; it gives no box masses.\n\n"
     << "![Fig. 10-8 on the simulated Domo](bimanual.png)\n\n"
     << "One column per held box, its disturbances in colour. Top to bottom: the displacement from rest (the "
        "simulator's truth; Fig. 10-8 top), the servo's measured box error, ‖f_b‖ (Fig. 10-8 middle) and ‖t_b‖ "
        "(Fig. 10-8 bottom), both commanded by BimanualServo. ‖m_b‖ (Fig. 10-8 middle) is not drawn: it is 0 "
        "in every record (the peak column above), since both springs pull toward the same centre x_d and "
        "their moments about x_b cancel. ‖f_b‖ is bounded at 2k_f × 2 cm = 6 N (`max_box_error`, "
        "docs/two-hands.md).\n";
  out.writeText("bimanual.md", md.str());
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  double height = 0.0;
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
  examples::TrialOptions trials;
  CLI::App app{
      "BimanualServo under a person's disturbances for boxes of several sizes and masses (thesis §10.2.2, "
      "Fig. 10-8): writes bimanual.md, bimanual.png and bimanual.jsonl into the report folder.",
      "domo_bimanual_experiment"};
  app.add_option("--height", height, "z_b of the held box's centre, m (0: BimanualServo's 0.20 m)")
      ->check(CLI::Range(0.0, 0.4))
      ->capture_default_str();
  app.add_option("--report", report, "report folder")->capture_default_str();
  app.add_flag("--quick", quick, "one box, one disturbance; exits non-zero unless it is held, restored and still held");
  examples::addTrialOptions(app, trials);
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_bimanual_experiment", [&] {
    const examples::OutputDir out(report);
    const std::vector<Spec> specs = plan(quick, height);
    const examples::TrialRun run =
        examples::runOrReadTrials(trials, specs.size(), out.file("bimanual.jsonl").string(), [&](std::size_t k) {
          const json r = runTrial(specs[k]);
          std::fprintf(stderr, "trial %zu: %s box, %s: held %d, peak %s mm, final %s mm, still held %d\n", k,
                       specs[k].box.name, specs[k].disturbance.name, int(r.at("held").get<bool>()),
                       num(r, "peak_displacement_mm").c_str(), num(r, "final_displacement_mm").c_str(),
                       int(r.value("still_held", false)));
          return r.dump();
        });
    const std::vector<std::string>& lines = run.lines;
    const double wall = run.wall_seconds;
    const std::vector<json> recs = examples::parseRecords(lines);
    drawFigure(recs, out.file("bimanual.png"));
    std::string command = quick ? "domo_bimanual_experiment --quick" : "domo_bimanual_experiment";
    if (height > 0) command += " --height " + examples::fixed(height, 2);
    writeReport(recs, command, wall, out);
    std::printf("%zu trials; report in %s\n", recs.size(), out.file("bimanual.md").c_str());
    if (!quick) return 0;
    for (const json& r : recs)
      if (!r.value("restored", false) || !r.value("still_held", false)) return 3;
    return 0;
  });
}

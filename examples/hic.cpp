// domo_hic [--out DIR]: regenerates the Head Injury Criterion analysis of thesis §4.6.1, Fig. 4-13.
//
// For the five configurations of Fig. 4-13 (caption parameters) it computes the HIC at 1 m/s and the
// hand speed vmax that gives HIC = 100, puts the thesis's numbers beside ours, says where a thesis
// number does not follow from its own formula and parameters (and what parameter value would
// reproduce it), and draws the HIC-versus-hand-speed curves. Writes DIR/hic.md, DIR/hic.png and
// DIR/hic.log (default DIR: out/hic).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/safety/contact_limits.hpp"
#include "domo/safety/hic.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"
#include "support/output.hpp"
#include "support/text.hpp"

namespace {

using domo::examples::fixed;
using domo::safety::HicConfiguration;
using domo::safety::HicParams;

constexpr double kTargetHic = 100.0;    // "generally safe for human contact" (§4.6.1)
constexpr double kFatalHic = 1000.0;    // "potentially fatal" (§4.6.1)
constexpr double kRelTolerance = 0.01;  // a thesis HIC within 1 % of ours "follows from the formula"

struct Row {
  const HicConfiguration* config;
  double mrob;                  // effective robot mass [kg]
  double hic_1ms;               // ours at 1 m/s
  double vmax;                  // ours for HIC 100 [m/s]
  double vmax_from_thesis_hic;  // (100 / HIC_thesis)^{2/5}: what the thesis's own HIC implies
  double hic_from_thesis_vmax;  // 100 / v_thesis^{5/2}: the HIC at 1 m/s the thesis's vmax implies
  double implied_mrob;          // Mrob that reproduces the thesis's HIC at 1 m/s
};

std::string pct(double ours, double thesis) {
  std::ostringstream os;
  os << std::showpos << std::fixed << std::setprecision(1) << 100.0 * (ours - thesis) / thesis << " %";
  return os.str();
}

// How a value relates to a table entry given to two decimals: "rounded", "truncated" or "" (neither).
std::string twoDecimals(double exact, double table) {
  if (std::abs(std::round(exact * 100.0) / 100.0 - table) < 1e-9) return "rounded";
  if (std::abs(std::floor(exact * 100.0) / 100.0 - table) < 1e-9) return "truncated";
  return "";
}

std::string describe(const HicParams& p) {
  std::ostringstream os;
  if (p.robot_mass_override > 0.0) {
    os << "Mrob = " << p.robot_mass_override << " kg (given)";
  } else {
    os << "Mlink = " << p.link_mass << " kg, Ks = "
       << (std::isinf(p.drive_stiffness) ? std::string("∞ (stiff drive)")
                                         : fixed(p.drive_stiffness / 1e3, 0) + " kN/m");
  }
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// The plot (OpenCV drawing): HIC on a log axis against hand speed 0-2 m/s.

struct Plot {
  int width = 1100, height = 720;
  int left = 100, right = 30, top = 60, bottom = 80;
  double vmin = 0.0, vmax = 2.0;
  double log_min = 0.0, log_max = 4.0;  // HIC 1 .. 10^4

  int x(double v) const {
    return left + static_cast<int>(std::lround((v - vmin) / (vmax - vmin) * (width - left - right)));
  }
  int y(double hic) const {
    const double l = std::log10(std::max(hic, 1e-12));
    return top + static_cast<int>(std::lround((log_max - l) / (log_max - log_min) * (height - top - bottom)));
  }
};

void dashedLine(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& color, int thickness) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int dash = 12, gap = 8;
  for (double s = 0.0; s < len; s += dash + gap) {
    const double e = std::min(len, s + dash);
    const cv::Point p(a.x + static_cast<int>((b.x - a.x) * s / len), a.y + static_cast<int>((b.y - a.y) * s / len));
    const cv::Point q(a.x + static_cast<int>((b.x - a.x) * e / len), a.y + static_cast<int>((b.y - a.y) * e / len));
    cv::line(img, p, q, color, thickness, cv::LINE_AA);
  }
}

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, const cv::Scalar& color, int thickness = 1) {
  cv::putText(img, s, org, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
}

cv::Mat drawPlot(const std::vector<Row>& rows) {
  const Plot P;
  cv::Mat img(P.height, P.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225), minor_grid(242, 242, 242);
  const int x0 = P.x(P.vmin), x1 = P.x(P.vmax), y0 = P.y(1.0), y1 = P.y(1e4);

  // Grid: decades and their 2..9 subdivisions, speed every 0.25 m/s.
  for (int d = 0; d < 4; ++d) {
    for (int k = 2; k <= 9; ++k) {
      const int yy = P.y(k * std::pow(10.0, d));
      cv::line(img, {x0, yy}, {x1, yy}, minor_grid, 1);
    }
  }
  for (int d = 0; d <= 4; ++d) cv::line(img, {x0, P.y(std::pow(10.0, d))}, {x1, P.y(std::pow(10.0, d))}, grid, 1);
  for (int i = 0; i <= 8; ++i) cv::line(img, {P.x(0.25 * i), y0}, {P.x(0.25 * i), y1}, grid, 1);

  // Reference lines HIC = 100 and HIC = 1000.
  const cv::Scalar safe(40, 150, 40), fatal(30, 30, 200);
  dashedLine(img, {x0, P.y(kTargetHic)}, {x1, P.y(kTargetHic)}, safe, 2);
  dashedLine(img, {x0, P.y(kFatalHic)}, {x1, P.y(kFatalHic)}, fatal, 2);
  text(img, "HIC 100: generally safe", {x0 + 12, P.y(kTargetHic) - 8}, 0.55, safe, 1);
  text(img, "HIC 1000: potentially fatal", {x0 + 12, P.y(kFatalHic) - 8}, 0.55, fatal, 1);

  // Curves (colours in BGR).
  const std::array<cv::Scalar, 5> colors = {cv::Scalar(180, 90, 20), cv::Scalar(30, 150, 240), cv::Scalar(60, 160, 60),
                                            cv::Scalar(150, 60, 150), cv::Scalar(40, 40, 200)};
  for (std::size_t c = 0; c < rows.size(); ++c) {
    std::vector<cv::Point> pts;
    for (int i = 0; i <= 400; ++i) {
      const double v = P.vmin + (P.vmax - P.vmin) * i / 400.0;
      const double h = rows[c].hic_1ms * std::pow(v, 2.5);
      if (h < 1.0 || h > 1e4) continue;  // outside the axis
      pts.emplace_back(P.x(v), P.y(h));
    }
    cv::polylines(img, pts, false, colors[c], 2, cv::LINE_AA);
    // Our vmax for HIC 100 (filled) and the thesis's (hollow).
    cv::circle(img, {P.x(rows[c].vmax), P.y(kTargetHic)}, 5, colors[c], cv::FILLED, cv::LINE_AA);
    cv::circle(img, {P.x(rows[c].config->thesis_vmax_hic100), P.y(kTargetHic)}, 6, colors[c], 1, cv::LINE_AA);
  }

  // Axes, ticks, tick labels.
  cv::rectangle(img, {x0, y1}, {x1, y0}, black, 1);
  for (int i = 0; i <= 8; ++i) {
    const int xx = P.x(0.25 * i);
    cv::line(img, {xx, y0}, {xx, y0 + 6}, black, 1);
    const std::string lbl = fixed(0.25 * i, 2);
    const cv::Size s = textSize(lbl, 0.5);
    text(img, lbl, {xx - s.width / 2, y0 + 24}, 0.5, black);
  }
  for (int d = 0; d <= 4; ++d) {
    const int yy = P.y(std::pow(10.0, d));
    cv::line(img, {x0 - 7, yy}, {x0, yy}, black, 1);
    const std::string lbl = std::to_string(static_cast<int>(std::lround(std::pow(10.0, d))));
    const cv::Size s = textSize(lbl, 0.5);
    text(img, lbl, {x0 - 12 - s.width, yy + s.height / 2}, 0.5, black);
    if (d < 4) {
      for (int k = 2; k <= 9; ++k) {
        const int ym = P.y(k * std::pow(10.0, d));
        cv::line(img, {x0 - 4, ym}, {x0, ym}, black, 1);
      }
    }
  }
  // Axis labels; the vertical one is drawn into a strip and rotated.
  const std::string xlabel = "hand speed at impact v (m/s)";
  const cv::Size xs = textSize(xlabel, 0.65);
  text(img, xlabel, {(x0 + x1) / 2 - xs.width / 2, P.height - 25}, 0.65, black);
  const std::string ylabel = "HIC (log scale)";
  const cv::Size ys = textSize(ylabel, 0.65);
  cv::Mat strip(ys.height + 12, ys.width + 8, CV_8UC3, cv::Scalar(255, 255, 255));
  text(strip, ylabel, {4, ys.height + 4}, 0.65, black);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int ry = (y0 + y1) / 2 - rotated.rows / 2;
  rotated.copyTo(img(cv::Rect(18, ry, rotated.cols, rotated.rows)));
  const std::string title = "Head Injury Criterion vs hand speed (thesis 4.6.1, Fig. 4-13)";
  const cv::Size ts = textSize(title, 0.75, 2);
  text(img, title, {P.width / 2 - ts.width / 2, 35}, 0.75, black, 2);

  // Legend (bottom right, inside the axes, where the curves are above the box).
  std::vector<std::string> entries;
  for (const Row& r : rows) entries.push_back(std::string(r.config->name) + "  (Mrob " + fixed(r.mrob, 2) + " kg)");
  entries.push_back("vmax at HIC 100: ours (filled), thesis (hollow)");
  int text_w = 0;
  for (const std::string& e : entries) text_w = std::max(text_w, textSize(e, 0.5).width);
  const int line_h = 24, lw = 55 + text_w + 12, lh = line_h * static_cast<int>(entries.size()) + 12;
  const int lx = x1 - lw - 15, ly = y0 - lh - 15;
  cv::rectangle(img, {lx, ly}, {lx + lw, ly + lh}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, {lx, ly}, {lx + lw, ly + lh}, cv::Scalar(160, 160, 160), 1);
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const int yy = ly + 20 + line_h * static_cast<int>(c);
    cv::line(img, {lx + 10, yy - 5}, {lx + 45, yy - 5}, colors[c], 3, cv::LINE_AA);
    text(img, entries[c], {lx + 55, yy}, 0.5, black);
  }
  const int yy = ly + 20 + line_h * static_cast<int>(rows.size());
  cv::circle(img, {lx + 20, yy - 5}, 5, black, cv::FILLED, cv::LINE_AA);
  cv::circle(img, {lx + 38, yy - 5}, 6, black, 1, cv::LINE_AA);
  text(img, entries.back(), {lx + 55, yy}, 0.5, black);
  return img;
}

// ---------------------------------------------------------------------------------------------

}  // namespace

int writeAnalysis(const std::filesystem::path& out_dir);

/// The HIC speed limits in ISO/TS 15066 terms (docs/safety.md, "ISO/TS 15066"): for the hand and the
/// chest, the transient-contact speed limit for the configuration's effective mass (bare, and with the
/// arm covering in series) and the contact force at the HIC-100 speed beside the transient limit.
std::string iso15066Section(const std::vector<Row>& rows) {
  namespace s = domo::safety;
  const s::BodyRegion& hand = s::bodyRegion("hands and fingers");
  const s::BodyRegion& chest = s::bodyRegion("chest");
  std::ostringstream md;
  md << "## The same speeds in ISO/TS 15066 terms (transient contact, hand and chest)\n\n"
     << "ISO/TS 15066:2016 Annex A limits transient contact with the hand and the chest to "
     << fixed(hand.transientForce(), 0) << " N (twice Table A.2's quasi-static " << fixed(hand.quasi_static_force, 0)
     << " N); its two-body model gives the contact force F = v √(μ k), μ = (1/m_H + 1/m_R)^{-1}, with "
     << "Table A.3's m_H = " << hand.effective_mass << " kg, k = " << fixed(hand.spring_constant / 1e3, 0)
     << " kN/m (hand) and m_H = " << chest.effective_mass << " kg, k = " << fixed(chest.spring_constant / 1e3, 0)
     << " kN/m (chest). m_R is the configuration's Mrob; \"covered\" puts the arm covering's Kcov = 25 kN/m "
     << "in series with k (the HIC model's covering). The head admits no transient contact under ISO/TS 15066, "
     << "so HIC is the only figure for it. Computed by `include/domo/safety/contact_limits.hpp`; nothing is "
     << "simulated.\n\n"
     << "| configuration | Mrob (kg) | HIC-100 vmax (m/s) | ISO vmax hand: bare / covered (m/s) | "
        "ISO vmax chest: bare / covered (m/s) | F at HIC-100 vmax, bare: hand / chest (N) |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    md << "| " << r.config->name << " | " << fixed(r.mrob, 3) << " | " << fixed(r.vmax, 3) << " | "
       << fixed(s::transientSpeedLimit(hand, r.mrob), 2) << " / "
       << fixed(s::transientSpeedLimit(hand, r.mrob, 25e3), 2) << " | "
       << fixed(s::transientSpeedLimit(chest, r.mrob), 2) << " / "
       << fixed(s::transientSpeedLimit(chest, r.mrob, 25e3), 2) << " | "
       << fixed(s::transientContactForce(hand, r.mrob, r.vmax), 0) << " / "
       << fixed(s::transientContactForce(chest, r.mrob, r.vmax), 0) << " |\n";
  }
  const Row& domo = rows.front();
  md << "\nFor Domo the HIC-100 speed (" << fixed(domo.vmax, 3) << " m/s) is below both transient limits even "
     << "against the bare body (hand " << fixed(s::transientSpeedLimit(hand, domo.mrob), 2) << " m/s, chest "
     << fixed(s::transientSpeedLimit(chest, domo.mrob), 2) << " m/s): a contact at that speed presses the hand with "
     << fixed(s::transientContactForce(hand, domo.mrob, domo.vmax), 0) << " N and the chest with "
     << fixed(s::transientContactForce(chest, domo.mrob, domo.vmax), 0) << " N of the "
     << fixed(chest.transientForce(), 0) << " N allowed.";
  std::vector<std::string> chest_binds;
  for (const Row& r : rows)
    if (s::transientSpeedLimit(chest, r.mrob) <= r.vmax + 0.005) chest_binds.emplace_back(r.config->name);
  if (!chest_binds.empty()) {
    md << " The bare chest's transient limit is at or below the HIC-100 speed (to the table's 0.01 m/s) for:";
    for (std::size_t i = 0; i < chest_binds.size(); ++i) md << (i ? ";" : "") << " " << chest_binds[i];
    md << " — the chest's 40 kg lets nearly all of a heavy Mrob into μ, where the head's 4 kg does not.";
  }
  md << "\n\n";
  return md.str();
}

int main(int argc, char** argv) {
  std::string out_dir = "out/hic";
  CLI::App app{
      "Regenerates the HIC table and curves of thesis Fig. 4-13 (section 4.6.1): writes DIR/hic.md, "
      "DIR/hic.png and DIR/hic.log.",
      "domo_hic"};
  app.add_option("--out", out_dir, "output folder DIR")->capture_default_str();
  if (const auto code = domo::examples::parseCommandLine(app, argc, argv)) return *code;
  return domo::examples::reportErrors("domo_hic", [&] { return writeAnalysis(out_dir); });
}

int writeAnalysis(const std::filesystem::path& out_dir) {
  const auto t_start = std::chrono::steady_clock::now();
  const domo::examples::OutputDir out(out_dir);

  const auto configs = domo::safety::fig413Configurations();
  const HicParams& domo_params = configs[0].params;
  std::vector<Row> rows;
  for (const HicConfiguration& c : configs) {
    Row r{};
    r.config = &c;
    r.mrob = domo::safety::effectiveRobotMass(c.params);
    r.hic_1ms = domo::safety::headInjuryCriterion(c.params, 1.0);
    r.vmax = domo::safety::speedForHic(c.params, kTargetHic);
    r.vmax_from_thesis_hic = std::pow(kTargetHic / c.thesis_hic_at_1ms, 0.4);
    r.hic_from_thesis_vmax = kTargetHic / std::pow(c.thesis_vmax_hic100, 2.5);
    r.implied_mrob =
        domo::safety::robotMassForHic(c.params.covering_stiffness, c.params.operator_mass, 1.0, c.thesis_hic_at_1ms);
    rows.push_back(r);
  }

  // ---- the report ----
  std::ostringstream md, log;
  md << "# Head Injury Criterion (thesis §4.6.1, Fig. 4-13)\n\n"
     << "Generated by `domo_hic --out " << out_dir.string() << "` (examples/hic.cpp) from "
     << "`domo::safety::headInjuryCriterion` (include/domo/safety/hic.hpp). Do not edit by hand.\n\n"
     << "**What is simulated, and how.** Nothing is: the table and the plot are the formula evaluated with the "
        "thesis's parameters (no collision is simulated), so they check the implementation of §4.6.1 against Fig. "
        "4-13, not the robot.\n\n"
     << "Formula (§4.6.1, after Bicchi and Tonietti 2004):\n\n"
     << "    HIC  = 2 (2/π)^{3/2} (Kcov/Moper)^{3/4} (Mrob/(Mrob+Moper))^{7/4} v^{5/2}\n"
     << "    Mrob = Mlink + Ks/(Ks+γ) Mrot\n\n"
     << "Parameters (Fig. 4-13 caption): Ks = " << fixed(domo_params.drive_stiffness / 1e3, 0)
     << " kN/m, γ = " << fixed(domo_params.joint_stiffness / 1e3, 0)
     << " kN/m, Kcov = " << fixed(domo_params.covering_stiffness / 1e3, 0)
     << " kN/m, Moper = " << domo_params.operator_mass << " kg, Mrotor = " << domo_params.rotor_mass
     << " kg; Mlink = 2.8 kg (Domo, cable drive) or "
     << "4.6 kg (non-cable-drive); Puma 560 Mrob ≈ 25 kg (Zinn et al. 2004).\n\n"
     << "Interpretation of **non-SEA**: a stiff drivetrain, Ks → ∞, so Ks/(Ks+γ) = 1 and the whole rotor "
     << "mass adds to the link (Mrob = Mlink + Mrot). This reading reproduces the thesis's non-SEA "
     << "HIC values to within 0.2 %; the alternative reading Ks = γ (a drivetrain as stiff as the "
     << "joint) would give Mrob = Mlink + Mrot/2 and HIC "
     << fixed(domo::safety::headInjuryCriterion(8.8, 25e3, 4.0, 1.0), 0) << " for Domo, far from 469.\n\n";

  md << "## The table of Fig. 4-13, thesis beside ours\n\n"
     << "| configuration | drivetrain | Mrob (kg) | HIC at 1 m/s: thesis | ours | difference | "
        "vmax for HIC 100 (m/s): thesis | ours | difference |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    md << "| " << r.config->name << " | " << describe(r.config->params) << " | " << fixed(r.mrob, 3) << " | "
       << fixed(r.config->thesis_hic_at_1ms, 0) << " | " << fixed(r.hic_1ms, 1) << " | "
       << pct(r.hic_1ms, r.config->thesis_hic_at_1ms) << " | " << fixed(r.config->thesis_vmax_hic100, 2) << " | "
       << fixed(r.vmax, 3) << " | " << pct(r.vmax, r.config->thesis_vmax_hic100) << " |\n";
  }

  // Which of the table's ten numbers follow from the formula and the caption's parameters. vmax is
  // given to two decimals; the table's stiff-drive values are the exact ones truncated, so a vmax
  // "follows" when it equals ours rounded or truncated to two decimals.
  std::ostringstream findings;
  int follow = 0, not_follow = 0;
  std::vector<std::string> failing;
  for (const Row& r : rows) {
    const HicConfiguration& c = *r.config;
    const bool hic_ok = std::abs(r.hic_1ms - c.thesis_hic_at_1ms) <= kRelTolerance * c.thesis_hic_at_1ms;
    const std::string v_ours = twoDecimals(r.vmax, c.thesis_vmax_hic100);
    const std::string v_self = twoDecimals(r.vmax_from_thesis_hic, c.thesis_vmax_hic100);
    findings << "- **" << c.name << "**. ";
    if (hic_ok) {
      ++follow;
      findings << "HIC " << fixed(c.thesis_hic_at_1ms, 0) << " follows from the formula (ours " << fixed(r.hic_1ms, 1)
               << ", " << pct(r.hic_1ms, c.thesis_hic_at_1ms) << "). ";
    } else {
      ++not_follow;
      failing.push_back("HIC of \"" + std::string(c.name) + "\"");
      findings << "HIC " << fixed(c.thesis_hic_at_1ms, 0) << " does **not** follow: the formula gives "
               << fixed(r.hic_1ms, 1) << ", " << pct(r.hic_1ms, c.thesis_hic_at_1ms)
               << " against the thesis. *What would reproduce the thesis's figure (not used):* Mrob = "
               << fixed(r.implied_mrob, 3) << " kg instead of " << fixed(r.mrob, 3) << " kg";
      if (c.params.robot_mass_override <= 0.0 && !std::isinf(c.params.drive_stiffness)) {
        const double ks = domo::safety::driveStiffnessForMass(r.implied_mrob, c.params.link_mass, c.params.rotor_mass,
                                                              c.params.joint_stiffness);
        if (std::isfinite(ks)) {
          findings << ", i.e. Ks = " << fixed(ks / 1e3, 1) << " kN/m instead of "
                   << fixed(c.params.drive_stiffness / 1e3, 0) << " kN/m";
        } else {
          const double coupled =
              domo::safety::rotorCoupling(c.params.drive_stiffness, c.params.joint_stiffness) * c.params.rotor_mass;
          findings << ". That is below Mlink = " << c.params.link_mass
                   << " kg, so no drivetrain stiffness gives it (even Ks = 0, Mrob = Mlink, gives HIC "
                   << fixed(domo::safety::headInjuryCriterion(c.params.link_mass, c.params.covering_stiffness,
                                                              c.params.operator_mass, 1.0),
                            1)
                   << "); with Ks = " << fixed(c.params.drive_stiffness / 1e3, 0)
                   << " kN/m it needs Mlink = " << fixed(r.implied_mrob - coupled, 3) << " kg instead of "
                   << c.params.link_mass << " kg";
        }
      }
      findings << ". ";
    }
    if (!v_ours.empty()) {
      ++follow;
      findings << "vmax " << fixed(c.thesis_vmax_hic100, 2) << " m/s follows: ours is " << fixed(r.vmax, 4) << " m/s, "
               << v_ours << " to two decimals.";
    } else {
      ++not_follow;
      failing.push_back("vmax of \"" + std::string(c.name) + "\"");
      findings << "vmax " << fixed(c.thesis_vmax_hic100, 2) << " m/s does **not** follow from the formula: ours is "
               << fixed(r.vmax, 4) << " m/s (" << pct(r.vmax, c.thesis_vmax_hic100) << " against the thesis)";
      if (!v_self.empty()) {
        findings << "; it does follow from the thesis's own HIC " << fixed(c.thesis_hic_at_1ms, 0) << " ((100/"
                 << fixed(c.thesis_hic_at_1ms, 0) << ")^{2/5} = " << fixed(r.vmax_from_thesis_hic, 4) << " m/s, "
                 << v_self << "), so it inherits that error.";
      } else {
        const double m = domo::safety::robotMassForHic(c.params.covering_stiffness, c.params.operator_mass, 1.0,
                                                       r.hic_from_thesis_vmax);
        findings << "; nor does it follow from the thesis's own HIC " << fixed(c.thesis_hic_at_1ms, 0) << " ((100/"
                 << fixed(c.thesis_hic_at_1ms, 0) << ")^{2/5} = " << fixed(r.vmax_from_thesis_hic, 4)
                 << " m/s). *What would reproduce it (not used):* HIC " << fixed(r.hic_from_thesis_vmax, 1)
                 << " at 1 m/s, i.e. Mrob = " << fixed(m, 3) << " kg";
        if (c.params.robot_mass_override <= 0.0 && !std::isinf(c.params.drive_stiffness)) {
          const double ks =
              domo::safety::driveStiffnessForMass(m, c.params.link_mass, c.params.rotor_mass, c.params.joint_stiffness);
          if (std::isfinite(ks)) findings << " (Ks = " << fixed(ks / 1e3, 1) << " kN/m)";
        }
        findings << ".";
      }
    }
    findings << "\n";
  }
  md << "\n## Findings: which thesis numbers follow from its formula and parameters\n\n"
     << follow << " of the table's " << (follow + not_follow) << " numbers follow from the §4.6.1 formula "
     << "with the caption's parameters (HIC within " << fixed(100 * kRelTolerance, 0)
     << " %; vmax equal to ours rounded or truncated to the table's two decimals — the table "
     << "truncates). " << not_follow << " do not:";
  for (std::size_t i = 0; i < failing.size(); ++i) md << (i ? ";" : "") << " " << failing[i];
  md << ". Our numbers are the formula's; none is fitted to the thesis.\n\n" << findings.str();
  const double hic_at_084 = domo::safety::headInjuryCriterion(domo_params, 0.84);
  md << "\nThe thesis's DSP speed limit for Domo, 0.84 m/s, gives HIC " << fixed(hic_at_084, 1)
     << " by the formula with the caption's parameters; HIC 100 needs " << fixed(rows[0].vmax, 3)
     << " m/s. `domo::safety::SafetyMonitorParams` keeps the thesis's 0.84 m/s as its default and "
     << "offers `fromHicTarget()` for the computed limit (docs/safety.md).\n\n";
  md << iso15066Section(rows);
  md << "## HIC versus hand speed\n\n![HIC versus hand speed for the five configurations](hic.png)\n\n"
     << "Curves: HIC = HIC(1 m/s) v^{5/2} for each configuration; dashed lines at HIC 100 (generally safe) "
     << "and HIC 1000 (potentially fatal). Filled dots: our vmax for HIC 100; hollow circles: the "
     << "thesis's. The HIC axis is logarithmic so that both reference lines are legible.\n";

  // ---- the plot ----
  const std::filesystem::path png = out.file("hic.png");
  domo::examples::writeImage(png, drawPlot(rows));
  const std::filesystem::path md_path = out.file("hic.md");
  out.writeText("hic.md", md.str());

  // ---- the log ----
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  log << "domo_hic: HIC analysis of thesis section 4.6.1, Fig. 4-13\n";
  log << "HIC scale 2(2/pi)^1.5 (Kcov/Moper)^0.75 = "
      << fixed(domo::safety::hicScale(domo_params.covering_stiffness, domo_params.operator_mass), 3) << "\n";
  for (const Row& r : rows) {
    log << std::left << std::setw(34) << r.config->name << " Mrob " << fixed(r.mrob, 3) << " kg  HIC(1 m/s) "
        << fixed(r.hic_1ms, 2) << " (thesis " << fixed(r.config->thesis_hic_at_1ms, 0) << ", "
        << pct(r.hic_1ms, r.config->thesis_hic_at_1ms) << ")  vmax(HIC 100) " << fixed(r.vmax, 4) << " m/s (thesis "
        << fixed(r.config->thesis_vmax_hic100, 2) << ")\n";
  }
  log << "HIC at the thesis's 0.84 m/s DSP limit: " << fixed(hic_at_084, 2) << "\n";
  log << "thesis numbers following from the formula and parameters: " << follow << " of " << (follow + not_follow)
      << "; not following:";
  for (const std::string& f : failing) log << " [" << f << "]";
  log << "\n";
  log << "wrote " << md_path.string() << ", " << png.string() << " in " << fixed(ms, 1) << " ms\n";
  out.writeText("hic.log", log.str());
  std::cout << log.str();
  return 0;
}

// docs/experiments/contact_detect.md, generated from domo_contact_experiment's trial records.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "domo/learning/contact_detect.hpp"
#include "support/contact_records.hpp"
#include "support/images.hpp"

namespace domo::examples {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string percent(int k, int n) {
  return n == 0 ? "–" : std::to_string(k) + "/" + std::to_string(n) + " (" + fmt("%.0f", 100.0 * k / n) + " %)";
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string ms(double s) { return std::isnan(s) ? "–" : fmt("%.0f ms", 1000.0 * s); }

/// Least-squares slope of y on x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double d = n * sxx - sx * sx;
  return d > 0.0 ? (n * sxy - sx * sy) / d : 0.0;
}

struct Tally {
  int n = 0, motion = 0, force = 0, combined = 0, motion_first = 0, force_first = 0;
  std::vector<double> latency, speed;
  void add(const ContactTrialRecord& c) {
    ++n;
    motion += c.motion.detected;
    force += c.force.detected;
    combined += c.combined.detected;
    if (c.combined.detected) {
      latency.push_back(c.combined.latency);
      const bool m = c.motion.detected, f = c.force.detected;
      if (m && (!f || c.motion.latency <= c.force.latency))
        ++motion_first;
      else if (f)
        ++force_first;
    }
    speed.push_back(c.peak_speed);
  }
  std::string row() const {
    return " | " + std::to_string(n) + " | " + percent(motion, n) + " | " + percent(force, n) + " | " +
           percent(combined, n) + " | " + ms(median(latency)) + " | " + fmt("%.2f", median(speed)) + " |\n";
  }
};

const char* kTallyHeader =
    " | trials | motion detector | force detector | ContactDetect | median latency | median peak ‖JΘ̇‖ (m/s) |\n";

void plotGv(const std::vector<RampMoveRecord>& moves, const learning::ContactMotionDetector& gv,
            const std::filesystem::path& file) {
  const int W = 760, H = 440;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect box(70, 30, W - 110, H - 100);
  const double vtop = 1.2;
  auto px = [&](double k, double v) {
    return cv::Point(box.x + int(k * box.width), box.y + box.height - int(std::clamp(v / vtop, 0.0, 1.0) * box.height));
  };
  cv::rectangle(img, box, cv::Scalar(0, 0, 0));
  std::vector<cv::Point> curve;
  for (int i = 0; i <= 100; ++i) curve.push_back(px(i / 100.0, gv.expectedSpeed(i / 100.0)));
  cv::polylines(img, curve, false, cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
  const std::map<std::string, cv::Scalar> colour = {{"shipped", cv::Scalar(200, 80, 0)},
                                                    {"no HIC speed limit", cv::Scalar(0, 150, 0)},
                                                    {"joint friction", cv::Scalar(0, 140, 255)}};
  for (const RampMoveRecord& m : moves) {
    const cv::Scalar c = colour.count(m.spec.variant) ? colour.at(m.spec.variant) : cv::Scalar(90, 90, 90);
    cv::circle(img, px(m.spec.kps, m.vmax_ab), 4, c, cv::FILLED, cv::LINE_AA);
    cv::circle(img, px(m.spec.kps, m.vmax_ba), 4, c, 1, cv::LINE_AA);
  }
  for (int t = 0; t <= 5; ++t) {
    cv::putText(img, fmt("%.1f", t * 0.2), cv::Point(box.x + int(t * 0.2 * box.width) - 10, box.y + box.height + 18),
                cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
    cv::putText(img, fmt("%.1f", t * 0.2 * vtop), cv::Point(box.x - 34, px(0, t * 0.2 * vtop).y + 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "Kps", cv::Point(box.x + box.width / 2, H - 40), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(img, "max hand speed (m/s)", cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  int y = H - 14, x = 10;
  for (const auto& [name, c] : colour) {
    cv::circle(img, cv::Point(x + 5, y - 4), 4, c, cv::FILLED);
    cv::putText(img, name, cv::Point(x + 14, y), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
    x += 200;
  }
  cv::line(img, cv::Point(x, y - 4), cv::Point(x + 20, y - 4), cv::Scalar(0, 0, 220), 2);
  cv::putText(img, "shipped g_v(Kps)", cv::Point(x + 26, y), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
  writeImage(file, img);
}

}  // namespace

void writeReport(const std::vector<TrialRecord>& records, const OutputDir& report, const std::string& note) {
  const learning::ContactMotionDetector gv = learning::ContactMotionDetector::loadDefault();
  std::vector<ContactTrialRecord> contacts;
  std::vector<FreeReachRecord> frees;
  std::vector<RampMoveRecord> moves;
  int unstable = 0;
  for (const TrialRecord& r : records) {
    if (r.kind == TrialKind::contact) {
      contacts.push_back(r.contact);
      unstable += !r.contact.stable;
    }
    if (r.kind == TrialKind::free_reach) {
      frees.push_back(r.free);
      unstable += !r.free.stable;
    }
    if (r.kind == TrialKind::ramp_move) moves.push_back(r.ramp);
  }
  std::ostringstream md;
  md << "# ContactDetect on the simulated arm: detection, latency and false alarms (thesis §7.2)\n\n"
     << "Generated by `domo_contact_experiment" << (note.empty() ? "" : " " + note)
     << "` (examples/contact_experiment.cpp) from its " << records.size()
     << " trial records in `docs/experiments/contact_detect_records/` (one JSON line per trial; "
        "`--report-only` regenerates this page from them). The detectors are the shipped models "
        "`data/learning/contact_gv.json` and `data/learning/contact_force.json`, trained by `domo_train_contact` "
        "(its report: [contact_training.md](contact_training.md)).\n\n"
     << "**Simulated inputs.** The arm, its SEAs and its DSP controller are the simulated Domo (MuJoCo, 1 kHz); "
        "each trial runs on its own SimRobot. The person is scripted: a push is an external force on the palm or "
        "the middle of the forearm, ramped up and down over 0.2 s and 0.8 s long in all; a grab is a spring-damper "
        "(300 N/m, 2√k N s/m, as the simulated person's `grab_arm`) on the wrist that holds it where it was grabbed "
        "or pulls it 5 or 10 cm over 0.5 s. The labels (when a push or grab acts) come from the simulation. The "
        "detectors see only the measured joint angles, rates and SEA spring torques and the commanded Kps, at "
        "100 Hz; a detector signals after two agreeing cycles (the Slate module's rule). A contact counts as "
        "detected when the detector signals between its onset and 0.3 s after its end; the latency is from the "
        "onset. Mid-reach contacts begin 0.3 s after a step to a canonical posture 0.25 m or more away. The "
        "motion detector only signals for Kps ≤ 0.5 (§7.2.1); the force detector signals at every stiffness "
        "(`ContactDetectParams::force_min_stiffness = 0`). Unstable physics in "
     << unstable << " trials.\n\n@@SUMMARY@@";

  // --- g_v -----------------------------------------------------------------------------------------
  plotGv(moves, gv, report.file("contact_gv_check.png"));
  // Per variant and Kps: the largest vmax over the pairs and both moves (what g_v bounds), per pair.
  std::map<std::string, std::map<double, double>> envelope;
  std::map<double, std::map<int, double>> per_pair;
  std::map<double, double> reference;
  for (const RampMoveRecord& m : moves) {
    const double v = std::max(m.vmax_ab, m.vmax_ba);
    double& e = envelope[m.spec.variant][m.spec.kps];
    e = std::max(e, v);
    if (m.spec.variant == "shipped") {
      per_pair[m.spec.kps][m.spec.pair] = v;
      reference[m.spec.kps] = std::max(reference[m.spec.kps], m.reference_speed);
    }
  }
  md << "## g_v(Kps) and Fig. 7-1\n\ng_v is trained (domo_train_contact) on the largest hand speed, per Kps bin of "
        "0.1, of the ramp experiment's moves: the thesis's pair of targets and eleven runs of random targets "
        "among the canonical postures. Here, the ramp experiment's moves (§7.2.1: wrist targets 0.5 m apart, 3 s "
        "each, from rest) at fixed stiffnesses, on "
     << kRampPairs << " pairs of targets (";
  for (int p = 0; p < kRampPairs; ++p) md << (p ? "; " : "") << rampPair(p).name;
  md << "). vmax is the largest ‖JΘ̇‖ of a pair's two moves; the envelope is the largest over the pairs (the "
        "free-reaching table below compares g_v with the fastest of many more moves). The reference speed is the "
        "largest wrist speed of the DSP's rate-limited joint "
        "reference (Eq. 4.4's θ_desired after the joint speed limits). Two variants of the simulated arm show "
        "what shapes the curve: without the HIC-derived speed limits (§4.6.1), and with a joint-side drivetrain "
        "loss of "
     << fmt("%.1f", kFrictionVariantDamping)
     << " N m s/rad (the shipped arm: 0.05) that the Kps-scaled torque of Eq. 4.4 must overcome.\n\n| Kps | g_v(Kps) "
        "| envelope |";
  for (int p = 0; p < kRampPairs; ++p) md << " " << rampPair(p).name << " |";
  md << " reference speed | envelope, no HIC limit | envelope, joint friction |\n|---|---|---|";
  for (int p = 0; p < kRampPairs; ++p) md << "---|";
  md << "---|---|---|\n";
  auto cell = [&](const std::string& variant, double k) {
    return envelope.count(variant) && envelope[variant].count(k) ? fmt("%.2f", envelope[variant][k]) : std::string("–");
  };
  for (const auto& [k, pairs] : per_pair) {
    md << "| " << fmt("%.2f", k) << " | " << fmt("%.2f", gv.expectedSpeed(k)) << " | " << cell("shipped", k) << " |";
    for (int p = 0; p < kRampPairs; ++p) md << " " << (pairs.count(p) ? fmt("%.2f", pairs.at(p)) : "–") << " |";
    md << " " << fmt("%.2f", reference[k]) << " | " << cell("no HIC speed limit", k) << " | "
       << cell("joint friction", k) << " |\n";
  }
  std::vector<double> gk, gvv;
  for (int i = 1; i <= 10; ++i) {
    gk.push_back(0.1 * i);
    gvv.push_back(gv.expectedSpeed(0.1 * i));
  }
  auto envelopeSlope = [&](const std::string& variant) {
    std::vector<double> xs, ys;
    if (!envelope.count(variant)) return 0.0;
    for (const auto& [k, v] : envelope[variant]) {
      xs.push_back(k);
      ys.push_back(v);
    }
    return slope(xs, ys);
  };
  const double s_ship = envelopeSlope("shipped"), s_fric = envelopeSlope("joint friction");
  md << "\n![max hand speed against Kps](contact_gv_check.png)\n\n*Each move's vmax (filled: A → B, open: B → A) "
        "on the shipped arm and the two variants; red: the shipped g_v.*\n\nLeast-squares slopes d vmax / d Kps of "
        "the envelopes (m/s per unit Kps): g_v "
     << fmt("%+.3f", slope(gk, gvv)) << "; shipped arm " << fmt("%+.3f", s_ship) << "; no HIC speed limit "
     << fmt("%+.3f", envelopeSlope("no HIC speed limit")) << "; joint friction " << fmt("%+.3f", s_fric)
     << ".\n\nIn Fig. 7-1 the maximum hand speed falls as the stiffness is lowered (\"the maximum velocity of "
        "the hand decreases with the manipulator stiffness\"): a positive slope. On the shipped simulated arm the "
        "slope is "
     << fmt("%+.3f", s_ship) << ": vmax "
     << (s_ship < -0.02  ? "rises as the stiffness is lowered"
         : s_ship > 0.02 ? "falls with the stiffness, as in the thesis"
                         : "hardly changes")
     << ". The reason is the DSP's rate-limited reference: the arm tracks the reference, which moves at the joint "
        "speed limits (scaled down by the HIC-derived hand speed limit), and the simulated joints have almost no "
        "loss after the force loop, so even a small Kps gives enough torque (Kps Kpp Kbp) to keep up. Eq. 4.4's "
        "damping −Kps Kpd θ̇ shrinks with Kps while the link inertia does not, so at low stiffness the arm "
        "overshoots the moving reference and vmax rises above the reference speed. Without the HIC limit the "
        "speeds are higher and the shape is the same. With the joint friction variant the slope is "
     << fmt("%+.3f", s_fric)
     << ": once a drivetrain loss has to be overcome by the Kps-scaled torque, the arm can no longer keep up "
        "with the reference at low stiffness and the maximum speed falls with the stiffness, as in Fig. 7-1. "
        "Domo's cable and ballscrew drive trains have such losses; the simulated arm has not (docs/learning.md). "
        "g_v is learned on the shipped simulated arm, so here it does not fall with the stiffness, and it lies near "
        "the HIC-derived hand speed limit (0.84 m/s) because some moves drive the hand at that limit: the motion "
        "detector signals only a contact that moves the hand faster than the arm's own fastest moves.\n\n";

  // --- pushes --------------------------------------------------------------------------------------
  md << "## Pushes\n\n### By condition, stiffness and force\n\n| condition | Kps | force (N)" << kTallyHeader
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::tuple<int, double, double>, Tally> push_cf;
  std::map<std::tuple<int, double, int>, Tally> push_dir;
  std::map<std::tuple<int, double, int>, Tally> push_body;
  Tally all_push, all_grab;
  for (const ContactTrialRecord& c : contacts) {
    const ContactTrialSpec& s = c.spec;
    if (s.action != ContactAction::push) continue;
    push_cf[{int(s.condition), s.kps, s.force}].add(c);
    push_dir[{int(s.condition), s.kps, s.direction}].add(c);
    push_body[{int(s.condition), s.kps, s.on_palm}].add(c);
    all_push.add(c);
  }
  for (const auto& [key, t] : push_cf) {
    md << "| " << toString(ArmCondition(std::get<0>(key))) << " | " << fmt("%.1f", std::get<1>(key)) << " | "
       << fmt("%.0f", std::get<2>(key)) << t.row();
  }
  md << "\n### By direction (all forces)\n\n| condition | Kps | direction" << kTallyHeader
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, t] : push_dir) {
    md << "| " << toString(ArmCondition(std::get<0>(key))) << " | " << fmt("%.1f", std::get<1>(key)) << " | "
       << contactDirectionName(std::get<2>(key)) << t.row();
  }
  md << "\n### By where the push acts (all forces and directions)\n\n| condition | Kps | body" << kTallyHeader
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, t] : push_body) {
    md << "| " << toString(ArmCondition(std::get<0>(key))) << " | " << fmt("%.1f", std::get<1>(key)) << " | "
       << (std::get<2>(key) ? "palm" : "forearm") << t.row();
  }

  // --- grabs ---------------------------------------------------------------------------------------
  md << "\n## Grabs\n\n| condition | Kps | pull (m)" << kTallyHeader << "|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::tuple<int, double, double>, Tally> grab;
  for (const ContactTrialRecord& c : contacts) {
    if (c.spec.action != ContactAction::grab) continue;
    grab[{int(c.spec.condition), c.spec.kps, c.spec.pull}].add(c);
    all_grab.add(c);
  }
  for (const auto& [key, t] : grab) {
    md << "| " << toString(ArmCondition(std::get<0>(key))) << " | " << fmt("%.1f", std::get<1>(key)) << " | "
       << fmt("%.2f", std::get<2>(key)) << t.row();
  }

  int motion_on_release = 0, motion_detected = 0;
  for (const ContactTrialRecord& c : contacts) {
    motion_detected += c.motion.detected;
    motion_on_release += c.motion.detected && c.motion.latency > c.spec.duration;
  }
  md << "\nOf the " << motion_detected << " contacts the motion detector signalled, " << motion_on_release
     << " were signalled only after the force had ended: the compliant arm springs back when it is let go.\n";

  // --- which detector --------------------------------------------------------------------------------
  md << "\n## Which detector fired\n\nOf the contacts ContactDetect detected, the detector that signalled first "
        "(the motion detector when both signalled in the same cycle):\n\n| contact | detected | motion first | "
        "force first | detected by the motion detector at all |\n|---|---|---|---|---|\n";
  auto which = [&](const char* name, const Tally& t) {
    md << "| " << name << " | " << percent(t.combined, t.n) << " | " << percent(t.motion_first, t.combined) << " | "
       << percent(t.force_first, t.combined) << " | " << percent(t.motion, t.n) << " |\n";
  };
  which("pushes", all_push);
  which("grabs", all_grab);
  std::map<std::pair<int, double>, Tally> by_ck;
  for (const ContactTrialRecord& c : contacts) by_ck[{int(c.spec.condition), c.spec.kps}].add(c);
  for (const auto& [key, t] : by_ck) {
    const std::string name = std::string(toString(ArmCondition(key.first))) + ", Kps " + fmt("%.1f", key.second);
    which(name.c_str(), t);
  }

  // --- false alarms --------------------------------------------------------------------------------
  md << "\n## False alarms during free reaching\n\nReaches between canonical postures in front of the body (a new "
        "target every 2 s, commanded as a step; the DSP ramps it), no contact. Signals per minute (rising edges "
        "after two agreeing cycles) with no contact in the simulation; the motion detector is silent above Kps "
        "0.5 by design. Some steps between canonical postures bring the arm against its own body (a real contact, "
        "labelled by the simulation): signals within 0.3 s of such a touch are counted apart, as detected touches, "
        "not as false alarms.\n\n| Kps | minutes | reaches | motion detector /min | force detector /min | "
        "ContactDetect /min | touches of the body (s) | ContactDetect signals at a touch | max ‖JΘ̇‖ (m/s) | "
        "g_v(Kps) | max \\|e\\| pitch/yaw (N m) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<double, FreeReachRecord> fk;
  for (const FreeReachRecord& f : frees) {
    FreeReachRecord& a = fk[f.spec.kps];
    a.spec.kps = f.spec.kps;
    a.seconds += f.seconds;
    a.moves += f.moves;
    a.motion_alarms += f.motion_alarms;
    a.force_alarms += f.force_alarms;
    a.combined_alarms += f.combined_alarms;
    a.combined_contact += f.combined_contact;
    a.contact_seconds += f.contact_seconds;
    a.peak_speed = std::max(a.peak_speed, f.peak_speed);
    a.peak_error = std::max(a.peak_error, f.peak_error);
  }
  for (const auto& [k, a] : fk) {
    const double minutes = a.seconds / 60.0;
    md << "| " << fmt("%.1f", k) << " | " << fmt("%.1f", minutes) << " | " << a.moves << " | "
       << fmt("%.2f", a.motion_alarms / minutes) << " | " << fmt("%.2f", a.force_alarms / minutes) << " | "
       << fmt("%.2f", a.combined_alarms / minutes) << " | " << fmt("%.2f", a.contact_seconds) << " | "
       << a.combined_contact << " | " << fmt("%.2f", a.peak_speed) << " | " << fmt("%.2f", gv.expectedSpeed(k)) << " | "
       << fmt("%.2f", a.peak_error) << " |\n";
  }
  int before_m = 0, before_f = 0, reach_trials = 0;
  for (const ContactTrialRecord& c : contacts) {
    if (c.spec.condition != ArmCondition::reaching) continue;
    ++reach_trials;
    before_m += c.motion.before;
    before_f += c.force.before;
  }
  md << "\nIn the mid-reach contact trials, a detector signalled before the contact began (in the reach's first "
        "0.3 s) in "
     << before_m << " (motion) and " << before_f << " (force) of " << reach_trials
     << " trials; those trials still count as detected only if the detector signalled again after the onset.\n";
  // --- summary (placed after the introduction) -------------------------------------------------------
  Tally strong_low;
  for (const ContactTrialRecord& c : contacts) {
    if (c.spec.action == ContactAction::push && c.spec.kps <= 0.2 && c.spec.force >= 10.0) strong_low.add(c);
  }
  double fa_low = 0.0, min_low = 0.0, fa_high = 0.0, min_high = 0.0, fam_low = 0.0;
  for (const auto& [k, a] : fk) {
    (k <= 0.5 ? fa_low : fa_high) += a.combined_alarms;
    (k <= 0.5 ? min_low : min_high) += a.seconds / 60.0;
    if (k <= 0.5) fam_low += a.motion_alarms;
  }
  std::ostringstream sum;
  sum << "**Summary.** ContactDetect detected " << percent(all_push.combined, all_push.n) << " of the pushes (median "
      << "latency " << ms(median(all_push.latency)) << ") and " << percent(all_grab.combined, all_grab.n)
      << " of the grabs (" << ms(median(all_grab.latency)) << "). The force detector signalled first almost always; "
      << "the motion detector, which only listens at Kps ≤ 0.5, detected " << percent(strong_low.motion, strong_low.n)
      << " of the pushes of 10 N or more at Kps 0.2 and few weaker ones, because on the simulated arm g_v is high (the "
      << "arm's own moves come near the HIC-derived hand speed limit, 0.84 m/s, at every stiffness; below). Free "
         "reaching gave "
      << fmt("%.1f", min_low > 0 ? fa_low / min_low : 0.0) << " false alarms per minute at Kps ≤ 0.5 (of them "
      << fmt("%.1f", min_low > 0 ? fam_low / min_low : 0.0) << " from the motion detector) and "
      << fmt("%.1f", min_high > 0 ? fa_high / min_high : 0.0)
      << " at Kps 0.8 and 1 (from the force detector: fast stiff reaches give torque errors beyond its learned "
         "thresholds).\n\n";
  std::string text = md.str();
  text.replace(text.find("@@SUMMARY@@"), 11, sum.str());
  report.writeText("contact_detect.md", text);
}

}  // namespace domo::examples

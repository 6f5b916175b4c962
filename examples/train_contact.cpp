// domo_train_contact: learns ContactDetect's models on the simulated arm (thesis §7.2) and writes
// them to data/learning/ with their samples, and a report with the Fig. 7-1 and Fig. 7-4 plots to
// docs/experiments/contact_training.md (how well the detectors then detect contact:
// domo_contact_experiment → docs/experiments/contact_detect.md).
//
//  1. The ramp experiment of Fig. 7-1 (§7.2.1): "the hand was servoed between two targets 0.5
//     meters apart every 3 seconds for two minutes. Simultaneously, the arm stiffness was ramped from
//     Kps = 1.0 to Kps = 0.0. For each value of Kps, we collected vmax. The SVR was then trained on
//     each pairing of Kps and vmax." → g_v(Kps), data/learning/contact_gv.json.
//  2. The torque-error histograms of Fig. 7-4 (§7.2.2): reaching movements to targets sampled
//     across the workspace, once free and once with contact disturbances (here: pushes of 3-20 N on
//     the forearm or the hand, in random directions, 0.3-1 s long), the error τ_dyn − τ_sense
//     sampled at 10 Hz and labelled (ours: a sample is "contact" while a push is applied, since the
//     simulation knows) → data/learning/contact_force.json. The error threshold of a joint (ours) is
//     1.5 times the 99th percentile of |e| during free reaching; only shoulder pitch and yaw signal (§7.2.2).
//  3. A check on fresh runs: the detection rate of pushes and the false alarms per minute.
//
//   domo_train_contact [--seed 2007] [--minutes 2] [--out data/learning] [--report docs/experiments]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/body/arm_model.hpp"
#include "domo/core/random.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/cli.hpp"
#include "support/contact_trials.hpp"
#include "support/grasp_setup.hpp"
#include "support/images.hpp"
#include "support/output.hpp"

using namespace domo;
namespace fs = std::filesystem;
using learning::ArmVec;

namespace {

struct Options {
  std::uint64_t seed = 2007;
  double minutes = 2.0;
  std::string out = DOMO_SOURCE_DATA_DIR "/learning";
  std::string report = DOMO_SOURCE_DATA_DIR "/../docs/experiments";
};

constexpr body::Side kSide = body::Side::right;

sim::SimRobot makeRobot() { return sim::SimRobot(sim::emptyScenario(), examples::physicsOnlyParams()); }

ArmVec armAngles(const sim::SimRobot& r) {
  ArmVec q;
  for (int i = 0; i < 6; ++i) q[i] = r.measurements()[body::armBegin(kSide) + std::size_t(i)].angle;
  return q;
}
ArmVec armRates(const sim::SimRobot& r) {
  ArmVec q;
  for (int i = 0; i < 6; ++i) q[i] = r.measurements()[body::armBegin(kSide) + std::size_t(i)].velocity;
  return q;
}
ArmVec armTorques(const sim::SimRobot& r) {
  ArmVec q;
  for (int i = 0; i < 6; ++i) q[i] = r.measurements()[body::armBegin(kSide) + std::size_t(i)].spring_torque;
  return q;
}

void command(sim::SimRobot& r, const ArmVec& q, double kps) {
  actuation::JointArray<actuation::JointCommand> c = r.commands();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    if (!body::isArm(static_cast<body::Joint>(j))) c[j] = {c[j].angle, 1.0, 0.0, actuation::JointMode::angle};
  }
  for (int i = 0; i < 6; ++i) c[body::armBegin(kSide) + std::size_t(i)] = {q[i], kps, 0.0, actuation::JointMode::angle};
  for (int i = 6; i < 12; ++i) c[std::size_t(i)] = {0.0, 1.0, 0.0, actuation::JointMode::angle};
  r.setCommands(c);
}

struct Ik {
  body::ArmModel arm;
  kinematics::SwivelIK ik;
  kinematics::CanonicalPostures postures;
  explicit Ik(const body::RobotModel& m)
      : arm(m, kSide), ik(arm), postures(kinematics::CanonicalPostures::loadDefault(ik, m)) {}
  bool solve(const Vec3& x, ArmVec& q) const {
    const kinematics::IkSolution s = kinematics::solveAtNearestPosture(ik, postures, x);
    q = s.q;
    return s.ok();
  }
};

// --- 1. the ramp experiment ------------------------------------------------------------------------

struct RampTrace {
  std::vector<double> t, speed, kps, desired_distance, hand_distance;
  std::vector<double> segment_kps, segment_vmax;
  // 1: the arm touched something (the body) during the move, a contact; 2: it chattered (the hand speed
  // changed by more than 0.5 m/s within 10 ms, a vibration of the simulated arm at some postures); not used.
  std::vector<int> segment_touched;
};

/// Run 0: the thesis's pair of targets 0.5 m apart (examples::rampPair(0)), alternated every 3 s.
/// Runs 1, 2, ...: a new target every 3 s drawn from the canonical postures in front of the body
/// (seeded), so that g_v also bounds the arm's own speed on the other moves it makes (ours).
RampTrace rampExperiment(const Ik& ik, double seconds, int run, std::uint64_t seed) {
  sim::SimRobot r = makeRobot();
  const examples::RampPair targets = examples::rampPair(0);
  const Vec3 xa = targets.a, xb = targets.b;
  ArmVec qa, qb;
  if (!ik.solve(xa, qa) || !ik.solve(xb, qb)) {
    throw std::runtime_error(std::string("ramp targets are not reachable: ") + targets.name);
  }
  std::vector<ArmVec> canonical;
  for (const auto& p : ik.postures.postures()) {
    if (p.usable() && p.hand.x() > 0.15) canonical.push_back(p.q);
  }
  Rng rng(seed + std::uint64_t(run));
  auto draw = [&] { return canonical[std::size_t(rng.uniformInt(0, int(canonical.size()) - 1))]; };
  if (run > 0) qa = draw();
  ArmVec q_target = qa;
  // Start at the first target.
  actuation::JointArray<double> start{};
  for (int i = 0; i < 6; ++i) start[body::armBegin(kSide) + std::size_t(i)] = qa[i];
  r.setPosture(start);
  RampTrace tr;
  const double period = 3.0;  // s, a new target every 3 s (§7.2.1)
  double vmax = 0.0, ksum = 0.0;
  int n = 0, segment = 0, touched = 0;
  const int steps = static_cast<int>(std::lround(seconds * 100));
  for (int i = 0; i < steps; ++i) {
    const double t = 0.01 * i;
    const double kps = std::max(0.0, 1.0 - t / seconds);  // ramped 1 → 0
    const int s = static_cast<int>(t / period);
    if (s != segment) {
      if (segment > 0) {  // the first segment starts at rest on its target
        tr.segment_kps.push_back(ksum / n);
        tr.segment_vmax.push_back(vmax);
        tr.segment_touched.push_back(touched);
      }
      touched = 0;
      vmax = ksum = 0.0;
      n = 0;
      segment = s;
      q_target = run > 0 ? draw() : (s % 2 == 1 ? qb : qa);
    }
    const bool to_b = s % 2 == 1;
    command(r, q_target, kps);
    r.run(0.01);
    const double v = learning::handSpeed(ik.arm, armAngles(r), armRates(r));
    vmax = std::max(vmax, v);
    if (r.contactCount() > 0) touched = 1;  // the simulation's label: contacts in an empty world
    if (i > 0 && std::abs(v - tr.speed.back()) > 0.5) touched = 2;
    ksum += kps;
    ++n;
    tr.t.push_back(t);
    tr.speed.push_back(v);
    tr.kps.push_back(kps);
    tr.desired_distance.push_back(to_b ? (xb - xa).norm() : 0.0);
    tr.hand_distance.push_back((ik.arm.handPose(armAngles(r)).translation() - xa).norm());
  }
  return tr;
}

// --- 2. reaching with and without contact ------------------------------------------------------------

learning::ContactForceModel emptyForceModel() {
  learning::ContactForceModel m;
  for (std::size_t j = 0; j < 6; ++j) {
    m.free[j] = learning::ErrorHistogram(-6.0, 6.0, 60);
    m.contact[j] = learning::ErrorHistogram(-6.0, 6.0, 60);
  }
  return m;
}

struct ErrorSample {
  ArmVec e;
  bool contact;
};

struct ReachRun {
  std::vector<ErrorSample> samples;  // at 10 Hz
  int pushes = 0;
  int pushes_detected = 0;
  int false_alarm_cycles = 0;  // 10 ms cycles with a detection and no push (for the check runs)
  double free_seconds = 0.0;
};

/// Reaches to random targets across the workspace, 3 s each, at a random stiffness in [0.3, 1];
/// with `pushes`, random pushes on the forearm or hand. If `detector` is given it is run on every
/// 10 ms sample and scored.
ReachRun reaching(const Ik& ik, Rng& rng, double seconds, bool pushes, const learning::ContactForceModel* model) {
  sim::SimRobot r = makeRobot();
  std::vector<Vec3> targets;
  for (const auto& p : ik.postures.postures()) {
    if (p.usable() && p.hand.x() > 0.15) targets.push_back(p.hand);
  }
  learning::ContactForceDetector detector(ik.arm, model ? *model : emptyForceModel());
  ReachRun run;
  ArmVec q_target = armAngles(r);
  double kps = 0.8;
  double push_until = -1.0, next_push = pushes ? rng.uniform(0.5, 2.0) : 1e9;
  bool detected_this_push = false;
  const std::string bodies[2] = {"right_forearm", "right_palm"};
  const int steps = static_cast<int>(std::lround(seconds * 100));
  for (int i = 0; i < steps; ++i) {
    const double t = 0.01 * i;
    if (i % 300 == 0) {
      const Vec3 x = targets[std::size_t(rng.uniformInt(0, int(targets.size()) - 1))];
      ArmVec q;
      if (ik.solve(x, q)) q_target = q;
      kps = rng.uniform(0.3, 1.0);
    }
    if (t >= next_push && push_until < 0.0) {
      const std::string& b = bodies[rng.uniformInt(0, 1)];
      Vec3 dir(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
      dir.normalize();
      const Iso3 T = r.bodyPose(b);
      const Vec3 point = T * Vec3(0.0, 0.0, b == "right_forearm" ? -rng.uniform(0.05, 0.22) : 0.05);
      r.applyExternalForce(b, rng.uniform(3.0, 20.0) * dir, point);
      push_until = t + rng.uniform(0.3, 1.0);
      ++run.pushes;
      detected_this_push = false;
    }
    const bool pushing = push_until >= 0.0;
    if (pushing && t >= push_until) {
      r.clearExternalForces();
      push_until = -1.0;
      next_push = t + rng.uniform(1.0, 3.0);
      run.pushes_detected += detected_this_push;
    }
    command(r, q_target, kps);
    r.run(0.01);
    const learning::ContactForceResult res = detector.update(armAngles(r), armRates(r), armTorques(r), r.time());
    if (res.status != Status::ok) continue;
    if (model) {
      if (pushing && res.contact) detected_this_push = true;
      if (!pushing) {
        run.free_seconds += 0.01;
        run.false_alarm_cycles += res.contact;
      }
    }
    if (i % 10 == 0) run.samples.push_back({res.error, pushing});
  }
  return run;
}

// --- plots ---------------------------------------------------------------------------------------------

void plotSeries(cv::Mat& img, const cv::Rect& box, const std::vector<double>& t, const std::vector<double>& y,
                double t0, double t1, double y0, double y1, const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  for (std::size_t i = 0; i < t.size(); i += 2) {
    const double u = (t[i] - t0) / (t1 - t0), v = (y[i] - y0) / (y1 - y0);
    pts.emplace_back(box.x + int(u * box.width), box.y + box.height - int(std::clamp(v, 0.0, 1.0) * box.height));
  }
  cv::polylines(img, pts, false, colour, 1, cv::LINE_AA);
}

void axes(cv::Mat& img, const cv::Rect& box, const std::string& label, double y0, double y1) {
  cv::rectangle(img, box, cv::Scalar(0, 0, 0));
  cv::putText(img, label, cv::Point(box.x + 5, box.y + 15), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", y1);
  cv::putText(img, buf, cv::Point(box.x - 38, box.y + 10), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  std::snprintf(buf, sizeof buf, "%.2g", y0);
  cv::putText(img, buf, cv::Point(box.x - 38, box.y + box.height), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
}

void drawFigure71(const RampTrace& tr, const learning::ContactMotionDetector& gv, const fs::path& path) {
  const int W = 900, H = 620;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double T = tr.t.back();
  const cv::Rect top(60, 20, W - 80, 200), mid(60, 250, W - 80, 170), bot(60, 450, W - 80, 120);
  std::vector<double> g(tr.t.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = gv.expectedSpeed(tr.kps[i]);
  axes(img, top, "hand speed |J dq| (blue) and g_v(Kps) (red), m/s", 0.0, 1.2);
  plotSeries(img, top, tr.t, tr.speed, 0, T, 0.0, 1.2, cv::Scalar(200, 80, 0));
  plotSeries(img, top, tr.t, g, 0, T, 0.0, 1.2, cv::Scalar(0, 0, 220));
  axes(img, mid, "distance from target 1: desired (blue), hand (red), m", 0.0, 0.6);
  plotSeries(img, mid, tr.t, tr.desired_distance, 0, T, 0.0, 0.6, cv::Scalar(200, 80, 0));
  plotSeries(img, mid, tr.t, tr.hand_distance, 0, T, 0.0, 0.6, cv::Scalar(0, 0, 220));
  axes(img, bot, "arm stiffness Kps", 0.0, 1.0);
  plotSeries(img, bot, tr.t, tr.kps, 0, T, 0.0, 1.0, cv::Scalar(0, 0, 0));
  cv::putText(img, "time (s), 0 - " + std::to_string(int(T)), cv::Point(W / 2 - 50, H - 20), cv::FONT_HERSHEY_SIMPLEX,
              0.5, cv::Scalar(0, 0, 0));
  examples::writeImage(path, img);
}

void drawFigure74(const learning::ContactForceModel& m, const fs::path& path) {
  const int W = 900, H = 560;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* names[4] = {"shoulder pitch", "shoulder roll", "shoulder yaw", "elbow pitch"};
  for (int j = 0; j < 4; ++j) {
    for (int c = 0; c < 2; ++c) {
      const learning::ErrorHistogram& h = c == 0 ? m.free[std::size_t(j)] : m.contact[std::size_t(j)];
      const cv::Rect box(60 + c * 420, 25 + j * 130, 380, 100);
      cv::rectangle(img, box, cv::Scalar(0, 0, 0));
      double peak = 0.0;
      for (double v : h.counts) peak = std::max(peak, v / std::max(1.0, h.total()));
      const double bw = double(box.width) / h.bins();
      for (int b = 0; b < h.bins(); ++b) {
        const double f = h.counts[std::size_t(b)] / std::max(1.0, h.total()) / std::max(peak, 1e-9);
        const int x0 = box.x + int(b * bw), x1 = box.x + int((b + 1) * bw);
        cv::rectangle(img, cv::Point(x0, box.y + box.height - int(f * box.height)),
                      cv::Point(x1 - 1, box.y + box.height), c == 0 ? cv::Scalar(200, 120, 0) : cv::Scalar(0, 0, 200),
                      cv::FILLED);
      }
      const int xt = box.x + int((m.threshold[std::size_t(j)] - h.min) / (h.max - h.min) * box.width);
      const int xt2 = box.x + int((-m.threshold[std::size_t(j)] - h.min) / (h.max - h.min) * box.width);
      cv::line(img, cv::Point(xt, box.y), cv::Point(xt, box.y + box.height), cv::Scalar(0, 150, 0));
      cv::line(img, cv::Point(xt2, box.y), cv::Point(xt2, box.y + box.height), cv::Scalar(0, 150, 0));
      cv::putText(img,
                  std::string(names[j]) + (c == 0 ? " - free reaching" : " - with contact") +
                      (m.signals[std::size_t(j)] ? " (signals)" : ""),
                  cv::Point(box.x + 5, box.y + 15), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0));
      if (j == 3) {
        cv::putText(img, "-6", cv::Point(box.x - 8, box.y + box.height + 15), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    cv::Scalar(0, 0, 0));
        cv::putText(img, "0", cv::Point(box.x + box.width / 2 - 4, box.y + box.height + 15), cv::FONT_HERSHEY_SIMPLEX,
                    0.4, cv::Scalar(0, 0, 0));
        cv::putText(img, "6 N m", cv::Point(box.x + box.width - 12, box.y + box.height + 15), cv::FONT_HERSHEY_SIMPLEX,
                    0.4, cv::Scalar(0, 0, 0));
      }
    }
  }
  cv::putText(img, "error tau_dyn - tau_sense sampled at 10 Hz; green: the error threshold", cv::Point(60, H - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60));
  examples::writeImage(path, img);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

/// Overlap of the normalised free and contact histograms (1 = identical, 0 = disjoint).
double overlap(const learning::ErrorHistogram& a, const learning::ErrorHistogram& b) {
  double s = 0.0;
  for (int i = 0; i < a.bins(); ++i) {
    s += std::min(a.counts[std::size_t(i)] / std::max(1.0, a.total()),
                  b.counts[std::size_t(i)] / std::max(1.0, b.total()));
  }
  return s;
}

}  // namespace

int train(const Options& opt);

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Learns ContactDetect's models on the simulated arm (thesis §7.2, Fig. 7-1, Fig. 7-4).",
               "domo_train_contact"};
  examples::addSeed(app, opt.seed, "seed of the reaching targets, the pushes and the cross-validation");
  app.add_option("--minutes", opt.minutes, "length of the ramp experiment and of each reaching run")
      ->check(examples::positive())
      ->capture_default_str();
  app.add_option("--out", opt.out, "folder for the models and their samples")->capture_default_str();
  app.add_option("--report", opt.report, "folder for contact_training.md and its plots")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_train_contact", [&] { return train(opt); });
}

int train(const Options& opt) {
  const examples::OutputDir out(opt.out), report(opt.report);
  const body::RobotModel model = body::RobotModel::loadDefault();
  const Ik ik(model);
  Rng rng(opt.seed);

  // 1. g_v(Kps): the ramp experiment on each pair of targets, the same Kps ramp for all; a move's vmax
  // is the largest over the pairs (g_v bounds the arm's own speed wherever it reaches).
  constexpr int kRampRuns = 12;  // the thesis's pair of targets and eleven runs of random targets
  std::fprintf(stderr, "ramp experiment: %d runs of %.1f min\n", kRampRuns, opt.minutes);
  std::vector<std::future<RampTrace>> runs;
  for (int p = 0; p < kRampRuns; ++p) {
    runs.push_back(std::async(std::launch::async,
                              [&ik, &opt, p] { return rampExperiment(ik, 60.0 * opt.minutes, p, opt.seed + 7); }));
  }
  std::vector<RampTrace> traces;
  for (auto& f : runs) traces.push_back(f.get());
  const RampTrace& ramp = traces[0];  // the thesis's pair, for the Fig. 7-1 plot
  // vmax = max over time of ‖JΘ̇‖ (§7.2.1), here also over the moves of all runs within a Kps bin of 0.1:
  // the training pairs are (mean Kps of the bin's moves, their largest vmax).
  constexpr int kBins = 10;
  std::vector<double> bin_vmax(kBins, 0.0), bin_ksum(kBins, 0.0);
  std::vector<int> bin_n(kBins, 0);
  int touched_moves = 0, chattering_moves = 0;
  for (const RampTrace& tr : traces) {
    for (std::size_t i = 0; i < tr.segment_kps.size(); ++i) {
      if (tr.segment_touched[i]) {
        ++(tr.segment_touched[i] == 1 ? touched_moves : chattering_moves);
        continue;
      }
      const int b = std::clamp(static_cast<int>(tr.segment_kps[i] * kBins), 0, kBins - 1);
      bin_vmax[std::size_t(b)] = std::max(bin_vmax[std::size_t(b)], tr.segment_vmax[i]);
      bin_ksum[std::size_t(b)] += tr.segment_kps[i];
      ++bin_n[std::size_t(b)];
    }
  }
  std::vector<double> train_kps, train_vmax;
  for (int b = 0; b < kBins; ++b) {
    if (bin_n[std::size_t(b)] == 0) continue;
    train_kps.push_back(bin_ksum[std::size_t(b)] / bin_n[std::size_t(b)]);
    train_vmax.push_back(bin_vmax[std::size_t(b)]);
  }
  MatX Xk(static_cast<Eigen::Index>(train_kps.size()), 1);
  VecX yv(static_cast<Eigen::Index>(train_kps.size()));
  for (std::size_t i = 0; i < train_kps.size(); ++i) {
    Xk(static_cast<Eigen::Index>(i), 0) = train_kps[i];
    yv[static_cast<Eigen::Index>(i)] = train_vmax[i];
  }
  learning::SvrParams base;
  base.epsilon = 0.02;
  Rng cv_rng(opt.seed + 1);
  const learning::SvrSelection sel =
      learning::selectSvrParams(Xk, yv, base, {1.0, 10.0, 100.0}, {0.1, 0.5, 2.0}, 5, cv_rng);
  learning::SupportVectorRegressor gv = learning::SupportVectorRegressor::train(Xk, yv, sel.params);
  gv.input_names = {"Kps"};
  gv.output_name = "maximum hand speed while tracking [m/s]";
  gv.provenance.program = "domo_train_contact";
  gv.provenance.seed = opt.seed;
  std::ostringstream gdesc;
  gdesc << "ramp experiment of Fig. 7-1 on the simulated right arm: hand servoed between two targets 0.5 m apart every "
        << "3 s for " << opt.minutes << " min while Kps is ramped 1 -> 0, and the same ramp in " << kRampRuns - 1
        << " runs with a new target every 3 s drawn from the canonical postures in front of the body; one (mean "
           "Kps, largest max hand speed) pair per Kps bin of 0.1 over the moves of all runs, leaving out "
        << touched_moves << " moves in which the arm touched the body and " << chattering_moves
        << " in which it chattered (the hand speed changed by more than 0.5 m/s within 10 ms). C = " << sel.params.C
        << ", gamma = " << sel.params.gamma << " by 5-fold cross-validation.";
  gv.provenance.description = gdesc.str();
  gv.save(out.file("contact_gv.json").string());
  {
    std::ofstream csv = out.open("contact_gv.samples.csv");
    csv << "# domo_train_contact --seed " << opt.seed << " --minutes " << opt.minutes
        << "; one row per 3 s move: run 0 is the thesis's pair of targets, the others random targets; touched: 1 the "
           "arm touched the body, 2 it chattered (not used)\nrun,kps,vmax,touched\n";
    for (std::size_t r = 0; r < traces.size(); ++r) {
      for (std::size_t i = 0; i < traces[r].segment_kps.size(); ++i)
        csv << r << ',' << traces[r].segment_kps[i] << ',' << traces[r].segment_vmax[i] << ','
            << traces[r].segment_touched[i] << "\n";
    }
  }
  const learning::ContactMotionDetector motion(gv);
  drawFigure71(ramp, motion, report.file("contact_ramp.png"));

  // 2. Error histograms.
  const double reach_seconds = 60.0 * opt.minutes;
  std::fprintf(stderr, "free reaching: %.0f s\n", reach_seconds);
  const ReachRun free_run = reaching(ik, rng, reach_seconds, false, nullptr);
  std::fprintf(stderr, "reaching with contact: %.0f s\n", reach_seconds);
  const ReachRun contact_run = reaching(ik, rng, reach_seconds, true, nullptr);
  learning::ContactForceModel fm;
  for (std::size_t j = 0; j < 6; ++j) {
    fm.free[j] = learning::ErrorHistogram(-6.0, 6.0, 60);
    fm.contact[j] = learning::ErrorHistogram(-6.0, 6.0, 60);
    std::vector<double> mag;
    for (const ErrorSample& s : free_run.samples) {
      fm.free[j].add(s.e[static_cast<Eigen::Index>(j)]);
      mag.push_back(std::abs(s.e[static_cast<Eigen::Index>(j)]));
    }
    for (const ErrorSample& s : contact_run.samples) {
      if (s.contact) fm.contact[j].add(s.e[static_cast<Eigen::Index>(j)]);
    }
    fm.threshold[j] = std::max(0.1, 1.5 * quantile(mag, 0.99));
  }
  fm.provenance.program = "domo_train_contact";
  fm.provenance.seed = opt.seed;
  fm.provenance.samples = free_run.samples.size() + contact_run.samples.size();
  std::ostringstream fdesc;
  fdesc << "reaching to random targets across the workspace of the simulated right arm (3 s each, Kps in [0.3, 1]), "
        << reach_seconds << " s free and " << reach_seconds << " s with " << contact_run.pushes
        << " pushes of 3-20 N on the forearm or hand; tau_dyn - tau_sense at 10 Hz; threshold = 1.5 x the 99th "
           "percentile of "
        << "|e| in free reaching; shoulder pitch and yaw signal (thesis §7.2.2).";
  fm.provenance.description = fdesc.str();
  fm.save(out.file("contact_force.json").string());
  drawFigure74(fm, report.file("contact_histograms.png"));

  // 3. Check on fresh runs with the learned model.
  Rng check_rng(opt.seed + 100);
  std::fprintf(stderr, "check runs\n");
  const ReachRun check_free = reaching(ik, check_rng, 60.0, false, &fm);
  const ReachRun check_contact = reaching(ik, check_rng, 60.0, true, &fm);

  std::ofstream md = report.open("contact_training.md");
  md << "# Training ContactDetect on the simulated arm (thesis §7.2, Fig. 7-1, Fig. 7-4)\n\n"
     << "Written by `domo_train_contact --seed " << opt.seed << " --minutes " << opt.minutes
     << "` (examples/train_contact.cpp). Models: `data/learning/contact_gv.json`, "
        "`data/learning/contact_force.json`.\n\n"
     << "**What is simulated, and how.** The arm, its SEAs and its DSP controller are the simulated Domo (MuJoCo, 1 "
        "kHz); the contact disturbances are scripted external forces, and a sample's label (free or contact) comes "
        "from the simulation; the models see only the measured joint angles, rates and SEA torques and the commanded "
        "Kps.\n\n"
     << "## g_v(Kps): the ramp experiment (§7.2.1, Fig. 7-1)\n\n"
     << gdesc.str() << " " << train_kps.size() << " pairs, " << gv.supportVectorCount()
     << " support vectors, training RMSE " << gv.provenance.train_rmse
     << " m/s.\n\n![ramp experiment](contact_ramp.png)\n\n"
     << "*Top: hand speed and the learned g_v(Kps) along the ramp; middle: the desired and actual distance of the "
     << "hand from the first target; bottom: Kps (as in Fig. 7-1).*\n\n| Kps | 1.0 | 0.75 | 0.5 | 0.25 | 0.1 | 0.05 | "
        "0.02 |\n|---|---|---|---|---|---|---|---|\n| g_v (m/s) |";
  for (double k : {1.0, 0.75, 0.5, 0.25, 0.1, 0.05, 0.02}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.2f |", motion.expectedSpeed(k));
    md << buf;
  }
  const double v_hi = motion.expectedSpeed(1.0), v_lo = motion.expectedSpeed(0.1);
  char trend[900];
  std::snprintf(trend, sizeof trend,
                "\n\nIn the thesis (Fig. 7-1) the maximum hand speed falls as the stiffness is lowered. On the "
                "simulated arm g_v is %.2f m/s at Kps = 1 and %.2f m/s at Kps = 0.1: it %s. The plot shows the "
                "thesis's pair of targets only; the runs of random targets move the hand faster (their vmax is in "
                "`data/learning/contact_gv.samples.csv`). Why the curve has this shape, and how the detectors "
                "then do on pushes, grabs and free reaching: [contact_detect.md](contact_detect.md).\n\n",
                v_hi, v_lo,
                v_lo > v_hi + 0.02 ? "rises as the stiffness is lowered instead"
                                   : (v_lo < v_hi - 0.02 ? "falls as in the thesis" : "hardly changes"));
  md << trend << "## Torque-error histograms (§7.2.2, Fig. 7-4)\n\n"
     << fdesc.str() << "\n\n![error histograms](contact_histograms.png)\n\n"
     << "| joint | threshold (N m) | overlap of free and contact histograms | signals |\n|---|---|---|---|\n";
  const char* jn[6] = {"shoulder pitch", "shoulder roll", "shoulder yaw", "elbow pitch", "wrist roll", "wrist pitch"};
  for (std::size_t j = 0; j < 6; ++j) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "| %s | %.2f | %.2f | %s |\n", jn[j], fm.threshold[j],
                  overlap(fm.free[j], fm.contact[j]), fm.signals[j] ? "yes" : "no");
    md << buf;
  }
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "\nThe thesis: \"contact errors are largest for the first two joints (pitch, yaw) of the shoulder. For the "
      "other joints, the two error types are difficult to distinguish\"; the overlap column is the same "
      "comparison on our data (smaller = easier to tell apart).\n\n## Check on fresh runs\n\n"
      "With the learned histograms the force detector (shoulder pitch and yaw) detected %d of %d pushes during "
      "60 s of reaching with contact, and signalled in %.2f %% of the 10 ms cycles of 60 s of free reaching "
      "(%d cycles).\n",
      check_contact.pushes_detected, check_contact.pushes,
      100.0 * check_free.false_alarm_cycles / std::max(1.0, 100.0 * check_free.free_seconds),
      check_free.false_alarm_cycles);
  md << buf;
  std::printf(
      "g_v: %d SVs (C %.3g, gamma %.3g); force: thresholds pitch %.2f yaw %.2f N m; pushes detected %d/%d; "
      "free false-alarm cycles %d\n",
      gv.supportVectorCount(), sel.params.C, sel.params.gamma, fm.threshold[0], fm.threshold[2],
      check_contact.pushes_detected, check_contact.pushes, check_free.false_alarm_cycles);
  return 0;
}

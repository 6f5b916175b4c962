// domo_train_grasp_aperture: learns GraspAperture's g_a(Θ) on the simulated hand (thesis §7.3,
// Fig. 7-5) and writes the model to data/learning/grasp_aperture.json, the samples beside it, and a
// report with the Fig. 7-5 plot to docs/experiments/.
//
// "Training data was gathered for 50 trial power grasps formed on five cylindrical objects of known
// diameters between 25mm and 75mm. Because the power grasp is force controlled, we can manually
// apply disturbances to the object and cause displacement from its equilibrium pose. For limited
// displacements, the fingers will maintain contact with the object. ... As each object was
// displaced, the four joint angles of the hand were recorded and labelled with the object's
// diameter." Here: 10 power grasps (PowerGrasp's force-controlled command) on each of five
// cylinders of 25, 37.5, 50, 62.5 and 75 mm, at random arm postures, each pushed about for 3 s by
// random forces on the object (σ = 1.5 N per axis, a new push every 0.4 s); the hand's four joints are sampled at 10 Hz while all three fingers
// (three hand links) touch it; when a push makes it slip out, the last 0.5 s before the drop is discarded. The SVR (RBF) is fitted with C and γ chosen by 5-fold cross-
// validation, then tested on held-out cylinders of 30, 45, 55 and 70 mm. Reproducible from --seed.
//
//   domo_train_grasp_aperture [--seed 2007] [--trials 10] [--model data/learning/grasp_aperture.json]
//                             [--report docs/experiments]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/core/random.hpp"
#include "domo/learning/grasp_aperture.hpp"
#include "domo/learning/support_vector_regressor.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/cli.hpp"
#include "support/grasp_setup.hpp"
#include "support/images.hpp"
#include "support/output.hpp"

using namespace domo;
namespace fs = std::filesystem;

namespace {

struct Options {
  std::uint64_t seed = 2007;
  int trials = 10;
  std::string model = std::string(DOMO_SOURCE_DATA_DIR) + "/learning/grasp_aperture.json";
  std::string report = std::string(DOMO_SOURCE_DATA_DIR) + "/../docs/experiments";
};

struct Sample {
  learning::HandVec q;
  double diameter;
  int trial;
};

/// One force-controlled power grasp on a cylinder of the given diameter, pushed about for
/// `disturb_seconds`; the hand's joints at 10 Hz while three hand links touch the object.
std::vector<learning::HandVec> graspTrial(double diameter, Rng& rng, double disturb_seconds, bool* dropped) {
  // A random arm posture around the hand-over posture: gravity acts on the object from other sides.
  examples::CylinderGrasp trial(diameter, "grasp_aperture_trial", rng);
  sim::SimRobot& robot = trial.robot;
  // The cylinder across the palm at the grasp point, shifted along its axis and tilted a little.
  const Mat3 tilt = (Eigen::AngleAxisd(rng.uniform(-0.08, 0.08), Vec3::UnitY()) *
                     Eigen::AngleAxisd(rng.uniform(-0.08, 0.08), Vec3::UnitZ()))
                        .toRotationMatrix();
  trial.hold(tilt, rng.uniform(-0.015, 0.015));
  trial.run(1.0);
  trial.release();
  trial.run(0.5);
  std::vector<learning::HandVec> out;
  *dropped = false;
  const int steps = static_cast<int>(std::lround(disturb_seconds * 100));
  for (int i = 0; i < steps; ++i) {
    if (i % 40 == 0) {  // a new push every 0.4 s, at a random point along the cylinder
      robot.clearExternalForces();
      const Vec3 f(rng.normal(0.0, 1.5), rng.normal(0.0, 1.5), rng.normal(0.0, 1.5));
      const Iso3 O = robot.objectPose("cylinder");
      robot.applyExternalForce("cylinder", f, O * Vec3(0.0, 0.0, rng.uniform(-0.05, 0.05)));
    }
    trial.step();
    if (!robot.objectInHand("cylinder", body::Side::right, 1)) {
      // Dropped: the last samples were taken while it slipped out, not in a stable grasp.
      *dropped = true;
      out.resize(out.size() > 5 ? out.size() - 5 : 0);
      break;
    }
    if (i % 10 == 0 && robot.objectInHand("cylinder", body::Side::right, 3)) {
      const auto& m = robot.measurements();
      const std::size_t b = body::handBegin(body::Side::right);
      out.emplace_back(m[b].angle, m[b + 1].angle, m[b + 2].angle, m[b + 3].angle);
    }
  }
  return out;
}

struct HeldOut {
  double diameter;
  double mean, min, max, max_error;
  std::size_t n;
};

void drawReport(const std::vector<HeldOut>& train, const std::vector<HeldOut>& test, const fs::path& path) {
  const int W = 640, H = 480, L = 70, R = 20, Tp = 30, B = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double d_mm) { return L + (d_mm - 15.0) / 70.0 * (W - L - R); };
  auto py = [&](double a_mm) { return H - B - (a_mm - 15.0) / 70.0 * (H - Tp - B); };
  cv::rectangle(img, cv::Point(L, Tp), cv::Point(W - R, H - B), cv::Scalar(0, 0, 0), 1);
  for (int v = 20; v <= 80; v += 10) {
    cv::line(img, cv::Point(int(px(v)), H - B), cv::Point(int(px(v)), H - B + 5), cv::Scalar(0, 0, 0));
    cv::putText(img, std::to_string(v), cv::Point(int(px(v)) - 9, H - B + 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
    cv::line(img, cv::Point(L - 5, int(py(v))), cv::Point(L, int(py(v))), cv::Scalar(0, 0, 0));
    cv::putText(img, std::to_string(v), cv::Point(L - 32, int(py(v)) + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
  }
  cv::line(img, cv::Point(int(px(15)), int(py(15))), cv::Point(int(px(85)), int(py(85))), cv::Scalar(180, 180, 180), 1);
  cv::line(img, cv::Point(int(px(15)), int(py(25))), cv::Point(int(px(75)), int(py(85))), cv::Scalar(200, 200, 255), 1);
  cv::line(img, cv::Point(int(px(25)), int(py(15))), cv::Point(int(px(85)), int(py(75))), cv::Scalar(200, 200, 255), 1);
  auto plot = [&](const std::vector<HeldOut>& v, const cv::Scalar& colour) {
    for (const HeldOut& h : v) {
      const int x = int(px(1000 * h.diameter));
      cv::line(img, cv::Point(x, int(py(1000 * h.min))), cv::Point(x, int(py(1000 * h.max))), colour, 2);
      cv::line(img, cv::Point(x - 5, int(py(1000 * h.min))), cv::Point(x + 5, int(py(1000 * h.min))), colour, 2);
      cv::line(img, cv::Point(x - 5, int(py(1000 * h.max))), cv::Point(x + 5, int(py(1000 * h.max))), colour, 2);
      cv::circle(img, cv::Point(x, int(py(1000 * h.mean))), 4, colour, cv::FILLED);
    }
  };
  plot(train, cv::Scalar(200, 120, 0));
  plot(test, cv::Scalar(0, 0, 200));
  cv::putText(img, "cylinder diameter (mm)", cv::Point(W / 2 - 90, H - 15), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "g_a (mm)", cv::Point(8, Tp - 10), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0));
  cv::putText(img, "blue: training cylinders   red: held-out cylinders   pink: +/-10 mm", cv::Point(L + 10, Tp + 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60));
  examples::writeImage(path, img);
}

HeldOut summarise(const learning::GraspAperture& ga, double d, const std::vector<learning::HandVec>& samples) {
  HeldOut h{d, 0.0, INFINITY, -INFINITY, 0.0, samples.size()};
  for (const auto& q : samples) {
    double a = 0.0;
    ga.estimate(q, a);
    h.mean += a;
    h.min = std::min(h.min, a);
    h.max = std::max(h.max, a);
    h.max_error = std::max(h.max_error, std::abs(a - d));
  }
  if (!samples.empty()) h.mean /= double(samples.size());
  return h;
}

}  // namespace

int train(const Options& opt);

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Learns GraspAperture's g_a(Θ) on the simulated hand (thesis §7.3, Fig. 7-5).",
               "domo_train_grasp_aperture"};
  examples::addSeed(app, opt.seed, "seed of the trials and the cross-validation");
  app.add_option("--trials", opt.trials, "power grasps on each training cylinder")
      ->check(examples::wholeWithin(1, 1000))
      ->capture_default_str();
  app.add_option("--model", opt.model, "the model file to write (its samples go beside it)")->capture_default_str();
  app.add_option("--report", opt.report, "folder for grasp_aperture.md and grasp_aperture.png")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_train_grasp_aperture", [&] { return train(opt); });
}

int train(const Options& opt) {
  Rng rng(opt.seed);
  const std::vector<double> train_d = {0.025, 0.0375, 0.05, 0.0625, 0.075};  // five cylinders, 25-75 mm (§7.3)
  const std::vector<double> test_d = {0.030, 0.045, 0.055, 0.070};           // held out
  std::vector<Sample> samples;
  std::vector<std::vector<learning::HandVec>> per_train(train_d.size());
  int dropped_trials = 0;
  for (std::size_t k = 0; k < train_d.size(); ++k) {
    for (int t = 0; t < opt.trials; ++t) {
      bool dropped = false;
      const auto s = graspTrial(train_d[k], rng, 3.0, &dropped);
      dropped_trials += dropped;
      for (const auto& q : s) samples.push_back({q, train_d[k], int(k) * opt.trials + t});
      per_train[k].insert(per_train[k].end(), s.begin(), s.end());
      std::fprintf(stderr, "cylinder %.1f mm, trial %d: %zu samples%s\n", 1000 * train_d[k], t, s.size(),
                   dropped ? " (dropped)" : "");
    }
  }
  MatX X(static_cast<Eigen::Index>(samples.size()), 4);
  VecX y(static_cast<Eigen::Index>(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    X.row(static_cast<Eigen::Index>(i)) = samples[i].q.transpose();
    y[static_cast<Eigen::Index>(i)] = samples[i].diameter;
  }
  learning::SvrParams base;
  base.epsilon = 0.001;  // 1 mm tube
  Rng cv_rng(opt.seed + 1);
  const learning::SvrSelection sel =
      learning::selectSvrParams(X, y, base, {1.0, 10.0, 100.0}, {0.05, 0.2, 0.5, 1.0}, 5, cv_rng);
  learning::SupportVectorRegressor g = learning::SupportVectorRegressor::train(X, y, sel.params);
  g.input_names = {"right_finger0", "right_finger1", "right_finger2", "right_spread"};
  g.output_name = "grasped cylinder diameter [m]";
  g.provenance.program = "domo_train_grasp_aperture";
  g.provenance.seed = opt.seed;
  std::ostringstream desc;
  desc << opt.trials << " force-controlled power grasps on each of 5 cylinders (25, 37.5, 50, 62.5, 75 mm) on the "
       << "simulated right hand, pushed about by random forces; hand joints sampled at 10 Hz while three hand links "
       << "touch the object (thesis §7.3). C = " << sel.params.C << ", gamma = " << sel.params.gamma
       << " by 5-fold cross-validation (RMSE " << sel.validation_rmse * 1000 << " mm).";
  g.provenance.description = desc.str();
  const fs::path model_dir = fs::path(opt.model).parent_path();
  if (!model_dir.empty()) examples::createFolder(model_dir);
  g.save(opt.model);
  {
    std::ofstream csv = examples::openForWriting(fs::path(opt.model).replace_extension(".samples.csv"));
    csv << "# domo_train_grasp_aperture --seed " << opt.seed << " --trials " << opt.trials << "\n";
    csv << "trial,right_finger0,right_finger1,right_finger2,right_spread,diameter\n";
    for (const Sample& s : samples) {
      csv << s.trial << ',' << s.q[0] << ',' << s.q[1] << ',' << s.q[2] << ',' << s.q[3] << ',' << s.diameter << "\n";
    }
  }
  const learning::GraspAperture ga(g);

  std::vector<HeldOut> train_sum, test_sum;
  for (std::size_t k = 0; k < train_d.size(); ++k) train_sum.push_back(summarise(ga, train_d[k], per_train[k]));
  for (double d : test_d) {
    std::vector<learning::HandVec> all;
    for (int t = 0; t < 3; ++t) {
      bool dropped = false;
      const auto s = graspTrial(d, rng, 3.0, &dropped);
      all.insert(all.end(), s.begin(), s.end());
    }
    test_sum.push_back(summarise(ga, d, all));
  }

  const examples::OutputDir report(opt.report);
  drawReport(train_sum, test_sum, report.file("grasp_aperture.png"));
  std::ofstream md = report.open("grasp_aperture.md");
  md << "# GraspAperture: g_a(Θ) on the simulated hand (thesis §7.3, Fig. 7-5)\n\n"
     << "Written by `domo_train_grasp_aperture --seed " << opt.seed << " --trials " << opt.trials
     << "` (examples/train_grasp_aperture.cpp); the model is `data/learning/grasp_aperture.json`.\n\n"
     << "**What is simulated, and how.** The hand, its SEAs and the cylinders are the simulated Domo (MuJoCo, 1 kHz); "
        "the disturbing pushes are scripted random forces on the cylinder; the cylinder diameters (the labels) are the "
        "scenario's. g_a sees only the measured hand joint angles.\n\n"
     << "Training: " << desc.str() << " " << samples.size() << " samples, " << g.supportVectorCount()
     << " support vectors, training RMSE " << g.provenance.train_rmse * 1000 << " mm; " << dropped_trials << " of "
     << 5 * opt.trials << " trials lost the object during the pushes (their samples up to then are kept).\n\n"
     << "![g_a versus the cylinder diameter](grasp_aperture.png)\n\n"
     << "*Mean (dot) and extent (bar) of g_a over every sample of each cylinder, as in Fig. 7-5; held-out "
     << "cylinders (red) come from 3 fresh grasps each.*\n\n"
     << "| cylinder (mm) | set | samples | mean g_a (mm) | min (mm) | max (mm) | largest error (mm) "
        "|\n|---|---|---|---|---|---|---|\n";
  auto row = [&](const HeldOut& h, const char* set) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %.1f | %s | %zu | %.1f | %.1f | %.1f | %.1f |\n", 1000 * h.diameter, set, h.n,
                  1000 * h.mean, 1000 * h.min, 1000 * h.max, 1000 * h.max_error);
    md << buf;
  };
  for (const HeldOut& h : train_sum) row(h, "training");
  for (const HeldOut& h : test_sum) row(h, "held out");
  double worst = 0.0;
  for (const HeldOut& h : test_sum) worst = std::max(worst, h.max_error);
  md << "\nThe thesis: \"ga(Θ) can predict the cylinder size within 10mm across the set of stable grasps\". Here the "
     << "largest error on the held-out cylinders is " << std::round(worst * 10000) / 10 << " mm.\n";
  std::printf("model: %s (%d support vectors, C %.3g, gamma %.3g, CV RMSE %.2f mm); held-out worst error %.1f mm\n",
              opt.model.c_str(), g.supportVectorCount(), sel.params.C, sel.params.gamma, sel.validation_rmse * 1000,
              worst * 1000);
  return 0;
}

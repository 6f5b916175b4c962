// Learning speed: the learned detectors' 100 Hz updates with the shipped models (thesis §7.2, §7.3),
// and the SVR evaluation beside OpenCV's own prediction (the peer).
#include <benchmark/benchmark.h>

#include <cmath>

#include <opencv2/ml.hpp>

#include "domo/body/arm_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"

namespace {

using namespace domo;
using learning::ArmVec;
using learning::HandVec;

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

void BM_GraspApertureEstimate(benchmark::State& state) {
  const learning::GraspAperture ga = learning::GraspAperture::loadDefault();
  HandVec q(0.2, 1.1, 1.05, 0.0);
  double d = 0.0;
  for (auto _ : state) {
    q[0] += 1e-9;
    benchmark::DoNotOptimize(ga.estimate(q, d));
    benchmark::DoNotOptimize(d);
  }
  state.counters["support_vectors"] = ga.model().supportVectorCount();
}
BENCHMARK(BM_GraspApertureEstimate);

void BM_OpenCvSvmPredictPeer(benchmark::State& state) {
  // The same machine as BM_GraspApertureEstimate, predicted by cv::ml::SVM (trained on the model's
  // own support vectors: the evaluation cost is what is compared).
  const learning::SupportVectorRegressor g =
      learning::SupportVectorRegressor::load(dataPath("learning/grasp_aperture.json"));
  const int n = g.supportVectorCount();
  cv::Mat samples(n, 4, CV_32F), responses(n, 1, CV_32F);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 4; ++j) samples.at<float>(i, j) = float(g.supportVectors()(i, j));
    responses.at<float>(i, 0) = float(g.coefficients()[i]);
  }
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::EPS_SVR);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setGamma(g.gamma());
  svm->setC(1.0);
  svm->setP(0.001);
  svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses));
  cv::Mat x(1, 4, CV_32F, cv::Scalar(0.1f));
  for (auto _ : state) benchmark::DoNotOptimize(svm->predict(x));
  state.counters["support_vectors"] = svm->getSupportVectors().rows;
}
BENCHMARK(BM_OpenCvSvmPredictPeer);

void BM_GraspDetectUpdate(benchmark::State& state) {
  learning::GraspDetect g = learning::GraspDetect::loadDefault();
  const HandVec q(0.2, 1.1, 1.05, 0.0), qd = HandVec::Zero(), tau(0.3, 0.3, 0.3, 0.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    benchmark::DoNotOptimize(g.update(q, qd, tau, t));
  }
}
BENCHMARK(BM_GraspDetectUpdate);

void BM_ContactDetectUpdate(benchmark::State& state) {
  const body::ArmModel arm(model(), body::Side::right);
  learning::ContactDetect c = learning::ContactDetect::loadDefault(arm);
  ArmVec q;
  q << 0.8, 0.3, 0.1, 1.2, 0.1, -0.2;
  const ArmVec G = arm.gravityTorques(q);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    const ArmVec qd = ArmVec::Constant(0.1 * std::sin(t));
    benchmark::DoNotOptimize(c.update(q, qd, G, 0.3, t));
  }
}
BENCHMARK(BM_ContactDetectUpdate);

}  // namespace

BENCHMARK_MAIN();

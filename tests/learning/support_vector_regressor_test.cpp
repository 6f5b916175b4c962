// SupportVectorRegressor: fits, agreement with OpenCV's own prediction, files and their errors,
// allocation-free prediction, cross-validated parameter choice.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/ml.hpp>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"
#include "domo/learning/support_vector_regressor.hpp"

using namespace domo;
using namespace domo::learning;

namespace {

struct Data {
  MatX X;
  VecX y;
};

/// y = sin(x0) + 0.5 x1 on a grid, with seeded noise.
Data sineData(int n, double noise, std::uint64_t seed) {
  Rng rng(seed);
  Data d{MatX(n, 2), VecX(n)};
  for (int i = 0; i < n; ++i) {
    d.X(i, 0) = rng.uniform(0.0, 2.0 * M_PI);
    d.X(i, 1) = rng.uniform(-1.0, 1.0);
    d.y[i] = std::sin(d.X(i, 0)) + 0.5 * d.X(i, 1) + rng.normal(0.0, noise);
  }
  return d;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("domo_svr_test_" + name)).string();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

SvrParams fitParams() {
  SvrParams p;
  p.C = 10.0;
  p.epsilon = 0.02;
  p.gamma = 0.5;
  return p;
}

}  // namespace

TEST(SupportVectorRegressor, FitsASmoothFunctionAndGeneralises) {
  const Data train = sineData(200, 0.01, 1);
  const Data test = sineData(100, 0.0, 2);
  const SupportVectorRegressor r = SupportVectorRegressor::train(train.X, train.y, fitParams());
  EXPECT_TRUE(r.trained());
  EXPECT_EQ(r.inputDimension(), 2);
  EXPECT_GT(r.supportVectorCount(), 0);
  EXPECT_LT(r.rmse(test.X, test.y), 0.05);
  EXPECT_EQ(r.provenance.samples, 200u);
  EXPECT_NEAR(r.provenance.train_rmse, r.rmse(train.X, train.y), 1e-12);
}

TEST(SupportVectorRegressor, AgreesWithOpenCvsOwnPrediction) {
  // An independent evaluation: OpenCV's SVM trained on the same standardised data predicts the same.
  const Data train = sineData(80, 0.02, 3);
  const SvrParams p = fitParams();
  const SupportVectorRegressor r = SupportVectorRegressor::train(train.X, train.y, p);
  cv::Mat samples(80, 2, CV_32F), responses(80, 1, CV_32F);
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 2; ++j) samples.at<float>(i, j) = float((train.X(i, j) - r.inputMean()[j]) / r.inputScale()[j]);
    responses.at<float>(i, 0) = float(train.y[i]);
  }
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::EPS_SVR);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setC(p.C);
  svm->setP(p.epsilon);
  svm->setGamma(p.gamma);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, p.max_iterations, p.tolerance));
  ASSERT_TRUE(svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses)));
  Rng rng(4);
  for (int k = 0; k < 50; ++k) {
    Vec2 x(rng.uniform(0.0, 2.0 * M_PI), rng.uniform(-1.0, 1.0));
    cv::Mat s(1, 2, CV_32F);
    for (int j = 0; j < 2; ++j) s.at<float>(0, j) = float((x[j] - r.inputMean()[j]) / r.inputScale()[j]);
    const double cv_y = svm->predict(s);
    double y = 0.0;
    ASSERT_EQ(r.predict(x, y), Status::ok);
    EXPECT_NEAR(y, cv_y, 1e-4) << "at " << x.transpose();
  }
}

TEST(SupportVectorRegressor, TheEpsilonTubeBoundsTheTrainingError) {
  // Points on a line: a wide tube and a large C keep every training residual within ε (+ the
  // solver tolerance), a property of the ε-insensitive loss, not of the kernel.
  MatX X(30, 1);
  VecX y(30);
  for (int i = 0; i < 30; ++i) {
    X(i, 0) = i / 29.0;
    y[i] = 2.0 * X(i, 0) - 1.0;
  }
  SvrParams p;
  p.C = 1000.0;
  p.epsilon = 0.1;
  p.gamma = 1.0;
  const SupportVectorRegressor r = SupportVectorRegressor::train(X, y, p);
  for (int i = 0; i < 30; ++i) EXPECT_LE(std::abs(r(X.row(i).transpose()) - y[i]), 0.1 + 1e-3);
  // And fewer points than samples are support vectors (the ones on or outside the tube).
  EXPECT_LT(r.supportVectorCount(), 30);
}

TEST(SupportVectorRegressor, PredictRejectsBadInputWithoutAllocating) {
  const Data train = sineData(60, 0.01, 5);
  const SupportVectorRegressor r = SupportVectorRegressor::train(train.X, train.y, fitParams());
  double y = 42.0;
  const Vec2 good(1.0, 0.2);
  const Vec3 wrong(1.0, 0.2, 0.3);
  const Vec2 nan(NAN, 0.0);
  domo::test::AllocationCounter count;
  EXPECT_EQ(r.predict(good, y), Status::ok);
  const double first = y;
  EXPECT_EQ(r.predict(wrong, y), Status::invalid_input);
  EXPECT_EQ(r.predict(nan, y), Status::invalid_input);
  for (int i = 0; i < 1000; ++i) (void)r.predict(good, y);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(y, first);  // rejected inputs left y alone; repeated predictions are identical
  SupportVectorRegressor untrained;
  EXPECT_EQ(untrained.predict(good, y), Status::no_estimate);
  EXPECT_THROW(untrained(good), std::invalid_argument);
}

TEST(SupportVectorRegressor, TrainingRejectsBadData) {
  const Data d = sineData(10, 0.0, 6);
  EXPECT_THROW(SupportVectorRegressor::train(MatX(0, 2), VecX(0)), std::invalid_argument);
  EXPECT_THROW(SupportVectorRegressor::train(d.X, VecX::Zero(9)), std::invalid_argument);
  MatX bad = d.X;
  bad(3, 1) = NAN;
  EXPECT_THROW(SupportVectorRegressor::train(bad, d.y), std::invalid_argument);
  SvrParams p;
  p.gamma = 0.0;
  EXPECT_THROW(SupportVectorRegressor::train(d.X, d.y, p), std::invalid_argument);
  p = SvrParams{};
  p.C = -1.0;
  EXPECT_THROW(SupportVectorRegressor::train(d.X, d.y, p), std::invalid_argument);
}

TEST(SupportVectorRegressor, SaveLoadRoundTripKeepsPredictionsAndProvenance) {
  const Data train = sineData(120, 0.01, 7);
  SupportVectorRegressor r = SupportVectorRegressor::train(train.X, train.y, fitParams());
  r.input_names = {"a", "b"};
  r.output_name = "y";
  r.provenance.program = "test";
  r.provenance.seed = 77;
  r.provenance.description = "sine";
  const std::string path = tempPath("roundtrip.json");
  r.save(path);
  const SupportVectorRegressor back = SupportVectorRegressor::load(path, 2);
  EXPECT_EQ(back.input_names, r.input_names);
  EXPECT_EQ(back.output_name, "y");
  EXPECT_EQ(back.provenance.program, "test");
  EXPECT_EQ(back.provenance.seed, 77u);
  EXPECT_EQ(back.provenance.samples, 120u);
  Rng rng(8);
  for (int k = 0; k < 20; ++k) {
    const Vec2 x(rng.uniform(0.0, 6.0), rng.uniform(-1.0, 1.0));
    EXPECT_NEAR(back(x), r(x), 1e-12);
  }
  std::remove(path.c_str());
}

TEST(SupportVectorRegressor, LoadNamesTheFileTheKeyAndTheProblem) {
  const Data train = sineData(40, 0.01, 9);
  const SupportVectorRegressor r = SupportVectorRegressor::train(train.X, train.y, fitParams());
  const std::string good = tempPath("good.json");
  r.save(good);
  std::ifstream in(good);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  auto expectError = [&](const std::string& name, const std::string& content, const std::string& key,
                         const std::string& problem_part, int expected_inputs = 0) {
    const std::string path = tempPath(name);
    writeFile(path, content);
    try {
      SupportVectorRegressor::load(path, expected_inputs);
      ADD_FAILURE() << name << ": no error";
    } catch (const ModelError& e) {
      EXPECT_EQ(e.file(), path) << name;
      EXPECT_EQ(e.key(), key) << name << ": " << e.what();
      EXPECT_NE(e.problem().find(problem_part), std::string::npos) << name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
    std::remove(path.c_str());
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) t.replace(pos, from.size(), to);
    return t;
  };
  try {
    SupportVectorRegressor::load(tempPath("missing.json"));
    ADD_FAILURE() << "missing file loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.key(), "<file>");
  }
  expectError("malformed.json", "{\"format\": ", "format", "malformed JSON");  // the value of "format" is cut off
  expectError("format.json", replace("\"domo-svr\"", "\"other\""), "format", "domo-svr");
  expectError("version.json", replace("\"version\": 1", "\"version\": 2"), "version", "must be 1");
  expectError("gamma.json", replace("\"gamma\": ", "\"gamma\": -1, \"x\": "), "gamma", "> 0");
  expectError("nogamma.json", replace("\"gamma\": ", "\"gammas\": "), "gamma", "missing");
  expectError("rho.json", replace("\"rho\": ", "\"rho\": \"one\", \"x\": "), "rho", "number");
  expectError("inputs.json", text, "input_mean", "expected 3", 3);
  // A support vector with the wrong number of entries.
  {
    std::string t = text;
    const auto pos = t.find("\"support_vectors\": [");
    ASSERT_NE(pos, std::string::npos);
    t.insert(pos + std::string("\"support_vectors\": [").size(), "[1.0], ");
    expectError("svsize.json", t, "support_vectors[0]", "expected 2");
  }
  // A scale of zero.
  {
    std::string t = text;
    const auto pos = t.find("\"input_scale\": [");
    ASSERT_NE(pos, std::string::npos);
    const auto start = pos + std::string("\"input_scale\": [").size();
    const auto comma = t.find(',', start);
    t.replace(start, comma - start, "0.0");
    expectError("scale.json", t, "input_scale", "> 0");
  }
  std::remove(good.c_str());
}

TEST(SupportVectorRegressor, CrossValidationPicksAGoodKernelWidthDeterministically) {
  const Data d = sineData(90, 0.02, 10);
  Rng a(11), b(11);
  const SvrSelection s1 = selectSvrParams(d.X, d.y, fitParams(), {1.0, 10.0}, {0.001, 0.5, 200.0}, 3, a);
  const SvrSelection s2 = selectSvrParams(d.X, d.y, fitParams(), {1.0, 10.0}, {0.001, 0.5, 200.0}, 3, b);
  EXPECT_EQ(s1.params.gamma, s2.params.gamma);
  EXPECT_EQ(s1.params.C, s2.params.C);
  EXPECT_EQ(s1.validation_rmse, s2.validation_rmse);
  // A kernel far too narrow (200) or far too wide (0.001) generalises worse than 0.5.
  EXPECT_EQ(s1.params.gamma, 0.5);
  EXPECT_LT(s1.validation_rmse, 0.1);
  Rng c(1);
  EXPECT_THROW(selectSvrParams(d.X, d.y, fitParams(), {}, {1.0}, 3, c), std::invalid_argument);
  EXPECT_THROW(selectSvrParams(d.X, d.y, fitParams(), {1.0}, {1.0}, 1, c), std::invalid_argument);
}

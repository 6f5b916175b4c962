// Units of the skills' perception and motion: the LatestValue hand-off, the HSV skin model with
// decaying weights (§8.1.2), the minimum-jerk joint trajectory, the face detector's errors.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "domo/skills/face_detector.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/skin_model.hpp"

using namespace domo;
using namespace domo::skills;

namespace {
struct Sample {
  std::uint64_t n = 0;
  std::uint64_t twice = 0;  // 2n: a torn read would break the relation
  Vec3 v = Vec3::Zero();
};
}  // namespace

TEST(LatestValue, HandsOverOnlyNewValuesAndTheNewest) {
  LatestValue<Sample> box;
  Sample out;
  EXPECT_FALSE(box.read(out));
  box.write({1, 2, Vec3::Ones()});
  box.write({2, 4, Vec3::Ones()});
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out.n, 2u);  // the newest, the older one was overwritten
  EXPECT_FALSE(box.read(out));
  EXPECT_EQ(out.n, 2u);  // unchanged when nothing new
  box.write({3, 6, Vec3::Zero()});
  domo::test::AllocationCounter count;
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out.n, 3u);
  box.write({4, 8, Vec3::Zero()});
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(box.written(), 4u);
}

TEST(LatestValue, AProducerThreadNeverTearsAValue) {
  LatestValue<Sample> box;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= 200000; ++i) box.write({i, 2 * i, Vec3::Constant(double(i))});
    done = true;
  });
  std::uint64_t last = 0, reads = 0;
  Sample s;
  for (;;) {
    const bool finished = done.load();
    while (box.read(s)) {
      ++reads;
      ASSERT_EQ(s.twice, 2 * s.n);
      ASSERT_EQ(s.v.x(), double(s.n));
      ASSERT_GT(s.n, last);  // values arrive in order, never twice
      last = s.n;
    }
    if (finished) break;
  }
  producer.join();
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(last, 200000u);
}

namespace {

/// A BGR image with a rectangle of a skin tone (with a little texture) on a blue-green background.
cv::Mat skinScene(const cv::Scalar& skin_bgr, int seed) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(140, 120, 40));
  cv::rectangle(img, cv::Rect(40, 30, 40, 40), skin_bgr, cv::FILLED);
  cv::Mat noise(img.size(), CV_8UC3);
  cv::theRNG().state = std::uint64_t(seed);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::add(img, noise, img);
  return img;
}

}  // namespace

TEST(SkinModel, LearnsTheFacePatchAndScoresSkinAboveBackground) {
  SkinModel m;
  EXPECT_FALSE(m.trained());
  const cv::Mat img = skinScene(cv::Scalar(120, 150, 205), 1);
  m.setImage(img);
  EXPECT_EQ(m.probability(cv::Rect(40, 30, 40, 40)), 0.0);  // nothing learned yet
  m.learn(cv::Rect(40, 30, 40, 40));                        // the "face box": the skin rectangle
  m.step();
  EXPECT_TRUE(m.trained());
  // p(K|skin) = mean p(k|skin): high inside, ~0 on the background.
  const cv::Mat next = skinScene(cv::Scalar(120, 150, 205), 2);
  m.setImage(next);
  EXPECT_GT(m.probability(cv::Rect(45, 35, 30, 30)), 0.6);
  EXPECT_LT(m.probability(cv::Rect(100, 70, 40, 40)), 0.05);
  // The learned patch is the centre of the box (x 25-75 %, y 30-85 %): 20 × 22 pixels.
  double total = 0.0;
  for (double w : m.weights()) total += w;
  EXPECT_NEAR(total, m.totalWeight(), 1e-9);
  EXPECT_NEAR(total, 20 * 22 * (1.0 - 0.001), 1e-6);  // one step of decay
  // A pixel of low saturation is never skin.
  EXPECT_EQ(m.pixelProbability(10, 10, 200), 0.0);
}

TEST(SkinModel, WeightsDecayLinearlyAndVanishAfterAThousandSteps) {
  SkinModel m;
  const cv::Mat img = skinScene(cv::Scalar(120, 150, 205), 3);
  m.setImage(img);
  m.learn(cv::Rect(40, 30, 40, 40));
  const double w0 = 20 * 22;  // initial weight 1 per pixel
  for (int i = 0; i < 500; ++i) m.step();
  EXPECT_NEAR(m.totalWeight(), w0 * 0.5, 1e-6);  // 1 − 0.001 · 500
  m.learn(cv::Rect(40, 30, 40, 40));             // a second contribution 500 steps later
  for (int i = 0; i < 250; ++i) m.step();
  EXPECT_NEAR(m.totalWeight(), w0 * (0.25 + 0.75), 1e-6);
  for (int i = 0; i < 250; ++i) m.step();
  EXPECT_NEAR(m.totalWeight(), w0 * 0.5, 1e-6);  // the first is gone at 1000 steps
  for (int i = 0; i < 500; ++i) m.step();
  EXPECT_NEAR(m.totalWeight(), 0.0, 1e-6);
  EXPECT_FALSE(m.trained());
}

TEST(SkinModel, AdaptsToANewSkinToneAndDoesNotAllocateAfterTheFirstImage) {
  SkinModel m;
  const cv::Mat day = skinScene(cv::Scalar(120, 150, 205), 4);
  const cv::Mat night = skinScene(cv::Scalar(60, 110, 200), 5);  // a redder, more saturated tone (Fig. 8-5)
  m.setImage(day);
  m.learn(cv::Rect(40, 30, 40, 40));
  m.step();
  m.setImage(night);
  const double before = m.probability(cv::Rect(45, 35, 30, 30));
  domo::test::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) {
    m.setImage(night);
    m.learn(cv::Rect(40, 30, 40, 40));
    m.step();
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(m.probability(cv::Rect(45, 35, 30, 30)), 0.6);
  EXPECT_LT(before, 0.3);
  m.setImage(day);
  EXPECT_LT(m.probability(cv::Rect(45, 35, 30, 30)), 0.3);  // the old tone has decayed away
  SkinModelParams bad;
  bad.decay_per_step = 0.0;
  EXPECT_THROW(SkinModel{bad}, std::invalid_argument);
}

TEST(JointTrajectory, MinimumJerkMoveRespectsTheSpeedLimitAndEndsAtTheGoal) {
  JointTrajectory tr;
  ArmVec q0 = ArmVec::Zero(), q1;
  q1 << 0.9, -0.3, 0.2, 1.2, 0.0, 0.1;
  tr.start(q0, q1, 2.0, 0.8, 0.5);
  EXPECT_NEAR(tr.duration(), 1.875 * 1.2 / 0.8, 1e-12);
  EXPECT_TRUE(tr.at(2.0).isApprox(q0));
  EXPECT_TRUE(tr.at(2.0 + tr.duration()).isApprox(q1));
  EXPECT_TRUE(tr.at(100.0).isApprox(q1));
  EXPECT_TRUE(tr.at(2.0 + 0.5 * tr.duration()).isApprox(0.5 * (q0 + q1)));  // symmetric profile
  double peak = 0.0;
  for (double t = 2.0; t < 2.0 + tr.duration(); t += 0.001)
    peak = std::max(peak, ((tr.at(t + 0.001) - tr.at(t)) / 0.001).cwiseAbs().maxCoeff());
  EXPECT_NEAR(peak, 0.8, 0.01);
  EXPECT_FALSE(tr.finished(2.5));
  EXPECT_TRUE(tr.finished(2.0 + tr.duration()));
  tr.start(q0, q0 + ArmVec::Constant(0.01), 0.0, 0.8, 0.5);
  EXPECT_DOUBLE_EQ(tr.duration(), 0.5);  // short moves take the minimum duration
}

TEST(FaceDetector, NamesAMissingCascadeAndIgnoresBadImages) {
  FaceDetectorParams p;
  p.cascade_file = "/nonexistent/cascade.xml";
  try {
    FaceDetector d(p);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cascade.xml"), std::string::npos);
  }
  FaceDetector d;
  EXPECT_TRUE(d.detect(cv::Mat()).empty());
  EXPECT_TRUE(d.detect(cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 0))).empty());
  EXPECT_TRUE(d.detect(cv::Mat(120, 160, CV_8UC1, cv::Scalar(128))).empty());  // a blank image has no face
}

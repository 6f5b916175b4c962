#include "domo/attention/block_tracker.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::attention {
namespace {

// A textured face-like patch pasted at a given position into a textured scene.
struct Scene {
  cv::Mat background, patch;
  explicit Scene(std::uint64_t seed) {
    Rng rng(seed);
    background = vision::synthetic::randomTexture(cv::Size(160, 120), rng, 200, 1.0);
    patch = vision::synthetic::randomTexture(cv::Size(16, 16), rng, 30, 0.7);
  }
  cv::Mat at(cv::Point top_left) const {
    cv::Mat img = background.clone();
    patch.copyTo(img(cv::Rect(top_left, patch.size())));
    return img;
  }
};

TEST(BlockTracker, FollowsABlockMovingWithinTheWindow) {
  const Scene scene(1);
  BlockTracker tracker;  // 4×4 block, ±3 px window (§8.1.2)
  cv::Point tl(40, 50);
  const Vec2 start = Vec2(tl.x + 8, tl.y + 8);  // a pixel in the middle of the patch
  ASSERT_TRUE(tracker.start(scene.at(tl), start, 0.0));
  const Vec2 offset = tracker.last().value.pixel - Vec2(tl.x, tl.y);
  EXPECT_NEAR(tracker.last().value.confidence, 1.0, 1e-12);
  const cv::Point steps[] = {{2, 1}, {3, -2}, {-1, 3}, {0, 0}, {3, 3}, {-3, -3}, {2, 0}};
  double t = 0.0;
  for (int i = 0; i < 20; ++i) {
    tl += steps[i % 7];
    t += 1.0 / 30;
    const Stamped<TrackState> s = tracker.update(scene.at(tl), t);
    ASSERT_EQ(s.status, Status::ok) << "frame " << i;
    EXPECT_EQ(s.stamp, t);
    EXPECT_EQ(s.value.pixel, Vec2(tl.x, tl.y) + offset) << "frame " << i;
    EXPECT_NEAR(s.value.confidence, 1.0, 1e-12);  // the block is unchanged
    EXPECT_EQ(s.value.low_confidence_frames, 0);
  }
}

TEST(BlockTracker, ConfidenceIsThePixelSumDifferenceWithTheInitialBlock) {
  cv::Mat a(40, 40, CV_8UC1, cv::Scalar(100));
  BlockTracker tracker;
  ASSERT_TRUE(tracker.start(a, Vec2(20, 20), 0.0));
  // Every pixel brighter by 51: SAD = 16 · 51 → confidence 1 − 51/255 = 0.8.
  const cv::Mat b(40, 40, CV_8UC1, cv::Scalar(151));
  const auto s = tracker.update(b, 0.1);
  ASSERT_EQ(s.status, Status::ok);
  EXPECT_NEAR(s.value.confidence, 0.8, 1e-12);
  EXPECT_EQ(s.value.low_confidence_frames, 1);  // below the 0.85 threshold
}

TEST(BlockTracker, IsLostAfterSixtyLowConfidenceFrames) {
  const Scene scene(2);
  BlockTracker tracker;
  const cv::Point tl(60, 40);
  ASSERT_TRUE(tracker.start(scene.at(tl), Vec2(tl.x + 8, tl.y + 8), 0.0));
  // The patch is covered by something else: the confidence drops and stays low.
  cv::Mat occluded = scene.at(tl);
  cv::rectangle(occluded, cv::Rect(tl.x - 10, tl.y - 10, 40, 40), cv::Scalar(255), cv::FILLED);
  for (int i = 1; i <= 60; ++i) {
    const auto s = tracker.update(occluded, i / 30.0);
    ASSERT_EQ(s.status, Status::ok) << "frame " << i;  // still tracking: at most 60 low frames
    EXPECT_LT(s.value.confidence, 0.85);
    EXPECT_EQ(s.value.low_confidence_frames, i);
  }
  const auto lost = tracker.update(occluded, 61 / 30.0);
  EXPECT_EQ(lost.status, Status::no_estimate);  // more than 60 frames: lost (§8.1.2)
  EXPECT_FALSE(tracker.tracking());
  EXPECT_EQ(tracker.update(scene.at(tl), 62 / 30.0).status, Status::no_estimate);
}

TEST(BlockTracker, ARecoveryResetsTheLowConfidenceCount) {
  const cv::Mat normal(40, 40, CV_8UC1, cv::Scalar(100)), bright(40, 40, CV_8UC1, cv::Scalar(151));
  BlockTracker tracker;
  ASSERT_TRUE(tracker.start(normal, Vec2(20, 20), 0.0));
  for (int i = 1; i <= 50; ++i) tracker.update(bright, i / 30.0);
  EXPECT_EQ(tracker.last().value.low_confidence_frames, 50);
  const auto s = tracker.update(normal, 51 / 30.0);
  EXPECT_EQ(s.status, Status::ok);
  EXPECT_NEAR(s.value.confidence, 1.0, 1e-12);
  EXPECT_EQ(s.value.low_confidence_frames, 0);
  // The count starts again: another 60 low frames are tolerated.
  for (int i = 52; i <= 111; ++i) EXPECT_EQ(tracker.update(bright, i / 30.0).status, Status::ok);
  EXPECT_EQ(tracker.update(bright, 112 / 30.0).status, Status::no_estimate);
}

TEST(BlockTracker, MotionBeyondTheWindowIsNotFollowed) {
  const Scene scene(4);
  BlockTracker tracker;
  cv::Point tl(50, 50);
  ASSERT_TRUE(tracker.start(scene.at(tl), Vec2(tl.x + 8, tl.y + 8), 0.0));
  const Vec2 before = tracker.last().value.pixel;
  tl += cv::Point(7, 0);  // more than the ±3 px window
  const auto s = tracker.update(scene.at(tl), 0.1);
  EXPECT_LE((s.value.pixel - before).lpNorm<Eigen::Infinity>(), 3.0);
  EXPECT_LT(s.value.confidence, 0.95);
}

TEST(BlockTracker, StaysInsideTheImageAndRejectsBadInput) {
  cv::Mat img(30, 30, CV_8UC1, cv::Scalar(0));
  cv::rectangle(img, cv::Rect(0, 0, 6, 6), cv::Scalar(200), cv::FILLED);
  BlockTracker tracker;
  EXPECT_FALSE(tracker.start(img, Vec2(0.0, 0.0), 0.0));  // the block does not fit
  EXPECT_FALSE(tracker.start(cv::Mat(), Vec2(10, 10), 0.0));
  EXPECT_FALSE(tracker.start(cv::Mat(30, 30, CV_8UC3), Vec2(10, 10), 0.0));
  EXPECT_FALSE(tracker.start(img, Vec2(NAN, 10), 0.0));
  EXPECT_EQ(tracker.update(img, 0.0).status, Status::no_estimate);  // not started
  ASSERT_TRUE(tracker.start(img, Vec2(1.5, 1.5), 0.0));
  for (int i = 0; i < 5; ++i) {
    const auto s = tracker.update(img, 0.1 * i);
    ASSERT_EQ(s.status, Status::ok);
    EXPECT_GE(s.value.pixel.x(), 1.5);
    EXPECT_GE(s.value.pixel.y(), 1.5);
  }
  EXPECT_EQ(tracker.update(cv::Mat(), 1.0).status, Status::invalid_input);
  EXPECT_EQ(tracker.update(cv::Mat(20, 20, CV_8UC1, cv::Scalar(0)), 1.0).status, Status::invalid_input);
  EXPECT_EQ(tracker.update(cv::Mat(30, 30, CV_16UC1, cv::Scalar(0)), 1.0).status, Status::invalid_input);
  EXPECT_TRUE(tracker.tracking());  // bad frames do not end the track
  EXPECT_EQ(tracker.update(img, 1.1).status, Status::ok);
}

TEST(BlockTracker, UpdateDoesNotAllocate) {
  const Scene scene(5);
  BlockTracker tracker;
  ASSERT_TRUE(tracker.start(scene.at({30, 30}), Vec2(38, 38), 0.0));
  const cv::Mat next = scene.at({32, 31});
  domo::test::AllocationCounter count;
  for (int i = 0; i < 10; ++i) tracker.update(next, 0.1 * i);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(BlockTrackerParams, ValidateNamesTheBadField) {
  BlockTrackerParams p;
  p.block_size = 0;
  EXPECT_THROW(BlockTracker{p}, std::invalid_argument);
  p = BlockTrackerParams{};
  p.confidence_threshold = 1.5;
  try {
    BlockTracker t(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("confidence_threshold"), std::string::npos);
  }
}

}  // namespace
}  // namespace domo::attention

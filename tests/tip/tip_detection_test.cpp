// Tip detection as the fastest-moving point of the motion model, thesis §9.1.2.
#include "domo/tip/tip_detection.hpp"

#include <gtest/gtest.h>

namespace domo::tip {
namespace {

TEST(TipDetection, PicksTheFastestEdgeRelativeToTheBackground) {
  std::vector<MotionEdge> edges = {
      {Vec2(10, 10), Vec2(1, 0), 1.0},
      {Vec2(50, 60), Vec2(6, 8), 1.0},  // 10 px: the tip
      {Vec2(80, 20), Vec2(0, 4), 1.0},
  };
  auto d = detectFastestPoint(edges, stillBackground(), {}, 0.5);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value, Vec2(56, 68));  // its position in the second frame
  EXPECT_EQ(d.stamp, 0.5);
  // The camera pans 12 px to the right: everything static moves (12, 0); the tip's own motion is
  // what remains. The edge moving (12, 0) is background, the one moving (12, 5) moves 5 px.
  Mat23 pan;
  pan << 1, 0, 12, 0, 1, 0;
  edges = {{Vec2(10, 10), Vec2(12, 0), 1.0}, {Vec2(50, 60), Vec2(12, 5), 1.0}, {Vec2(80, 20), Vec2(14, 0), 1.0}};
  d = detectFastestPoint(edges, pan);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value, Vec2(62, 65));
  // Weights scale the speed (a low-confidence match loses).
  edges[1].weight = 0.3;
  EXPECT_EQ(detectFastestPoint(edges, pan).value, Vec2(94, 20));
}

TEST(TipDetection, NothingMovingNoDetection) {
  const std::vector<MotionEdge> edges = {{Vec2(10, 10), Vec2(0.5, 0), 1.0}, {Vec2(20, 10), Vec2(std::nan(""), 0), 1.0}};
  EXPECT_EQ(detectFastestPoint(edges, stillBackground()).status, Status::no_estimate);
  EXPECT_EQ(detectFastestPoint({}, stillBackground()).status, Status::no_estimate);
  Mat23 bad = stillBackground();
  bad(0, 2) = std::nan("");
  EXPECT_EQ(detectFastestPoint(edges, bad).status, Status::invalid_input);
}

}  // namespace
}  // namespace domo::tip

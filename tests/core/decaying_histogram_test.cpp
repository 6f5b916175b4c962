#include "domo/core/decaying_histogram.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "allocation_counter.hpp"

namespace domo {
namespace {

using H2 = DecayingHistogram<2>;

H2::Params sesParams(double decay) {
  // The spatial distribution of §6.3.2: 100 x 100 over [-π/2, π/2]^2.
  H2::Params p;
  p.axes = {H2::Axis{-M_PI / 2, M_PI / 2, 100}, H2::Axis{-M_PI / 2, M_PI / 2, 100}};
  p.decay_per_second = decay;
  p.capacity = 1000;
  return p;
}

TEST(DecayingHistogram, BinsAreHalfOpenAndCentred) {
  H2 h(sesParams(0.0));
  const auto idx = h.binOf(Eigen::Vector2d(0.0, -M_PI / 2));
  ASSERT_TRUE(idx);
  EXPECT_EQ((*idx)[0], 50);
  EXPECT_EQ((*idx)[1], 0);
  EXPECT_TRUE(h.binOf(Eigen::Vector2d(M_PI / 2, M_PI / 2)).has_value());  // upper edge is inside
  EXPECT_FALSE(h.binOf(Eigen::Vector2d(2.0, 0)).has_value());
  EXPECT_FALSE(h.binOf(Eigen::Vector2d(NAN, 0)).has_value());
  const double w = M_PI / 100;
  EXPECT_NEAR(h.binCentre({50, 0})[0], 0.5 * w, 1e-12);
  EXPECT_NEAR(h.binCentre({50, 0})[1], -M_PI / 2 + 0.5 * w, 1e-12);
}

TEST(DecayingHistogram, ProbabilityIsEq65) {
  H2 h(sesParams(0.0));
  // Three detections in one bin, one in another: p = 3/4 and 1/4.
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(h.add(Eigen::Vector2d(0.1, 0.2), 0.0));
  ASSERT_TRUE(h.add(Eigen::Vector2d(-0.5, 0.7), 0.0));
  EXPECT_DOUBLE_EQ(h.probability(Eigen::Vector2d(0.1, 0.2)), 0.75);
  EXPECT_DOUBLE_EQ(h.probability(Eigen::Vector2d(-0.5, 0.7)), 0.25);
  EXPECT_DOUBLE_EQ(h.probability(Eigen::Vector2d(1.0, 1.0)), 0.0);
  const auto best = h.argmax();
  ASSERT_TRUE(best);
  EXPECT_EQ(*best, *h.binOf(Eigen::Vector2d(0.1, 0.2)));
}

TEST(DecayingHistogram, WeightsDecayLinearlyAndExpireBelowMinimum) {
  // Δw = 0.1 per second: a detection at t = 0 weighs 1 − 0.1 t and is removed when below 0.01,
  // i.e. after 9.9 s.
  H2 h(sesParams(0.1));
  const Eigen::Vector2d a(0.3, 0.3), b(-0.3, -0.3);
  ASSERT_TRUE(h.add(a, 0.0));
  ASSERT_TRUE(h.add(b, 5.0));
  h.advance(6.0);
  EXPECT_NEAR(h.binWeight(*h.binOf(a)), 0.4, 1e-12);
  EXPECT_NEAR(h.binWeight(*h.binOf(b)), 0.9, 1e-12);
  EXPECT_NEAR(h.totalWeight(), 1.3, 1e-12);
  EXPECT_NEAR(h.probability(b), 0.9 / 1.3, 1e-12);
  h.advance(9.89);
  EXPECT_EQ(h.detections(), 2u);
  h.advance(9.91);
  EXPECT_EQ(h.detections(), 1u);
  EXPECT_EQ(h.binWeight(*h.binOf(a)), 0.0);
  EXPECT_NEAR(h.probability(b), 1.0, 1e-12);
  h.advance(14.91);
  EXPECT_EQ(h.detections(), 0u);
  EXPECT_FALSE(h.argmax().has_value());
}

TEST(DecayingHistogram, SameBinSumsIndividualDecays) {
  H2 h(sesParams(0.2));
  const Eigen::Vector2d x(0.0, 0.0);
  h.add(x, 0.0);
  h.add(x, 1.0);
  h.add(x, 2.0, 0.5);
  h.advance(2.5);
  // (1 − 0.5) + (1 − 0.3) + (0.5 − 0.1)
  EXPECT_NEAR(h.binWeight(*h.binOf(x)), 0.5 + 0.7 + 0.4, 1e-12);
  h.advance(4.5);  // the 0.5-weight detection (expires at 4.45) and the first (4.95) ...
  EXPECT_EQ(h.detections(), 2u);
  EXPECT_NEAR(h.binWeight(*h.binOf(x)), (1 - 0.9) + (1 - 0.7), 1e-12);
}

TEST(DecayingHistogram, CapacityDropsTheDetectionClosestToExpiry) {
  auto p = sesParams(0.1);
  p.capacity = 2;
  H2 h(p);
  h.add(Eigen::Vector2d(0.5, 0.5), 0.0);
  h.add(Eigen::Vector2d(-0.5, 0.5), 1.0);
  h.add(Eigen::Vector2d(0.5, -0.5), 2.0);
  EXPECT_EQ(h.detections(), 2u);
  EXPECT_EQ(h.binWeight(*h.binOf(Eigen::Vector2d(0.5, 0.5))), 0.0);
}

TEST(DecayingHistogram, RejectsBadInput) {
  H2 h(sesParams(0.1));
  EXPECT_FALSE(h.add(Eigen::Vector2d(0, 0), NAN));
  EXPECT_FALSE(h.add(Eigen::Vector2d(0, 0), 0.0, -1.0));
  EXPECT_FALSE(h.add(Eigen::Vector2d(0, 0), 0.0, 0.005));  // below min_weight at birth
  EXPECT_FALSE(h.add(Eigen::Vector2d(5, 0), 0.0));
  EXPECT_EQ(h.detections(), 0u);
  H2::Params bad = sesParams(0.1);
  bad.axes[1].bins = 0;
  EXPECT_THROW(H2{bad}, std::invalid_argument);
  bad = sesParams(-1.0);
  EXPECT_THROW(H2{bad}, std::invalid_argument);
}

TEST(DecayingHistogram, AddAndAdvanceDoNotAllocate) {
  H2 h(sesParams(0.5));
  Rng rng(5);
  test::AllocationCounter count;
  for (int i = 0; i < 5000; ++i) {
    h.add(Eigen::Vector2d(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)), 0.01 * i);
    h.advance(0.01 * i + 0.005);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(h.detections(), 0u);
}

TEST(DecayingHistogram, SamplesFollowTheWeights) {
  H2 h(sesParams(0.0));
  const Eigen::Vector2d a(0.3, 0.3), b(-0.3, -0.3);
  for (int i = 0; i < 3; ++i) h.add(a, 0.0);
  h.add(b, 0.0);
  Rng rng(9);
  int in_a = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto s = h.sample(rng);
    ASSERT_TRUE(s);
    ASSERT_TRUE(h.binOf(*s));
    in_a += (*h.binOf(*s) == *h.binOf(a));
  }
  EXPECT_NEAR(in_a / 4000.0, 0.75, 0.03);
}

TEST(DecayingHistogram, SaveLoadRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path();
  for (double decay : {0.0, 0.05}) {
    H2 h(sesParams(decay));
    Rng rng(13);
    for (int i = 0; i < 200; ++i) h.add(Eigen::Vector2d(rng.normal(0, 0.3), rng.normal(0, 0.3)), 0.1 * i);
    const std::string path = (dir / ("domo_hist_" + std::to_string(decay) + ".txt")).string();
    h.save(path);
    H2 g = H2::load(path);
    EXPECT_EQ(g.detections(), h.detections());
    EXPECT_NEAR(g.totalWeight(), h.totalWeight(), 1e-9);
    EXPECT_EQ(g.argmax(), h.argmax());
    g.advance(30.0);
    h.advance(30.0);
    EXPECT_NEAR(g.totalWeight(), h.totalWeight(), 1e-9);
    std::remove(path.c_str());
  }
}

TEST(DecayingHistogram, LoadErrorsNameTheFileAndProblem) {
  const std::string path = (std::filesystem::temp_directory_path() / "domo_hist_bad.txt").string();
  { std::ofstream(path) << "domo-decaying-histogram 1 3\n"; }
  try {
    H2::load(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos);
    EXPECT_NE(msg.find("dimensions"), std::string::npos);
  }
  { std::ofstream(path) << "domo-decaying-histogram 1 2\n0 1 10\n0 1 10\n0 0.01 100 0\n1\n9999 1 1\n"; }
  EXPECT_THROW(H2::load(path), std::runtime_error);
  EXPECT_THROW(H2::load("/nonexistent/x.txt"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace domo

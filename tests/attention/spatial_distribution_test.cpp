#include "domo/attention/spatial_distribution.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "allocation_counter.hpp"

namespace domo::attention {
namespace {

std::string tempPath(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("domo_attention_") + name)).string();
}

TEST(SpatialDistribution, IsEq65OnA100x100HemisphereHistogram) {
  SpatialDistributionParams p;
  p.decay_per_second = 0.0;
  SpatialDistribution d(p);
  ASSERT_EQ(d.histogram().binCount(), 100u * 100u);
  // Bins of π/100 rad: these two points share a bin, the third is in the next bin along θ.
  const SesPoint a{0.001, 0.2, 1.0}, a2{0.03, 0.2, 2.0}, b{0.001 + M_PI / 100, 0.2, 1.0};
  EXPECT_TRUE(d.add(a, 0.0));
  EXPECT_TRUE(d.add(a2, 0.0));
  EXPECT_TRUE(d.add(a, 0.0));
  EXPECT_TRUE(d.add(b, 0.0));
  EXPECT_NEAR(d.probability(a), 0.75, 1e-12);  // 3 of 4 detections
  EXPECT_NEAR(d.probability(b), 0.25, 1e-12);
  EXPECT_EQ(d.probability(SesPoint{-1.0, -1.0, 1.0}), 0.0);
  EXPECT_NEAR(d.relativeToPeak(b), 1.0 / 3.0, 1e-12);
  const auto peak = d.argmax();
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->theta, 0.5 * M_PI / 100, 1e-12);  // centre of the bin [0, π/100)
  EXPECT_EQ(peak->r, 0.5);
  // Outside the [-π/2, π/2]² hemisphere or not finite: rejected.
  EXPECT_FALSE(d.add(SesPoint{2.0, 0.0, 1.0}, 0.0));
  EXPECT_FALSE(d.add(SesPoint{0.0, NAN, 1.0}, 0.0));
  EXPECT_FALSE(d.add(a, 0.0, 0.0));
  EXPECT_EQ(d.detections(), 4u);
}

TEST(SpatialDistribution, WeightsDecayAtDeltaWPerSecondAndAreDroppedBelow001) {
  SpatialDistribution d(SpatialDistributionParams{100, 0.1});  // Δw_f = 0.1 per second
  const SesPoint x{0.3, -0.2, 1.0}, y{-0.4, 0.1, 1.0};
  d.add(x, 0.0);
  d.advance(5.0);
  EXPECT_NEAR(d.totalWeight(), 0.5, 1e-12);  // 1.0 − 5 × 0.1
  d.add(y, 5.0);
  EXPECT_NEAR(d.probability(x), 0.5 / 1.5, 1e-12);
  EXPECT_NEAR(d.probability(y), 1.0 / 1.5, 1e-12);
  // x reaches 0.01 at t = 9.9 s and is removed just after.
  d.advance(9.89);
  EXPECT_EQ(d.detections(), 2u);
  d.advance(9.91);
  EXPECT_EQ(d.detections(), 1u);
  EXPECT_EQ(d.probability(x), 0.0);
  EXPECT_NEAR(d.probability(y), 1.0, 1e-12);
  d.advance(15.0);
  EXPECT_EQ(d.detections(), 0u);
  EXPECT_FALSE(d.argmax().has_value());
}

TEST(SpatialDistribution, SamplesComeFromTheOccupiedBins) {
  SpatialDistribution d(SpatialDistributionParams{100, 0.0});
  const SesPoint a{0.5, 0.1, 1.0}, b{-0.7, -0.3, 1.0};
  for (int i = 0; i < 9; ++i) d.add(a, 0.0);
  d.add(b, 0.0);
  Rng rng(3);
  int near_a = 0, near_b = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto s = d.sample(rng);
    ASSERT_TRUE(s.has_value());
    const double bin = M_PI / 100;
    if (std::abs(s->theta - a.theta) < bin && std::abs(s->phi - a.phi) < bin) ++near_a;
    if (std::abs(s->theta - b.theta) < bin && std::abs(s->phi - b.phi) < bin) ++near_b;
  }
  EXPECT_EQ(near_a + near_b, 2000);
  EXPECT_NEAR(near_a / 2000.0, 0.9, 0.03);
  SpatialDistribution empty;
  EXPECT_FALSE(empty.sample(rng).has_value());
}

TEST(SpatialDistribution, SaveAndLoadRoundTrip) {
  SpatialDistribution d(SpatialDistributionParams{100, 0.02});
  Rng rng(4);
  for (int i = 0; i < 300; ++i) d.add(SesPoint{rng.normal(0.2, 0.1), rng.normal(-0.1, 0.05), 1.0}, 0.1 * i);
  const std::string path = tempPath("faces.txt");
  d.save(path);
  const SpatialDistribution e = SpatialDistribution::load(path);
  EXPECT_EQ(e.detections(), d.detections());
  EXPECT_NEAR(e.totalWeight(), d.totalWeight(), 1e-9);
  for (int i = 0; i < 50; ++i) {
    const SesPoint q{rng.normal(0.2, 0.15), rng.normal(-0.1, 0.1), 1.0};
    EXPECT_NEAR(e.probability(q), d.probability(q), 1e-12);
  }
  EXPECT_EQ(e.argmax()->theta, d.argmax()->theta);
  EXPECT_EQ(e.params().decay_per_second, 0.02);
  std::filesystem::remove(path);
}

TEST(SpatialDistribution, LoadRejectsOtherFilesNamingThem) {
  const std::string missing = tempPath("missing.txt");
  try {
    SpatialDistribution::load(missing);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  // A 2-D histogram over another range is not a spatial distribution.
  DecayingHistogram<2>::Params p;
  p.axes = {DecayingHistogram<2>::Axis{0.0, 1.0, 10}, DecayingHistogram<2>::Axis{-M_PI / 2, M_PI / 2, 10}};
  const std::string other = tempPath("other.txt");
  DecayingHistogram<2>(p).save(other);
  try {
    SpatialDistribution::load(other);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(other), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("axis 0"), std::string::npos);
  }
  std::filesystem::remove(other);
}

TEST(SpatialDistribution, LoadRejectsExpiredDetectionsAndHugeCounts) {
  // A face seen at t = 0 with Δw = 0.02/s has expired (weight 0.01) at 49.5 s; a file whose clock
  // is 60 s cannot hold it. Saved files only hold live detections.
  const std::string axes = "-1.5707963267948966 1.5707963267948966 100\n-1.5707963267948966 1.5707963267948966 100\n";
  const std::string path = tempPath("expired.txt");
  { std::ofstream(path) << "domo-decaying-histogram 1 2\n" << axes << "0.02 0.01 65536 60\n1\n5050 1 0\n"; }
  try {
    SpatialDistribution::load(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("had expired"), std::string::npos) << e.what();
  }
  // a capacity of 10^9 detections is refused, not allocated
  { std::ofstream(path) << "domo-decaying-histogram 1 2\n" << axes << "0.02 0.01 1000000000 0\n0\n"; }
  EXPECT_THROW(SpatialDistribution::load(path), std::runtime_error);
  std::filesystem::remove(path);
  // and so is a 100 000 × 100 000 distribution in code
  SpatialDistributionParams p;
  p.bins = 100000;
  EXPECT_THROW(SpatialDistribution{p}, std::invalid_argument);
}

TEST(SpatialDistribution, AddingDoesNotAllocate) {
  SpatialDistribution d;
  d.add(SesPoint{0, 0, 1}, 0.0);
  domo::test::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) d.add(SesPoint{0.001 * i, -0.001 * i, 1.0}, 0.01 * i);
  d.probability(SesPoint{0.1, -0.1, 1.0});
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::attention

// Histogram files (the spatial distributions of §6.3.2 are saved in this form) that are not a
// histogram: counts that would allocate gigabytes, rows that make the total disagree with the bins,
// detections from the future or already expired. docs/reliability.md "Bad input".
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

#include "domo/core/decaying_histogram.hpp"

namespace domo {
namespace {

using H2 = DecayingHistogram<2>;

// Loads `text` as a file; returns the std::runtime_error message ("" if it loaded). Any other
// exception (std::bad_alloc above all) fails the test.
std::string loadError(const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / "domo_hist_load_test.txt").string();
  { std::ofstream(path) << text; }
  std::string msg;
  try {
    H2::load(path);
  } catch (const std::runtime_error& e) {
    msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "escaped as another type: " << e.what();
    msg = "?";
  }
  std::remove(path.c_str());
  return msg;
}

const std::string kHeader = "domo-decaying-histogram 1 2\n";
const std::string kAxes = "0 1 10\n0 1 10\n";

TEST(DecayingHistogramLoad, CountsAreBoundedBeforeAllocating) {
  // 10^9 bins (24 GB) and 10^9 live detections (40 GB) used to throw std::bad_alloc.
  EXPECT_NE(loadError(kHeader + "0 1 1000000000\n0 1 1\n0 0.01 100 0\n0\n").find("more than 4194304 bins in all"),
            std::string::npos);
  // 10^5 × 10^5: each axis is small, the product is not
  EXPECT_NE(loadError(kHeader + "0 1 100000\n0 1 100000\n0 0.01 100 0\n0\n").find("more than 4194304 bins"),
            std::string::npos);
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 1000000000 0\n0\n").find("capacity 1000000000 is more than 4194304"),
            std::string::npos);
  // a negative capacity reads as 2^64 − 1
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 -1 0\n0\n").find("is more than 4194304"), std::string::npos);
  // more rows than capacity (decaying) or than bins (not decaying), refused before the rows are read
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 2 0\n3\n").find("3 detections is more than the capacity 2"),
            std::string::npos);
  EXPECT_NE(loadError(kHeader + kAxes + "0 0.01 100 0\n101\n").find("101 bin rows is more than the 100 bins"),
            std::string::npos);
}

TEST(DecayingHistogramLoad, ARepeatedBinRowWouldMakeTheTotalDisagreeWithTheBins) {
  // The second row of bin 3 replaced the first in the bin but was added to the total: total
  // weight 3, bins 2.
  EXPECT_NE(loadError(kHeader + kAxes + "0 0.01 100 0\n2\n3 1 1\n3 2 2\n").find("bin row 1 repeats bin 3"),
            std::string::npos);
  // the same rows in distinct bins load, and the total is the bins' sum
  EXPECT_EQ(loadError(kHeader + kAxes + "0 0.01 100 0\n2\n3 1 1\n4 2 2\n"), "");
}

TEST(DecayingHistogramLoad, DetectionsMustBeLiveAtTheFileClock) {
  // decay 0.1 /s, min weight 0.01, clock 100 s: a detection of w0 = 1 at t = 0 expired at 9.9 s
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 100 100\n1\n3 1 0\n").find("had expired before the file's clock"),
            std::string::npos);
  // one from after the clock would weigh more than its w0
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 100 0\n1\n3 1 5\n").find("later than the file's clock"),
            std::string::npos);
  // at t = 95 it is live (weight 0.5 at 100 s)
  EXPECT_EQ(loadError(kHeader + kAxes + "0.1 0.01 100 100\n1\n3 1 95\n"), "");
}

TEST(DecayingHistogramLoad, WeightsAreBounded) {
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 100 0\n1\n3 1e300 0\n").find("weight must be in [min_weight"),
            std::string::npos);
  EXPECT_NE(loadError(kHeader + kAxes + "0.1 0.01 100 0\n1\n3 0.001 0\n").find("weight must be in [min_weight"),
            std::string::npos);
  EXPECT_NE(loadError(kHeader + kAxes + "0 0.01 100 0\n1\n3 1 1e300\n").find("per detection"), std::string::npos);
}

TEST(DecayingHistogramLoad, ParamsAreBoundedInCodeToo) {
  H2::Params p;
  p.axes = {H2::Axis{0, 1, 100000}, H2::Axis{0, 1, 100000}};
  EXPECT_THROW(H2{p}, std::invalid_argument);
  p.axes = {H2::Axis{0, 1, 10}, H2::Axis{0, 1, 10}};
  p.decay_per_second = 0.1;
  p.capacity = std::size_t{1} << 30;
  EXPECT_THROW(H2{p}, std::invalid_argument);
  p.capacity = 10;
  H2 h(p);
  EXPECT_FALSE(h.add(Eigen::Vector2d(0.5, 0.5), 0.0, 2e6));  // above kMaxWeight
  EXPECT_TRUE(h.add(Eigen::Vector2d(0.5, 0.5), 0.0, 1e6));
}

}  // namespace
}  // namespace domo

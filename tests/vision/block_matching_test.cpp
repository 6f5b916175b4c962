#include "domo/vision/block_matching.hpp"

#include <gtest/gtest.h>

#include <climits>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"

namespace domo::vision {
namespace {

cv::Mat noiseImage(cv::Size size, Rng& rng, int levels = 256) {
  cv::Mat m(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) m.at<std::uint8_t>(y, x) = std::uint8_t(rng.uniformInt(0, levels - 1));
  }
  return m;
}

TEST(SearchOrder, StartsAtTheCentreAndGrowsOutwards) {
  const auto order = searchOrder(5);
  ASSERT_EQ(order.size(), 121u);
  EXPECT_EQ(order[0], cv::Point(0, 0));
  for (std::size_t i = 1; i < order.size(); ++i) {
    EXPECT_LE(order[i - 1].dot(order[i - 1]), order[i].dot(order[i]));
  }
  EXPECT_EQ(searchOrder(0).size(), 1u);
}

// The dense search against a per-pixel brute force with the same tie rule (first in order wins).
void checkDense(int block_half, int radius, cv::Point offset, int levels, std::uint64_t seed) {
  Rng rng(seed);
  const cv::Size size(48, 40);
  const cv::Mat prev = noiseImage(size, rng, levels), next = noiseImage(size, rng, levels);
  const auto order = searchOrder(radius);
  const int m = radius + block_half + std::max(std::abs(offset.x), std::abs(offset.y));
  BlockSearchRect r;
  r.x0 = m;
  r.y0 = m;
  r.x1 = size.width - m;
  r.y1 = size.height - m;
  r.ox = offset.x;
  r.oy = offset.y;
  cv::Mat best(size, CV_16UC1, cv::Scalar(0xFFFF)), index(size, CV_16UC1, cv::Scalar(0));
  BlockSearchScratch scratch;
  denseBlockSearch(prev, next, r, block_half, order, best, index, scratch);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool inside = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
      if (!inside) {
        ASSERT_EQ(best.at<std::uint16_t>(y, x), 0xFFFF);
        continue;
      }
      int bs = INT_MAX, bk = -1;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const int s = blockSad(prev, next, x, y, x + offset.x + order[k].x, y + offset.y + order[k].y, block_half);
        if (s < bs) {
          bs = s;
          bk = int(k);
        }
      }
      ASSERT_EQ(best.at<std::uint16_t>(y, x), bs) << x << "," << y;
      ASSERT_EQ(index.at<std::uint16_t>(y, x), bk) << x << "," << y;
    }
  }
}

TEST(DenseBlockSearch, EqualsBruteForceSad) {
  checkDense(2, 5, {0, 0}, 256, 1);
  checkDense(2, 5, {3, -2}, 256, 2);
  checkDense(2, 5, {0, 0}, 3, 3);  // few grey levels: many ties
  checkDense(1, 2, {-1, 1}, 256, 4);
  checkDense(3, 3, {2, 2}, 256, 5);
  checkDense(7, 1, {0, 0}, 256, 6);
}

TEST(DenseBlockSearch, FindsAKnownShift) {
  Rng rng(7);
  const cv::Mat prev = noiseImage(cv::Size(64, 48), rng);
  cv::Mat next(prev.size(), CV_8UC1, cv::Scalar(0));
  prev(cv::Rect(0, 0, 61, 46)).copyTo(next(cv::Rect(3, 2, 61, 46)));  // next(x + (3, 2)) = prev(x)
  const auto order = searchOrder(5);
  BlockSearchRect r{10, 10, 50, 38, 0, 0};
  cv::Mat best(prev.size(), CV_16UC1, cv::Scalar(0xFFFF)), index(prev.size(), CV_16UC1, cv::Scalar(0));
  BlockSearchScratch scratch;
  denseBlockSearch(prev, next, r, 2, order, best, index, scratch);
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      ASSERT_EQ(best.at<std::uint16_t>(y, x), 0);
      ASSERT_EQ(order[index.at<std::uint16_t>(y, x)], cv::Point(3, 2));
    }
  }
}

TEST(DenseBlockSearch, DoesNotAllocateOnceTheScratchHasGrown) {
  Rng rng(8);
  const cv::Mat prev = noiseImage(cv::Size(64, 48), rng), next = noiseImage(cv::Size(64, 48), rng);
  const auto order = searchOrder(5);
  cv::Mat best(prev.size(), CV_16UC1, cv::Scalar(0xFFFF)), index(prev.size(), CV_16UC1, cv::Scalar(0));
  BlockSearchScratch scratch;
  BlockSearchRect r{8, 8, 56, 40, 0, 0};
  denseBlockSearch(prev, next, r, 2, order, best, index, scratch);
  domo::test::AllocationCounter count;
  denseBlockSearch(prev, next, r, 2, order, best, index, scratch);
  BlockSearchRect smaller{10, 10, 30, 20, 1, 1};
  denseBlockSearch(prev, next, smaller, 2, order, best, index, scratch);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(BlockSsdSurface, EqualsNineBlockSsds) {
  Rng rng(9);
  const cv::Mat prev = noiseImage(cv::Size(40, 40), rng), next = noiseImage(cv::Size(40, 40), rng);
  for (int b = 1; b <= 5; ++b) {
    for (int trial = 0; trial < 20; ++trial) {
      const int pu = rng.uniformInt(b, 39 - b), pv = rng.uniformInt(b, 39 - b);
      const int qu = rng.uniformInt(b + 1, 38 - b), qv = rng.uniformInt(b + 1, 38 - b);
      std::int32_t e[9];
      blockSsdSurface(prev, next, pu, pv, qu, qv, b, e);
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          ASSERT_EQ(e[(j + 1) * 3 + i + 1], blockSsd(prev, next, pu, pv, qu + i, qv + j, b)) << "b " << b;
        }
      }
    }
  }
}

// Direct sums in the test, at every block position of a small image: the SIMD 5×5 path loads 8
// pixels at once and must fall back to a copy where those run past the right edge.
TEST(BlockSsd, EqualsTheDirectSumUpToTheImageBorders) {
  Rng rng(12);
  const cv::Mat prev = noiseImage(cv::Size(23, 17), rng), next = noiseImage(cv::Size(23, 17), rng);
  for (int b = 1; b <= 3; ++b) {
    for (int pv = b; pv < prev.rows - b; ++pv) {
      for (int pu = b; pu < prev.cols - b; ++pu) {
        const int qu = prev.cols - 1 - pu, qv = prev.rows - 1 - pv;  // the mirrored block
        int direct = 0;
        for (int j = -b; j <= b; ++j) {
          for (int i = -b; i <= b; ++i) {
            const int d = int(prev.at<std::uint8_t>(pv + j, pu + i)) - int(next.at<std::uint8_t>(qv + j, qu + i));
            direct += d * d;
          }
        }
        ASSERT_EQ(blockSsd(prev, next, pu, pv, qu, qv, b), direct) << "b " << b << " at " << pu << ", " << pv;
      }
    }
  }
}

TEST(BlockSsdSurfaceMoved, EqualsTheSurfaceAtTheNewLocation) {
  Rng rng(10);
  const cv::Mat prev = noiseImage(cv::Size(30, 24), rng), next = noiseImage(cv::Size(30, 24), rng);
  for (int b = 1; b <= 3; ++b) {
    for (int trial = 0; trial < 30; ++trial) {
      const int pu = rng.uniformInt(b, 29 - b), pv = rng.uniformInt(b, 23 - b);
      const int qu = rng.uniformInt(b + 2, 27 - b), qv = rng.uniformInt(b + 2, 21 - b);  // up to the right edge
      std::int32_t at[9], moved[9], expected[9];
      blockSsdSurface(prev, next, pu, pv, qu, qv, b, at);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          blockSsdSurface(prev, next, pu, pv, qu + dx, qv + dy, b, expected);
          blockSsdSurfaceMoved(prev, next, pu, pv, qu, qv, b, dx, dy, at, moved);
          for (int k = 0; k < 9; ++k) ASSERT_EQ(moved[k], expected[k]) << "b " << b << " move " << dx << ", " << dy;
          std::int32_t in_place[9];
          std::copy(at, at + 9, in_place);
          blockSsdSurfaceMoved(prev, next, pu, pv, qu, qv, b, dx, dy, in_place, in_place);
          for (int k = 0; k < 9; ++k) ASSERT_EQ(in_place[k], expected[k]);
        }
      }
    }
  }
}

TEST(BlockSsd, IsTheSumOfSquaredDifferences) {
  cv::Mat a(5, 5, CV_8UC1, cv::Scalar(10)), c(5, 5, CV_8UC1, cv::Scalar(13));
  c.at<std::uint8_t>(2, 2) = 20;
  EXPECT_EQ(blockSsd(a, c, 2, 2, 2, 2, 2), 24 * 9 + 100);
  EXPECT_EQ(blockSad(a, c, 2, 2, 2, 2, 2), 24 * 3 + 10);
  EXPECT_EQ(blockSsd(a, c, 1, 1, 1, 1, 1), 8 * 9 + 100);  // (2, 2) is in the 3×3 block at (1, 1)
  EXPECT_EQ(blockSsd(a, c, 1, 1, 0, 0, 0), 9);
}

}  // namespace
}  // namespace domo::vision

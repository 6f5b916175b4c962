#include "domo/vision/block_matching.hpp"

#include <algorithm>
#include <cstdlib>

namespace domo::vision {

std::vector<cv::Point> searchOrder(int radius) {
  std::vector<cv::Point> order;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) order.emplace_back(dx, dy);
  }
  std::stable_sort(order.begin(), order.end(), [](const cv::Point& a, const cv::Point& b) {
    return a.x * a.x + a.y * a.y < b.x * b.x + b.y * b.y;
  });
  return order;
}

namespace {

// One row of horizontal block sums: h[j] = Σ_{t=0}^{2B} |a[j + t] − c[j + t]| for j in [0, cols).
template <int B>
inline void horizontalSad(const std::uint8_t* __restrict a, const std::uint8_t* __restrict c, int cols,
                          std::uint16_t* __restrict d, std::uint16_t* __restrict h) {
  const int n = cols + 2 * B;
  for (int j = 0; j < n; ++j) {
    const int x = a[j], y = c[j];
    d[j] = static_cast<std::uint16_t>(x > y ? x - y : y - x);
  }
  for (int j = 0; j < cols; ++j) {
    std::uint16_t s = d[j];
    for (int t = 1; t <= 2 * B; ++t) s = static_cast<std::uint16_t>(s + d[j + t]);
    h[j] = s;
  }
}

template <int B>
void denseSearchImpl(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& r,
                     const std::vector<cv::Point>& order, cv::Mat& best_sad, cv::Mat& best_index,
                     BlockSearchScratch& s) {
  constexpr int n = 2 * B + 1;
  const int cols = r.x1 - r.x0;
  const std::size_t cs = static_cast<std::size_t>(cols);
  if (s.diff.size() < cs + 2 * B) s.diff.resize(cs + 2 * B);
  if (s.rows.size() < cs * n) s.rows.resize(cs * n);
  if (s.spare.size() < cs) s.spare.resize(cs);
  if (s.column_sum.size() < cs) s.column_sum.resize(cs);
  std::uint16_t* ring[n];
  for (int i = 0; i < n; ++i) ring[i] = s.rows.data() + cs * i;
  std::uint16_t* spare = s.spare.data();
  std::uint16_t* __restrict col = s.column_sum.data();
  std::uint16_t* diff = s.diff.data();

  for (std::size_t k = 0; k < order.size(); ++k) {
    const int dx = r.ox + order[k].x, dy = r.oy + order[k].y;
    auto hrow = [&](int y, std::uint16_t* h) {
      horizontalSad<B>(prev.ptr<std::uint8_t>(y) + r.x0 - B, next.ptr<std::uint8_t>(y + dy) + r.x0 - B + dx,
                       cols, diff, h);
    };
    std::fill(col, col + cols, std::uint16_t{0});
    for (int i = 0; i < n; ++i) {
      hrow(r.y0 - B + i, ring[i]);
      const std::uint16_t* __restrict h = ring[i];
      for (int j = 0; j < cols; ++j) col[j] = static_cast<std::uint16_t>(col[j] + h[j]);
    }
    const std::uint16_t kk = static_cast<std::uint16_t>(k);
    for (int y = r.y0; y < r.y1; ++y) {
      std::uint16_t* __restrict bs = best_sad.ptr<std::uint16_t>(y) + r.x0;
      std::uint16_t* __restrict bi = best_index.ptr<std::uint16_t>(y) + r.x0;
      for (int j = 0; j < cols; ++j) {
        const std::uint16_t v = col[j], b = bs[j];
        const bool lt = v < b;
        bs[j] = lt ? v : b;
        bi[j] = lt ? kk : bi[j];
      }
      if (y + 1 < r.y1) {
        const int slot = (y - r.y0) % n;  // the row y − B leaves the block, y + B + 1 enters
        hrow(y + B + 1, spare);
        const std::uint16_t* __restrict hn = spare;
        const std::uint16_t* __restrict ho = ring[slot];
        for (int j = 0; j < cols; ++j) col[j] = static_cast<std::uint16_t>(col[j] + hn[j] - ho[j]);
        std::swap(ring[slot], spare);
      }
    }
  }
}

}  // namespace

void denseBlockSearch(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& rect,
                      int block_half, const std::vector<cv::Point>& order, cv::Mat& best_sad,
                      cv::Mat& best_index, BlockSearchScratch& scratch) {
  if (rect.x1 <= rect.x0 || rect.y1 <= rect.y0 || order.empty()) return;
  switch (block_half) {
    case 1: denseSearchImpl<1>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 2: denseSearchImpl<2>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 3: denseSearchImpl<3>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 4: denseSearchImpl<4>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 5: denseSearchImpl<5>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 6: denseSearchImpl<6>(prev, next, rect, order, best_sad, best_index, scratch); break;
    case 7: denseSearchImpl<7>(prev, next, rect, order, best_sad, best_index, scratch); break;
    default: break;
  }
}

int blockSad(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int b) {
  int s = 0;
  for (int j = -b; j <= b; ++j) {
    const std::uint8_t* a = prev.ptr<std::uint8_t>(pv + j) + pu;
    const std::uint8_t* c = next.ptr<std::uint8_t>(qv + j) + qu;
    for (int i = -b; i <= b; ++i) s += std::abs(int(a[i]) - int(c[i]));
  }
  return s;
}

int blockSsd(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int b) {
  int s = 0;
  for (int j = -b; j <= b; ++j) {
    const std::uint8_t* a = prev.ptr<std::uint8_t>(pv + j) + pu;
    const std::uint8_t* c = next.ptr<std::uint8_t>(qv + j) + qu;
    for (int i = -b; i <= b; ++i) {
      const int d = int(a[i]) - int(c[i]);
      s += d * d;
    }
  }
  return s;
}

namespace {

template <int B>
void ssdSurfaceImpl(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv,
                    std::int32_t out[9]) {
  constexpr int n = 2 * B + 1;
  int a[n][n];
  for (int j = 0; j < n; ++j) {
    const std::uint8_t* row = prev.ptr<std::uint8_t>(pv - B + j) + pu - B;
    for (int i = 0; i < n; ++i) a[j][i] = row[i];
  }
  std::int32_t acc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  // The 3×3 surface needs the (n + 2)² patch of next around (qu, qv).
  for (int j = 0; j < n + 2; ++j) {
    const std::uint8_t* row = next.ptr<std::uint8_t>(qv - B - 1 + j) + qu - B - 1;
    int c[n + 2];
    for (int i = 0; i < n + 2; ++i) c[i] = row[i];
    for (int sj = 0; sj < 3; ++sj) {
      const int aj = j - sj;  // block row of prev matched against this row of next at shift sj
      if (aj < 0 || aj >= n) continue;
      for (int si = 0; si < 3; ++si) {
        int s = 0;
        for (int i = 0; i < n; ++i) {
          const int d = a[aj][i] - c[i + si];
          s += d * d;
        }
        acc[sj * 3 + si] += s;
      }
    }
  }
  for (int i = 0; i < 9; ++i) out[i] = acc[i];
}

}  // namespace

void blockSsdSurface(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv,
                     int block_half, std::int32_t out[9]) {
  switch (block_half) {
    case 1: ssdSurfaceImpl<1>(prev, next, pu, pv, qu, qv, out); return;
    case 2: ssdSurfaceImpl<2>(prev, next, pu, pv, qu, qv, out); return;
    case 3: ssdSurfaceImpl<3>(prev, next, pu, pv, qu, qv, out); return;
    default:
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          out[(j + 1) * 3 + (i + 1)] = blockSsd(prev, next, pu, pv, qu + i, qv + j, block_half);
        }
      }
  }
}

}  // namespace domo::vision

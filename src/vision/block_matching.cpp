#include "domo/vision/block_matching.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__has_attribute)
#if __has_attribute(target_clones)
// The search kernel is compiled for AVX-512BW, AVX2 and baseline x86-64; the loader picks one.
#define DOMO_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
#endif
#ifndef DOMO_SIMD_CLONES
#define DOMO_SIMD_CLONES
#endif
#define DOMO_ALWAYS_INLINE inline __attribute__((always_inline))

// |a[j] − c[j]| for j in [0, n).
DOMO_ALWAYS_INLINE void absDiff(const std::uint8_t* __restrict a, const std::uint8_t* __restrict c, int n,
                                std::uint16_t* __restrict d) {
  for (int j = 0; j < n; ++j) {
    const int x = a[j], y = c[j];
    d[j] = static_cast<std::uint16_t>(x > y ? x - y : y - x);
  }
}

// For each displacement: the absolute differences of a row, their horizontal block sums (h), and
// running vertical sums of h over the block's rows (col) give the block SAD of a whole row of pixels;
// one fused pass per row keeps the best SAD, replaces the oldest h row and slides col down.
// The kernel runs on zero-padded copies of the rectangle whose rows are a whole number of vectors
// long, so no row ends in a scalar remainder loop; the padding's results are discarded.
template <int B>
DOMO_ALWAYS_INLINE void denseSearchImpl(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& r,
                                        const std::vector<cv::Point>& order, cv::Mat& best_sad, cv::Mat& best_index,
                                        BlockSearchScratch& s) {
  constexpr int n = 2 * B + 1;
  constexpr int kLanes = 64;
  const int cols = r.x1 - r.x0, rows = r.y1 - r.y0;
  const int cp = (cols + kLanes - 1) / kLanes * kLanes;
  int rx = 0, ry = 0;
  for (const cv::Point& d : order) {
    rx = std::max(rx, std::abs(d.x));
    ry = std::max(ry, std::abs(d.y));
  }
  const int wp = cp + 2 * B, hp = rows + 2 * B;          // prev patch
  const int wn = cp + 2 * B + 2 * rx, hn = hp + 2 * ry;  // next patch
  const std::size_t cs = static_cast<std::size_t>(cp);
  auto grow = [](auto& v, std::size_t size) {
    if (v.size() < size) v.resize(size);
  };
  grow(s.prev_patch, std::size_t(wp) * hp);
  grow(s.next_patch, std::size_t(wn) * hn);
  grow(s.best, cs * rows);
  grow(s.index, cs * rows);
  grow(s.diff, cs + 2 * B);
  grow(s.rows, cs * n);
  grow(s.column_sum, cs);
  // Copies of the pixels the search reads, zero beyond the rectangle's reach.
  for (int i = 0; i < hp; ++i) {
    std::uint8_t* dst = s.prev_patch.data() + std::size_t(i) * wp;
    const std::uint8_t* src = prev.ptr<std::uint8_t>(r.y0 - B + i) + r.x0 - B;
    std::copy(src, src + cols + 2 * B, dst);
    std::fill(dst + cols + 2 * B, dst + wp, std::uint8_t{0});
  }
  for (int i = 0; i < hn; ++i) {
    std::uint8_t* dst = s.next_patch.data() + std::size_t(i) * wn;
    const std::uint8_t* src = next.ptr<std::uint8_t>(r.y0 - B + r.oy - ry + i) + r.x0 - B + r.ox - rx;
    std::copy(src, src + cols + 2 * B + 2 * rx, dst);
    std::fill(dst + cols + 2 * B + 2 * rx, dst + wn, std::uint8_t{0});
  }
  for (int y = 0; y < rows; ++y) {
    const std::uint16_t* bs = best_sad.ptr<std::uint16_t>(r.y0 + y) + r.x0;
    const std::uint16_t* bi = best_index.ptr<std::uint16_t>(r.y0 + y) + r.x0;
    std::uint16_t* ts = s.best.data() + std::size_t(y) * cs;
    std::uint16_t* ti = s.index.data() + std::size_t(y) * cs;
    std::copy(bs, bs + cols, ts);
    std::copy(bi, bi + cols, ti);
    std::fill(ts + cols, ts + cp, std::uint16_t{0xFFFF});
    std::fill(ti + cols, ti + cp, std::uint16_t{0});
  }
  std::uint16_t* ring[n];
  for (int i = 0; i < n; ++i) ring[i] = s.rows.data() + cs * i;
  std::uint16_t* __restrict col = s.column_sum.data();
  std::uint16_t* __restrict d = s.diff.data();
  const std::uint8_t* P = s.prev_patch.data();
  const std::uint8_t* N = s.next_patch.data();

  for (std::size_t k = 0; k < order.size(); ++k) {
    const int dx = rx + order[k].x, dy = ry + order[k].y;  // displacement within the next patch
    auto diffRow = [&](int i) {                            // row i of the prev patch against its displaced row of next
      absDiff(P + std::size_t(i) * wp, N + std::size_t(i + dy) * wn + dx, cp + 2 * B, d);
    };
    for (int i = 0; i < n; ++i) {
      diffRow(i);
      std::uint16_t* __restrict h = ring[i];
      for (int j = 0; j < cp; ++j) {
        std::uint16_t v = d[j];
        for (int t = 1; t < n; ++t) v = static_cast<std::uint16_t>(v + d[j + t]);
        h[j] = v;
        col[j] = static_cast<std::uint16_t>((i == 0 ? 0 : col[j]) + v);
      }
    }
    const std::uint16_t kk = static_cast<std::uint16_t>(k);
    for (int y = 0; y < rows; ++y) {
      std::uint16_t* __restrict bs = s.best.data() + std::size_t(y) * cs;
      std::uint16_t* __restrict bi = s.index.data() + std::size_t(y) * cs;
      if (y + 1 < rows) {
        diffRow(y + n);  // the row y + 2B + 1 of the patch enters the block, row y leaves it
        std::uint16_t* __restrict ho = ring[y % n];
        for (int j = 0; j < cp; ++j) {
          const std::uint16_t v = col[j], b = bs[j];
          const bool lt = v < b;
          bs[j] = lt ? v : b;
          bi[j] = lt ? kk : bi[j];
          std::uint16_t hnew = d[j];
          for (int t = 1; t < n; ++t) hnew = static_cast<std::uint16_t>(hnew + d[j + t]);
          col[j] = static_cast<std::uint16_t>(v + hnew - ho[j]);
          ho[j] = hnew;
        }
      } else {
        for (int j = 0; j < cp; ++j) {
          const std::uint16_t v = col[j], b = bs[j];
          const bool lt = v < b;
          bs[j] = lt ? v : b;
          bi[j] = lt ? kk : bi[j];
        }
      }
    }
  }
  for (int y = 0; y < rows; ++y) {
    const std::uint16_t* ts = s.best.data() + std::size_t(y) * cs;
    const std::uint16_t* ti = s.index.data() + std::size_t(y) * cs;
    std::copy(ts, ts + cols, best_sad.ptr<std::uint16_t>(r.y0 + y) + r.x0);
    std::copy(ti, ti + cols, best_index.ptr<std::uint16_t>(r.y0 + y) + r.x0);
  }
}

DOMO_SIMD_CLONES void denseSearchDispatch(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& rect,
                                          int block_half, const std::vector<cv::Point>& order, cv::Mat& best_sad,
                                          cv::Mat& best_index, BlockSearchScratch& scratch) {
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

}  // namespace

void denseBlockSearch(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& rect, int block_half,
                      const std::vector<cv::Point>& order, cv::Mat& best_sad, cv::Mat& best_index,
                      BlockSearchScratch& scratch) {
  if (rect.x1 <= rect.x0 || rect.y1 <= rect.y0 || order.empty()) return;
  denseSearchDispatch(prev, next, rect, block_half, order, best_sad, best_index, scratch);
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

namespace {
#if defined(__SSE2__)
// 8 pixels from p as 16-bit lanes; only the first `valid` are needed. Loaded directly when the 8
// bytes are inside the row (a copy through the stack would stall on store forwarding), else copied.
inline __m128i load8(const std::uint8_t* p, int x, int cols, int valid) {
  const __m128i zero = _mm_setzero_si128();
  if (x + 8 <= cols) return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
  std::uint8_t buf[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::memcpy(buf, p, std::size_t(valid));
  return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(buf)), zero);
}

inline std::int32_t hsum(__m128i v) {
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtsi128_si32(v);
}

// The 5×5 block SSD with 16-bit lanes (5 of 8 used).
int blockSsd5(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv) {
  const __m128i mask = _mm_setr_epi16(-1, -1, -1, -1, -1, 0, 0, 0);
  __m128i acc = _mm_setzero_si128();
  for (int j = 0; j < 5; ++j) {
    const __m128i a = load8(prev.ptr<std::uint8_t>(pv - 2 + j) + pu - 2, pu - 2, prev.cols, 5);
    const __m128i c = load8(next.ptr<std::uint8_t>(qv - 2 + j) + qu - 2, qu - 2, next.cols, 5);
    const __m128i d = _mm_and_si128(_mm_sub_epi16(a, c), mask);
    acc = _mm_add_epi32(acc, _mm_madd_epi16(d, d));
  }
  return hsum(acc);
}
#endif
}  // namespace

int blockSsd(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int b) {
#if defined(__SSE2__)
  if (b == 2) return blockSsd5(prev, next, pu, pv, qu, qv);
#endif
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
void ssdSurfaceImpl(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, std::int32_t out[9]) {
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

#if defined(__SSE2__)
// The 5×5 case with 16-bit lanes: each row of the 7×7 patch of next is shifted by 0, 1, 2 lanes
// against the block row of prev; squared differences are summed in pairs (pmaddwd).
void ssdSurface5(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, std::int32_t out[9]) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i mask = _mm_setr_epi16(-1, -1, -1, -1, -1, 0, 0, 0);
  __m128i a[5];
  for (int j = 0; j < 5; ++j) a[j] = load8(prev.ptr<std::uint8_t>(pv - 2 + j) + pu - 2, pu - 2, prev.cols, 5);
  __m128i acc[9];
  for (__m128i& v : acc) v = zero;
  for (int j = 0; j < 7; ++j) {
    const __m128i c0 = load8(next.ptr<std::uint8_t>(qv - 3 + j) + qu - 3, qu - 3, next.cols, 7);
    const __m128i c[3] = {c0, _mm_srli_si128(c0, 2), _mm_srli_si128(c0, 4)};
    for (int sj = 0; sj < 3; ++sj) {
      const int aj = j - sj;
      if (aj < 0 || aj >= 5) continue;
      for (int si = 0; si < 3; ++si) {
        const __m128i d = _mm_and_si128(_mm_sub_epi16(a[aj], c[si]), mask);
        acc[sj * 3 + si] = _mm_add_epi32(acc[sj * 3 + si], _mm_madd_epi16(d, d));
      }
    }
  }
  for (int i = 0; i < 9; ++i) out[i] = hsum(acc[i]);
}
#endif

}  // namespace

void blockSsdSurface(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half,
                     std::int32_t out[9]) {
  switch (block_half) {
    case 1: ssdSurfaceImpl<1>(prev, next, pu, pv, qu, qv, out); return;
#if defined(__SSE2__)
    case 2: ssdSurface5(prev, next, pu, pv, qu, qv, out); return;
#else
    case 2: ssdSurfaceImpl<2>(prev, next, pu, pv, qu, qv, out); return;
#endif
    case 3: ssdSurfaceImpl<3>(prev, next, pu, pv, qu, qv, out); return;
    default:
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          out[(j + 1) * 3 + (i + 1)] = blockSsd(prev, next, pu, pv, qu + i, qv + j, block_half);
        }
      }
  }
}

void blockSsdSurfaceMoved(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half,
                          int dx, int dy, const std::int32_t in[9], std::int32_t out[9]) {
  std::int32_t e[9];
  for (int j = -1; j <= 1; ++j) {
    for (int i = -1; i <= 1; ++i) {
      const int si = i + dx, sj = j + dy;  // the same block in the old surface
      e[(j + 1) * 3 + i + 1] = std::abs(si) <= 1 && std::abs(sj) <= 1
                                   ? in[(sj + 1) * 3 + si + 1]
                                   : blockSsd(prev, next, pu, pv, qu + si, qv + sj, block_half);
    }
  }
  std::copy(e, e + 9, out);
}

}  // namespace domo::vision

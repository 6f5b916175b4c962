#pragma once
// Block matching (thesis §6.1.1 step 2-3): the translation of a small block of one image into the
// next, found by exhaustive search over a window, and the matching-error surface around the best
// match from which the visual motion model derives the covariance C_i of each edge's translation.
//
// denseBlockSearch() finds the integer displacement for every pixel of a rectangle at once: for
// each displacement of the window it forms the absolute-difference image, box-filters it with
// running sums and keeps the minimum per pixel. That costs O(window² · pixels) additions in
// SIMD-friendly loops, independent of the block size, and allocates nothing once the scratch
// buffers have grown to the rectangle's width.
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace domo::vision {

/// The displacements of a (2·radius+1)² search window ordered by distance from its centre (ties in
/// raster order), so that among equal matching errors the displacement nearest the prediction wins.
std::vector<cv::Point> searchOrder(int radius);

/// A rectangle of prev's pixels [x0, x1) × [y0, y1) whose search windows are centred at
/// p + (ox, oy) in next (the predicted location, §6.1.2).
struct BlockSearchRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixel range in prev
  int ox = 0, oy = 0;                  // window centre offset into next, pixels
};

/// Scratch buffers for denseBlockSearch(); they grow on demand, then are reused.
struct BlockSearchScratch {
  std::vector<std::uint8_t> prev_patch, next_patch;   // padded copies of the pixels searched
  std::vector<std::uint16_t> best, index;             // padded best SAD and its index
  std::vector<std::uint16_t> diff, rows, column_sum;  // per-row sums
};

/// Sum of absolute differences over the (2·block_half+1)² blocks of prev at every pixel p of rect
/// and of next at p + (ox, oy) + order[k], minimised over k. Where the minimum is strictly smaller
/// than best_sad(p), best_sad(p) and best_index(p) = k are replaced (so several rectangles can
/// write into the same maps; initialise best_sad to 0xFFFF).
///
/// @warning The caller guarantees that every block read lies inside both images: for p in rect,
/// p ± block_half inside prev and p + (ox, oy) + order[k] ± block_half inside next for all k.
/// prev and next are CV_8UC1; best_sad and best_index are CV_16UC1 of prev's size.
/// block_half must be at most 7 and order.size() at most 65535.
void denseBlockSearch(const cv::Mat& prev, const cv::Mat& next, const BlockSearchRect& rect, int block_half,
                      const std::vector<cv::Point>& order, cv::Mat& best_sad, cv::Mat& best_index,
                      BlockSearchScratch& scratch);

/// Sum of absolute differences between the (2·block_half+1)² blocks of prev at (pu, pv) and of
/// next at (qu, qv); the reference the dense search is tested against.
int blockSad(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half);

/// Sum of squared differences between the blocks of prev at (pu, pv) and next at (qu, qv).
int blockSsd(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half);

/// The 3×3 matching-error surface: out[(j + 1) * 3 + (i + 1)] = blockSsd(prev at (pu, pv), next at
/// (qu + i, qv + j)) for i, j in {-1, 0, 1}. Same preconditions as blockSsd() for all nine blocks.
void blockSsdSurface(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half,
                     std::int32_t out[9]);

/// The 3×3 surface at (qu + dx, qv + dy) from the one at (qu, qv) (|dx|, |dy| ≤ 1): the entries the
/// two share are copied, the others computed. Same preconditions as blockSsdSurface() at the new
/// location. `in` and `out` may be the same array.
void blockSsdSurfaceMoved(const cv::Mat& prev, const cv::Mat& next, int pu, int pv, int qu, int qv, int block_half,
                          int dx, int dy, const std::int32_t in[9], std::int32_t out[9]);

}  // namespace domo::vision

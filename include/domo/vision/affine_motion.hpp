#pragma once
// The visual motion model of Kemp (2005) as used on Domo (thesis §6.1.1, Eq. 6.1), with the
// kinematic predictions of §6.1.2:
//   1. Canny edges of I1 (prev);
//   2. block matching of every edge pixel (5×5 block over an 11×11 window) into I2 (next), the
//      window centred at the edge's pixel or at its predicted location (A_ego, A_hand);
//   3. the covariance C_i of each translation t_i from the block-matching error surface;
//   4. weighted linear least squares for the 2×3 background motion A, each edge weighted by C_i⁻¹;
//   5. iterated removal of the edges that do not fit the background;
//   5b. (not in the thesis, `refine`) each edge's block matched again at the pixel nearest its
//      position predicted by that fit A1, the better match kept for the fit, and the fit repeated
//      from A1: it reaches background motion beyond the ±5 px window and removes the pull of the
//      window centre on matches along straight edges; weights keep the first match
//      (docs/vision.md);
//   6. each edge weighted by its Mahalanobis distance (pixels) from A, which selects fast-moving
//      foreground edges; the top n above a threshold are the salient points.
//
// Covariance (step 3). The SSD surface E(d) of the best match is fitted with a quadratic over its
// 3×3 neighbourhood (which also gives the sub-pixel translation). With H = ∂²E/∂d² and σ² the
// per-pixel matching noise (E at the minimum over the block's pixels, at least noise_floor²),
// C_i = 2σ² H⁻¹: the covariance of the least-squares block match. Along an edge H is nearly
// singular (the aperture problem), so C_i is long along the edge and short across it.
//
// Lost edges. An edge whose block is not in its window (matching error above max_match_rms) moved
// by more than the window allows, or was occluded: it is not used in the fit, and it is given the
// weight lost_weight (a distance beyond what the window can measure) rather than the distance of a
// meaningless match. This is what lets the tracked person of Fig. 6-2 stand out when the windows
// follow the predicted ego-motion. Edges too untextured to locate are not weighted at all.
//
// Mahalanobis distance in pixels (step 6). The thesis notes the distance is "in units of image
// pixels". We scale C_i so that its smallest eigenvalue is 1 px²: M_i = sqrt(rᵀ (C_i / λ_min)⁻¹ r).
// Across the edge (the direction the match determines) M_i is the pixel distance of the measured
// translation from A's prediction; along the edge (undetermined) it is discounted.
//
// The model owns all its buffers; after the first frame of a given size estimate() does not
// allocate. The result is a reference into the model, valid until the next estimate(); a copy of it
// shares weight_map and edge_map with the model (cv::Mat semantics), so clone() those to keep them.
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/vision/block_matching.hpp"
#include "domo/vision/edges.hpp"
#include "domo/vision/motion_prediction.hpp"

namespace domo::vision {

struct AffineMotionParams {
  // Step 1: Canny edges of prev (§6.1.1; the thesis gives no thresholds, these are OpenCV's usual).
  double canny_low = 50.0;    // hysteresis low threshold, L1 Sobel magnitude
  double canny_high = 150.0;  // hysteresis high threshold, L1 Sobel magnitude
  // Step 2: block matching (§6.1.1).
  int block_size = 5;          // side of the matched block, pixels (odd, 3-15)
  int search_window = 11;      // side of the search window, pixels (odd; 11 → ±5 px)
  int prediction_tile = 16;    // side of the tiles over which a predicted window centre is
                               // constant (pixels); the exact prediction is rounded per tile
  bool refine = true;          // after the first fit A1, match each edge's block again at the
                               // pixel nearest A1 x (its 3×3 SSD surface, re-centred once),
                               // keep the better of the two matches for the fit and fit again;
                               // weights keep the first match (not in the thesis,
                               // docs/vision.md)
  double refine_margin = 1.0;  // the refinement's match replaces the first one unless the
                               // first one's RMS difference is lower by more than this (grey
                               // levels per block pixel): near-ties go to the fit's side
  // Step 3: matching-error covariance.
  double noise_floor = 2.0;       // smallest per-pixel matching noise σ, grey levels
  double max_match_rms = 20.0;    // an edge whose best block differs by more than this RMS
                                  // (grey levels per pixel) is lost: it moved out of the window
                                  // or was occluded
  double max_match_sigma = 1.0;   // an edge whose translation is uncertain by more than this
                                  // across the edge (px, 1σ) is unmatched (no texture)
  double max_anisotropy = 100.0;  // largest ratio of C_i's eigenvalues (along/across the edge)
  // Steps 4-5: weighted least squares and outlier removal.
  int fit_iterations = 6;         // at most this many fits
  double outlier_start_px = 4.0;  // first fit keeps edges within this Mahalanobis distance, px
  double outlier_final_px = 1.0;  // the threshold halves each fit down to this, px
  int min_inliers = 12;           // fewer background edges than this: no estimate
  // Step 6: saliency.
  int top_n = 10;                  // the n most salient edges reported (§6.1.1)
  double salient_threshold = 1.5;  // weights at or below this are ignored (px; M_hand units too)
  double hand_k = 3.0;             // k of M_hand = max(0, k − M) (§6.1.2), px
  double lost_weight = 6.0;        // weight of a lost edge, px: it moves by more than the window
                                   // allows relative to the prediction, so it is at least this far
                                   // from A (0 ignores lost edges; with A_hand they get 0)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Per-edge results, parallel to MotionEstimate::edges.
struct EdgeMotion {
  float du = 0.0f, dv = 0.0f;                         // measured translation t_i prev → next, px (if matched)
  float cov_uu = 0.0f, cov_uv = 0.0f, cov_vv = 0.0f;  // C_i, px²
  float mahalanobis = 0.0f;                           // M_i from A (from A_hand with a hand prediction), px
  bool matched = false;                               // a translation was measured
  bool lost = false;                                  // searched, but the block is not in the window
  bool inlier = false;                                // kept in the final background fit
};

/// One of the top-n salient edges (§6.1.1).
struct SalientPoint {
  Vec2 prev_pixel = Vec2::Zero();  // the edge pixel in prev
  Vec2 pixel = Vec2::Zero();       // where it moved to in next (prev_pixel + t_i; prev_pixel if lost)
  double weight = 0.0;             // its weight (M_i or M_hand), px
};

struct MotionEstimate {
  Status status = Status::no_estimate;  // ok: A and the weights are valid
  const char* message = "";             // why, when status is not ok
  Mat23 A = identityAffine();           // background motion prev → next (Eq. 6.1), pixels
  MotionPrediction::Kind prediction = MotionPrediction::Kind::none;
  int matched = 0;                    // edges with a measured translation
  int lost = 0;                       // edges searched but not found in their window
  int inliers = 0;                    // edges in the final background fit
  int iterations = 0;                 // least-squares fits made (both passes)
  int refined = 0;                    // edges whose match the refinement replaced in the fit
  double residual_px = 0.0;           // RMS Mahalanobis distance (px) of the inliers from A
  std::vector<WeightedEdge> edges;    // every Canny edge of prev with its weight (0 if unmatched)
  std::vector<EdgeMotion> motion;     // parallel to edges
  std::vector<SalientPoint> salient;  // the top-n edges with weight > salient_threshold, best first
  cv::Mat weight_map;                 // CV_32FC1, prev's size: each edge's weight, 0 elsewhere
  cv::Mat edge_map;                   // CV_8UC1: 255 at prev's edges
};

class AffineMotionModel {
 public:
  explicit AffineMotionModel(const AffineMotionParams& params = {});

  const AffineMotionParams& params() const noexcept { return params_; }

  /// Estimates the background motion from prev to next and weights prev's edges (§6.1.1), with an
  /// optional kinematic prediction (§6.1.2). Frames are CV_8UC1 or CV_8UC3 (BGR) of equal size, at
  /// least 16×16. Bad input gives Status::invalid_input with a message; a frame with too few
  /// matched edges gives Status::no_estimate (A is then the identity and every weight 0).
  const MotionEstimate& estimate(const cv::Mat& prev, const cv::Mat& next, const MotionPrediction& prediction = {});

  const MotionEstimate& last() const noexcept { return result_; }

 private:
  const MotionEstimate& fail(Status s, const char* why);
  void prepare(int width, int height);
  const cv::Mat& toGray(const cv::Mat& in, cv::Mat& buffer);
  void searchBlocks(const cv::Mat& prev, const cv::Mat& next, const Mat23& P);
  struct FitRow;
  enum class Match { matched, lost, unmatched };
  Match measureEdge(const cv::Mat& prev, const cv::Mat& next, std::size_t i, int& qu, int& qv, cv::Point centre,
                    int reach, std::int32_t e[9], FitRow& row);
  void measureTranslations(const cv::Mat& prev, const cv::Mat& next);
  bool refine(const cv::Mat& prev, const cv::Mat& next);
  bool fitBackground(bool warm = false);  // warm: start from result_.A at the final threshold
  void weightEdges(const MotionPrediction& prediction);
  void selectSalient();

  AffineMotionParams params_;
  MotionEstimate result_;
  CannyEdgeDetector canny_;
  std::vector<cv::Point> order_;
  BlockSearchScratch scratch_;
  cv::Mat gray_prev_, gray_next_, best_sad_, best_index_;
  std::vector<cv::Point> tile_offset_;  // predicted window offset of each tile
  std::vector<int> tile_edges_;         // edge pixels in each tile (empty tiles are not searched)
  int tiles_x_ = 0, tiles_y_ = 0;
  // Per-edge least-squares data: normalised position, measured position, information matrix.
  struct FitRow {
    int edge;                 // index into MotionEstimate::edges
    double x, y;              // prev pixel, normalised to about [-1, 1]
    double mu, mv;            // measured next pixel, px
    double w_uu, w_uv, w_vv;  // C_i⁻¹, px⁻²
    double n_uu, n_uv, n_vv;  // (C_i / λ_min)⁻¹: the pixel-unit Mahalanobis metric
    bool inlier;              // in the current background fit
  };
  std::vector<FitRow> rows_;  // the matched edges (in edge order, then those the refinement added)
  // Each edge's first match: the block of next it ended on and the SSD surface there (centre
  // INT32_MAX: not searched).
  struct FirstMatch {
    int qu, qv;
    std::int32_t e[9];
    int first_row;  // index into first_rows_ of its first row when the refinement replaced it, or -1
  };
  std::vector<FirstMatch> first_;
  std::vector<FitRow> first_rows_;
  std::vector<int> order_by_weight_;
  int width_ = 0, height_ = 0;
};

}  // namespace domo::vision

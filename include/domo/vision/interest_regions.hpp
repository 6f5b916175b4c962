#pragma once
// InterestRegions (thesis §6.2, Eq. 6.4, Fig. 6-3): Kemp's multi-scale interest point operator for
// circular shape features. Every weighted edge e_i = (x_i, θ_i, w_i) casts, at each scale s, two
// votes of weight w_i at distance r_s on either side of the edge, along its normal, into a 2D
// histogram with bin length l_s:
//     b_s(x, θ) = round( (x ± r_s [cos(θ + π/2), sin(θ + π/2)]ᵀ) / l_s )          (Eq. 6.4)
// Each map m_s is smoothed with a separable, truncated FIR Gaussian, and the strongest bins across
// all scales are the interest regions (u, v, r). With motion weights from the visual motion model
// it selects moving convex shapes; with w_i = 1 it finds circular edges in a single image.
//
// Choices the thesis leaves open (docs/attention.md): the 8 radii are geometrically spaced from 2 to
// 30 px at 160×120 and scale with the image width; θ is quantised into 32 bins before voting;
// l_s = max(1, round(r_s / 4)); each map is divided by the circumference 2π r_s so that a complete
// circle scores about the same at every scale; the ranked bins are local maxima of their map, and
// a bin is dropped when a stronger region at a neighbouring scale describes the same circle. The
// centre and radius of a region are refined by parabolic interpolation between bins and scales.
#include <vector>

#include <opencv2/core/mat.hpp>

#include "domo/core/types.hpp"
#include "domo/vision/edges.hpp"

namespace domo::vision {

struct InterestRegionParams {
  int scales = 8;                          // number of scale spaces s (§6.2)
  double min_radius = 2.0;                 // r_0 at the reference width, px (§6.2)
  double max_radius = 30.0;                // r_{S-1} at the reference width, px (§6.2)
  int reference_width = 160;               // radii scale with image width / reference_width (×2 at 320×240)
  int orientation_bins = 32;               // discretisation of θ over [-π/2, π/2] (§6.2)
  double bin_length_per_radius = 0.25;     // l_s = max(1, round(this · r_s)), px per bin
  double smoothing_sigma = 1.0;            // σ of the FIR Gaussian, bins
  int smoothing_radius = 2;                // taps on each side of the centre (truncation), bins
  int max_regions = 10;                    // the top bins across all scales (§6.2)
  bool normalize_by_circumference = true;  // divide m_s by 2π r_s before ranking across scales
  double min_response = 0.0;               // regions must score above this (normalised units)
  double nms_centre_fraction = 0.5;        // same circle if centres are closer than this · smaller radius
  int nms_scale_steps = 1;                 // ... and were found at most this many scales apart
  CannyParams canny{};                     // edges for detect(image) (w = 1)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// A circular interest region (§6.2).
struct InterestRegion {
  Vec2 centre = Vec2::Zero();  // (u, v), pixels
  double radius = 0.0;         // r, pixels
  double response = 0.0;       // smoothed (normalised) vote mass of its bin
  int scale = 0;               // the scale s it was found at
};

class InterestRegions {
 public:
  explicit InterestRegions(const InterestRegionParams& params = {});

  const InterestRegionParams& params() const noexcept { return params_; }

  /// Regions from weighted edges of an image of the given size (positions in pixels, θ in
  /// [-π/2, π/2), weights ≥ 0; edges with weight 0 or outside the image do not vote). The result
  /// is sorted by response, strongest first, and valid until the next call. An empty or
  /// non-positive size gives no regions.
  const std::vector<InterestRegion>& detect(const std::vector<WeightedEdge>& edges, cv::Size image_size);

  /// Regions on the Canny edges of a single CV_8UC1 image with w_i = 1 (§6.2). Returns no regions
  /// for an empty image or another pixel type.
  const std::vector<InterestRegion>& detect(const cv::Mat& gray);

  const std::vector<InterestRegion>& last() const noexcept { return regions_; }

  /// Geometry of the current image size (after a detect()).
  int scaleCount() const noexcept { return params_.scales; }
  double radius(int s) const noexcept { return radius_[std::size_t(s)]; }
  int binLength(int s) const noexcept { return bin_length_[std::size_t(s)]; }
  /// The smoothed, normalised map m_s of the last call over the image's bins (a CV_32FC1 view;
  /// bin (i, j) is centred at pixel (i, j) · l_s).
  cv::Mat map(int s) const;

 private:
  void prepare(cv::Size size);
  void smooth(int s);
  double sampleMap(int s, double u, double v) const;
  void collectPeaks(int s);
  void pruneCandidates();
  void select();

  struct Candidate {
    float response;
    int scale, bx, by;
  };

  InterestRegionParams params_;
  cv::Size size_{0, 0};
  std::vector<double> radius_;
  std::vector<int> bin_length_;
  // Maps carry `pad_` bins on every side, so votes up to r_s outside the image and the smoothing
  // taps need no bounds checks; peaks are taken over the image's bins only.
  std::vector<std::vector<int>> offset_u_, offset_v_;  // [s][o]: vote offsets r_s·n(θ_o), px
  std::vector<std::vector<int>> bin_u_, bin_v_;        // [s][p + margin_]: round(p / l_s) + pad_[s]
  std::vector<int> pad_, image_bins_u_, image_bins_v_;
  int margin_ = 0;  // pixels outside the image the tables cover
  std::vector<cv::Mat> votes_, smoothed_;
  cv::Mat tmp_, hmax_;
  std::vector<float> kernel_;
  std::vector<Candidate> candidates_;
  std::size_t keep_ = 0;    // peaks kept while scanning (0: all)
  float threshold_ = 0.0f;  // a peak must exceed this to be kept
  std::vector<InterestRegion> regions_;
  CannyEdgeDetector canny_;
  std::vector<WeightedEdge> unit_edges_;
};

}  // namespace domo::vision

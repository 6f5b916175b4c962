#include "domo/vision/affine_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace domo::vision {

namespace {
// Fills a matrix row by row (cv::Mat::setTo allocates on every call).
template <typename T>
void fill(cv::Mat& m, T value) {
  for (int y = 0; y < m.rows; ++y) {
    T* p = m.ptr<T>(y);
    std::fill(p, p + std::size_t(m.cols) * std::size_t(m.channels()), value);
  }
}
}  // namespace

void AffineMotionParams::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("AffineMotionParams: " + what); };
  if (!(canny_low >= 0.0) || !(canny_high >= canny_low)) bad("need 0 <= canny_low <= canny_high");
  if (block_size < 3 || block_size > 15 || block_size % 2 == 0) bad("block_size must be odd, 3 to 15");
  if (search_window < 1 || search_window % 2 == 0 || search_window > 255) {
    bad("search_window must be odd, 1 to 255");
  }
  if (prediction_tile < 4) bad("prediction_tile must be >= 4");
  if (!(refine_margin >= 0.0) || !(refine_margin <= 255.0)) bad("refine_margin must be 0 to 255");
  if (!(noise_floor > 0.0)) bad("noise_floor must be > 0");
  if (!(max_match_rms > 0.0)) bad("max_match_rms must be > 0");
  if (!(max_match_sigma > 0.0)) bad("max_match_sigma must be > 0");
  if (!(max_anisotropy >= 1.0)) bad("max_anisotropy must be >= 1");
  if (fit_iterations < 1) bad("fit_iterations must be >= 1");
  if (!(outlier_final_px > 0.0) || !(outlier_start_px >= outlier_final_px)) {
    bad("need 0 < outlier_final_px <= outlier_start_px");
  }
  if (min_inliers < 3) bad("min_inliers must be >= 3");
  if (top_n < 0) bad("top_n must be >= 0");
  if (!(salient_threshold >= 0.0)) bad("salient_threshold must be >= 0");
  if (!(hand_k > 0.0)) bad("hand_k must be > 0");
  if (!(lost_weight >= 0.0)) bad("lost_weight must be >= 0");
}

AffineMotionModel::AffineMotionModel(const AffineMotionParams& params)
    : params_(params), canny_(CannyParams{params.canny_low, params.canny_high}) {
  params_.validate();
  order_ = searchOrder(params_.search_window / 2);
  result_.salient.reserve(static_cast<std::size_t>(params_.top_n));
}

const MotionEstimate& AffineMotionModel::fail(Status s, const char* why) {
  result_.status = s;
  result_.message = why;
  result_.A = identityAffine();
  result_.matched = result_.lost = result_.inliers = result_.iterations = result_.refined = 0;
  result_.residual_px = 0.0;
  if (s == Status::invalid_input) {
    // Nothing of this call's frames is known: no edges either (clear() keeps the capacity).
    result_.edges.clear();
    result_.motion.clear();
    result_.edge_map = cv::Mat();
  }
  for (WeightedEdge& e : result_.edges) e.weight = 0.0f;
  for (EdgeMotion& m : result_.motion) m = EdgeMotion{};
  result_.salient.clear();
  if (!result_.weight_map.empty()) fill(result_.weight_map, 0.0f);
  return result_;
}

void AffineMotionModel::prepare(int width, int height) {
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  best_sad_.create(height, width, CV_16UC1);
  best_index_.create(height, width, CV_16UC1);
  if (params_.refine) {
    first_.reserve(n);
    first_rows_.reserve(n);
  }
  result_.weight_map.create(height, width, CV_32FC1);
  result_.edges.reserve(n);
  result_.motion.reserve(n);
  rows_.reserve(n);
  order_by_weight_.reserve(n);
  const int T = params_.prediction_tile;
  tiles_x_ = (width + T - 1) / T;
  tiles_y_ = (height + T - 1) / T;
  tile_offset_.assign(static_cast<std::size_t>(tiles_x_) * tiles_y_, cv::Point(0, 0));
  tile_edges_.assign(tile_offset_.size(), 0);
}

const cv::Mat& AffineMotionModel::toGray(const cv::Mat& in, cv::Mat& buffer) {
  if (in.type() == CV_8UC1) return in;
  buffer.create(in.rows, in.cols, CV_8UC1);
  for (int y = 0; y < in.rows; ++y) {
    const std::uint8_t* p = in.ptr<std::uint8_t>(y);
    std::uint8_t* q = buffer.ptr<std::uint8_t>(y);
    for (int x = 0; x < in.cols; ++x, p += 3) {
      // ITU-R BT.601 luma from BGR in 8-bit fixed point, as cv::COLOR_BGR2GRAY.
      q[x] = static_cast<std::uint8_t>((29 * p[0] + 150 * p[1] + 77 * p[2] + 128) >> 8);
    }
  }
  return buffer;
}

const MotionEstimate& AffineMotionModel::estimate(const cv::Mat& prev, const cv::Mat& next,
                                                  const MotionPrediction& prediction) {
  result_.prediction = prediction.kind;
  if (prev.empty()) return fail(Status::invalid_input, "prev frame is empty");
  if (next.empty()) return fail(Status::invalid_input, "next frame is empty");
  if (prev.size() != next.size()) return fail(Status::invalid_input, "prev and next differ in size");
  if (prev.type() != next.type()) return fail(Status::invalid_input, "prev and next differ in pixel type");
  if (prev.type() != CV_8UC1 && prev.type() != CV_8UC3) {
    return fail(Status::invalid_input, "frames must be CV_8UC1 (grey) or CV_8UC3 (BGR)");
  }
  if (prev.cols < 16 || prev.rows < 16) return fail(Status::invalid_input, "frames must be at least 16x16");
  if (!prediction.A.allFinite()) return fail(Status::invalid_input, "prediction is not finite");

  if (prev.cols != width_ || prev.rows != height_) prepare(prev.cols, prev.rows);
  const cv::Mat& g1 = toGray(prev, gray_prev_);
  const cv::Mat& g2 = toGray(next, gray_next_);

  // Step 1 (§6.1.1): Canny edges of I1.
  canny_.detect(g1);
  result_.edge_map = canny_.edgeMap();
  const std::vector<EdgePixel>& ep = canny_.edges();
  result_.edges.resize(ep.size());
  result_.motion.resize(ep.size());
  for (std::size_t i = 0; i < ep.size(); ++i) {
    result_.edges[i] = WeightedEdge{float(ep[i].u), float(ep[i].v), edgeOrientation(ep[i].gx, ep[i].gy), 0.0f};
    result_.motion[i] = EdgeMotion{};
  }
  fill(result_.weight_map, 0.0f);
  result_.salient.clear();
  result_.status = Status::no_estimate;
  result_.message = "";
  result_.A = identityAffine();
  result_.matched = result_.lost = result_.inliers = result_.iterations = result_.refined = 0;
  result_.residual_px = 0.0;
  if (ep.empty()) return fail(Status::no_estimate, "no edges in prev");

  // Steps 2-3: block matching with the windows centred by the prediction (§6.1.2).
  const Mat23 P = prediction.kind == MotionPrediction::Kind::none ? identityAffine() : prediction.A;
  searchBlocks(g1, g2, P);
  measureTranslations(g1, g2);
  if (result_.matched < params_.min_inliers) return fail(Status::no_estimate, "too few matched edges");

  // Steps 4-5: weighted least squares with iterated outlier removal.
  bool fitted = fitBackground();
  // Refinement (a departure from the thesis, docs/vision.md): every edge matched again around the
  // first fit's prediction, the better match kept for the fit, and the fit repeated from it.
  if (fitted && params_.refine && refine(g1, g2)) {
    const int fits = result_.iterations;
    fitted = fitBackground(true);
    result_.iterations += fits;
  }
  if (!fitted && prediction.kind != MotionPrediction::Kind::hand) {
    return fail(result_.status, result_.message);
  }
  if (!fitted) {
    // With A_hand the windows follow the hand, so the background may legitimately be unmatched;
    // the hand weights do not depend on the background fit.
    result_.A = identityAffine();
    result_.inliers = 0;
    result_.message = "background not fitted; hand weights only";
  }
  // Step 6: Mahalanobis weights and the salient points.
  weightEdges(prediction);
  selectSalient();
  result_.status = Status::ok;
  return result_;
}

void AffineMotionModel::searchBlocks(const cv::Mat& prev, const cv::Mat& next, const Mat23& P) {
  fill(best_sad_, std::uint16_t{0xFFFF});
  const int T = params_.prediction_tile;
  const int b = params_.block_size / 2;
  const int R = params_.search_window / 2;
  const int mn = R + b + 2;  // next-image margin: window, block, re-centring and the 3×3 surface
  const int w = width_, h = height_;
  // Predicted window offset at each tile centre, and which tiles hold edges.
  std::fill(tile_offset_.begin(), tile_offset_.end(), cv::Point(0, 0));
  const bool translation_only = std::abs(P(0, 0) - 1.0) < 1e-12 && std::abs(P(1, 1) - 1.0) < 1e-12 &&
                                std::abs(P(0, 1)) < 1e-12 && std::abs(P(1, 0)) < 1e-12;
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const Vec2 c(std::min(tx * T + 0.5 * T, w - 1.0), std::min(ty * T + 0.5 * T, h - 1.0));
      const Vec2 d = translation_only ? Vec2(P.col(2)) : Vec2(applyAffine(P, c) - c);
      const double lim = 4.0 * (w + h);  // keeps absurd predictions from overflowing an int
      tile_offset_[ty * tiles_x_ + tx] =
          cv::Point(int(std::lround(std::clamp(d.x(), -lim, lim))), int(std::lround(std::clamp(d.y(), -lim, lim))));
    }
  }
  // Tiles without edges are skipped.
  std::vector<int>& count = tile_edges_;
  std::fill(count.begin(), count.end(), 0);
  for (const EdgePixel& e : canny_.edges()) ++count[(e.v / T) * tiles_x_ + e.u / T];

  auto search = [&](int x0, int x1, int y0, int y1, cv::Point o) {
    BlockSearchRect r;
    r.ox = o.x;
    r.oy = o.y;
    r.x0 = std::max({x0, b, mn - o.x});
    r.x1 = std::min({x1, w - b, w - mn - o.x});
    r.y0 = std::max({y0, b, mn - o.y});
    r.y1 = std::min({y1, h - b, h - mn - o.y});
    if (r.x1 > r.x0 && r.y1 > r.y0) denseBlockSearch(prev, next, r, b, order_, best_sad_, best_index_, scratch_);
  };
  const bool uniform =
      std::all_of(tile_offset_.begin(), tile_offset_.end(), [&](const cv::Point& o) { return o == tile_offset_[0]; });
  if (uniform) {
    // One rectangle around the tiles with edges: the running sums restart only once.
    int tx0 = tiles_x_, tx1 = -1, ty0 = tiles_y_, ty1 = -1;
    for (int ty = 0; ty < tiles_y_; ++ty) {
      for (int tx = 0; tx < tiles_x_; ++tx) {
        if (count[std::size_t(ty * tiles_x_ + tx)] == 0) continue;
        tx0 = std::min(tx0, tx);
        tx1 = std::max(tx1, tx);
        ty0 = std::min(ty0, ty);
        ty1 = std::max(ty1, ty);
      }
    }
    if (tx1 >= 0) search(tx0 * T, (tx1 + 1) * T, ty0 * T, (ty1 + 1) * T, tile_offset_[0]);
    return;
  }
  // Otherwise runs of tiles with the same offset, band by band.
  for (int ty = 0; ty < tiles_y_; ++ty) {
    int tx = 0;
    while (tx < tiles_x_) {
      const int i0 = ty * tiles_x_ + tx;
      if (count[std::size_t(i0)] == 0) {
        ++tx;
        continue;
      }
      int tx1 = tx + 1;  // extend the run while the offset is the same and tiles hold edges
      while (tx1 < tiles_x_ && count[std::size_t(ty * tiles_x_ + tx1)] > 0 &&
             tile_offset_[std::size_t(ty * tiles_x_ + tx1)] == tile_offset_[std::size_t(i0)]) {
        ++tx1;
      }
      search(tx * T, tx1 * T, ty * T, (ty + 1) * T, tile_offset_[std::size_t(i0)]);
      tx = tx1;
    }
  }
}

namespace {

// The quadratic through a 3×3 matching-error surface E (gradient and Hessian by finite differences),
// with the Hessian's smaller eigenvalue raised to λmax / max_anisotropy.
struct SurfaceFit {
  bool ok = false;                         // λmax > 0: a minimum to locate
  double lmax = 0.0, lmin = 0.0;           // eigenvalues of H
  double Huu = 0.0, Huv = 0.0, Hvv = 0.0;  // H with the raised λmin
  double iuu = 0.0, iuv = 0.0, ivv = 0.0;  // its inverse
  double du = 0.0, dv = 0.0;               // the quadratic's minimum relative to the centre (clamped to ±1 px)
  double Emin = 0.0;                       // E there
};

template <typename T>
SurfaceFit fitSurface(const T* e, double max_anisotropy) {
  SurfaceFit f;
  const double E0 = e[4];
  const double gx = 0.5 * (double(e[5]) - e[3]), gy = 0.5 * (double(e[7]) - e[1]);
  const double hxx = double(e[5]) + e[3] - 2.0 * E0, hyy = double(e[7]) + e[1] - 2.0 * E0;
  const double hxy = 0.25 * (double(e[8]) - e[6] - e[2] + e[0]);
  const double m = 0.5 * (hxx + hyy);
  const double q = std::sqrt(0.25 * (hxx - hyy) * (hxx - hyy) + hxy * hxy);
  f.lmax = m + q;
  if (!(f.lmax > 0.0)) return f;  // flat or a maximum: nothing to match
  f.lmin = std::max(m - q, f.lmax / max_anisotropy);
  double ex, ey;  // unit eigenvector of λ_max
  if (std::abs(hxy) > 1e-12 * f.lmax) {
    ex = f.lmax - hyy;
    ey = hxy;
    const double inn = 1.0 / std::sqrt(ex * ex + ey * ey);
    ex *= inn;
    ey *= inn;
  } else if (hxx >= hyy) {
    ex = 1.0, ey = 0.0;
  } else {
    ex = 0.0, ey = 1.0;
  }
  // H_c = λmax e eᵀ + λmin e⊥ e⊥ᵀ, and its inverse.
  f.Huu = f.lmax * ex * ex + f.lmin * ey * ey;
  f.Hvv = f.lmax * ey * ey + f.lmin * ex * ex;
  f.Huv = (f.lmax - f.lmin) * ex * ey;
  const double imax = 1.0 / f.lmax, imin = 1.0 / f.lmin;
  f.iuu = ex * ex * imax + ey * ey * imin;
  f.ivv = ey * ey * imax + ex * ex * imin;
  f.iuv = (imax - imin) * ex * ey;
  // The step to the minimum, −H⁻¹g, clamped to a pixel along each eigenvector (clamping u and v
  // separately would turn a long step along an edge into an error across it).
  const double a = std::clamp(-(ex * gx + ey * gy) * imax, -1.0, 1.0);
  const double c = std::clamp(-(ex * gy - ey * gx) * imin, -1.0, 1.0);
  f.du = a * ex - c * ey;
  f.dv = a * ey + c * ex;
  f.Emin = std::max(0.0, E0 + 0.5 * (gx * f.du + gy * f.dv));
  f.ok = true;
  return f;
}

}  // namespace

// The translation of edge i's block from the SSD surface e at (qu, qv) in next, re-centred once on
// its minimum if that stays within `reach` of `centre` (qu, qv and e are then the re-centred ones).
AffineMotionModel::Match AffineMotionModel::measureEdge(const cv::Mat& prev, const cv::Mat& next, std::size_t i,
                                                        int& qu, int& qv, cv::Point centre, int reach,
                                                        std::int32_t e[9], FitRow& row) {
  const int b = params_.block_size / 2;
  const double npix = double(params_.block_size) * params_.block_size;
  const double floor2 = params_.noise_floor * params_.noise_floor;
  const double rms2 = params_.max_match_rms * params_.max_match_rms;
  const double sig2 = params_.max_match_sigma * params_.max_match_sigma;
  const double cx = 0.5 * (width_ - 1), cy = 0.5 * (height_ - 1);
  const double is = 2.0 / std::max(width_, height_);  // 1 / (half the larger side)
  const EdgePixel& ep = canny_.edges()[i];
  const int u = ep.u, v = ep.v;
  EdgeMotion& em = result_.motion[i];
  em = EdgeMotion{};
  const int arg = int(std::min_element(e, e + 9) - e);
  if (arg != 4) {  // SAD and SSD minima differ: re-centre once, staying within one pixel of the window
    const int mu = qu + arg % 3 - 1, mv = qv + arg / 3 - 1;
    if (std::abs(mu - centre.x) <= reach && std::abs(mv - centre.y) <= reach) {
      blockSsdSurfaceMoved(prev, next, u, v, qu, qv, b, mu - qu, mv - qv, e, e);
      qu = mu;
      qv = mv;
    }
  }
  // Quadratic fit of the 3×3 SSD surface: the sub-pixel translation and the Hessian H.
  const SurfaceFit f = fitSurface(e, params_.max_anisotropy);
  if (!f.ok) return Match::unmatched;
  const double mu = qu + f.du, mv = qv + f.dv;
  if (f.Emin / npix > rms2) {  // the block is not in the window (occluded, too fast)
    em.lost = true;
    return Match::lost;
  }
  const double sigma2 = std::max(f.Emin / npix, floor2);
  if (2.0 * sigma2 / f.lmax > sig2) return Match::unmatched;  // too little texture to locate the block
  em.matched = true;
  em.du = float(mu - u);
  em.dv = float(mv - v);
  const double k = 2.0 * sigma2;  // Step 3: C_i = 2σ² H⁻¹
  em.cov_uu = float(k * f.iuu);
  em.cov_uv = float(k * f.iuv);
  em.cov_vv = float(k * f.ivv);
  row.edge = int(i);
  row.x = (u - cx) * is;
  row.y = (v - cy) * is;
  row.mu = mu;
  row.mv = mv;
  const double ik = 1.0 / k, il = 1.0 / f.lmax;
  row.w_uu = f.Huu * ik;
  row.w_uv = f.Huv * ik;
  row.w_vv = f.Hvv * ik;
  row.n_uu = f.Huu * il;
  row.n_uv = f.Huv * il;
  row.n_vv = f.Hvv * il;
  row.inlier = false;
  return Match::matched;
}

void AffineMotionModel::measureTranslations(const cv::Mat& prev, const cv::Mat& next) {
  const int T = params_.prediction_tile;
  const int b = params_.block_size / 2;
  const int R = params_.search_window / 2;
  const bool keep_first = params_.refine;
  rows_.clear();
  first_.clear();
  int matched = 0, lost = 0;
  const std::vector<EdgePixel>& ep = canny_.edges();
  for (std::size_t i = 0; i < ep.size(); ++i) {
    const int u = ep[i].u, v = ep[i].v;
    if (best_sad_.at<std::uint16_t>(v, u) == 0xFFFF) {  // window outside next
      if (keep_first) first_.push_back(FirstMatch{0, 0, {0, 0, 0, 0, INT32_MAX, 0, 0, 0, 0}, -1});
      continue;
    }
    const cv::Point o = tile_offset_[std::size_t((v / T) * tiles_x_ + u / T)];
    const cv::Point d = order_[best_index_.at<std::uint16_t>(v, u)];
    int qu = u + o.x + d.x, qv = v + o.y + d.y;
    std::int32_t e[9];
    blockSsdSurface(prev, next, u, v, qu, qv, b, e);
    FitRow row;
    const Match r = measureEdge(prev, next, i, qu, qv, cv::Point(u + o.x, v + o.y), R + 1, e, row);
    if (keep_first) {  // where measureEdge ended, and the surface there
      FirstMatch fm{qu, qv, {}, -1};
      std::copy(e, e + 9, fm.e);
      first_.push_back(fm);
    }
    if (r == Match::matched) {
      rows_.push_back(row);
      ++matched;
    }
    lost += r == Match::lost;
  }
  result_.matched = matched;
  result_.lost = lost;
}

bool AffineMotionModel::refine(const cv::Mat& prev, const cv::Mat& next) {
  const int b = params_.block_size / 2;
  const int m = b + 2;  // the block nearest the prediction, its surface and one re-centring in next
  const double npix = double(params_.block_size) * params_.block_size;
  const Mat23& A = result_.A;
  const double lim = 4.0 * (width_ + height_);
  // rows_ is in edge order; a replaced match is updated in place, a new one appended.
  const std::size_t n0 = rows_.size();
  first_rows_.clear();
  std::size_t r = 0;
  int refined = 0, lost = 0;
  const std::vector<EdgePixel>& ep = canny_.edges();
  for (std::size_t i = 0; i < ep.size(); ++i) {
    const bool had_row = r < n0 && rows_[r].edge == int(i);
    const std::size_t row_index = r;
    r += had_row;
    const int u = ep[i].u, v = ep[i].v;
    FirstMatch& f = first_[i];
    const Vec2 pred = applyAffine(A, Vec2(u, v));
    const int pu = int(std::lround(std::clamp(pred.x(), -lim, lim)));
    const int pv = int(std::lround(std::clamp(pred.y(), -lim, lim)));
    // Nothing to do where the first match ended at that pixel, or where the block would leave an
    // image. (A first match whose sub-pixel translation merely rounds to it is measured again: its
    // quadratic was extrapolated more than half a pixel from the surface's centre.)
    const bool searched = f.e[4] != INT32_MAX;
    if ((searched && pu == f.qu && pv == f.qv) || u < b || v < b || u >= width_ - b || v >= height_ - b || pu < m ||
        pv < m || pu >= width_ - m || pv >= height_ - m) {
      lost += result_.motion[i].lost;
      continue;
    }
    // The best block around it against the first match: the first match stands if clearly better.
    const int du = pu - f.qu, dv = pv - f.qv;
    std::int32_t e[9];
    if (searched && std::abs(du) <= 1 && std::abs(dv) <= 1) {
      blockSsdSurfaceMoved(prev, next, u, v, f.qu, f.qv, b, du, dv, f.e, e);
    } else {
      blockSsdSurface(prev, next, u, v, pu, pv, b, e);
    }
    if (searched) {
      const double rms = std::sqrt(f.e[4] / npix) + params_.refine_margin;
      if (*std::min_element(e, e + 9) > rms * rms * npix) {
        lost += result_.motion[i].lost;
        continue;
      }
    }
    // Only a match replaces the first one in the fit (a block near the prediction that is lost or
    // too flat says nothing about an edge that moved elsewhere or was not searched). An edge the
    // first pass searched keeps its first result for its weight and EdgeMotion: near A1 a block of
    // a weakly textured foreground object can match about as well as where it went.
    const EdgeMotion first = result_.motion[i];
    FitRow row;
    int qu = pu, qv = pv;
    const bool ok = measureEdge(prev, next, i, qu, qv, cv::Point(pu, pv), 1, e, row) == Match::matched;
    if (!ok || searched) result_.motion[i] = first;
    if (!ok) {
      lost += first.lost;
      continue;
    }
    lost += result_.motion[i].lost;
    if (had_row) {
      f.first_row = int(first_rows_.size());
      first_rows_.push_back(rows_[row_index]);
      rows_[row_index] = row;
    } else {
      rows_.push_back(row);  // within the capacity reserved for every edge
    }
    ++refined;
  }
  int matched = 0;
  for (const EdgeMotion& em : result_.motion) matched += em.matched;
  result_.matched = matched;
  result_.lost = lost;
  result_.refined = refined;
  return refined > 0;
}

namespace {

inline double mahalanobisPx(double ru, double rv, double nuu, double nuv, double nvv) {
  return std::sqrt(std::max(0.0, nuu * ru * ru + 2.0 * nuv * ru * rv + nvv * rv * rv));
}

}  // namespace

bool AffineMotionModel::fitBackground(bool warm) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6d = Eigen::Matrix<double, 6, 1>;
  const double cx = 0.5 * (width_ - 1), cy = 0.5 * (height_ - 1);
  const double s = 0.5 * std::max(width_, height_);
  // rows_ holds the matched edges with their inlier flags; EdgeMotion::inlier is set on return.
  auto sync = [&] {
    for (const FitRow& f : rows_) result_.motion[std::size_t(f.edge)].inlier = f.inlier;
  };
  auto sqDistance = [](const FitRow& f, const Eigen::Matrix<double, 2, 3>& M) {  // Mahalanobis², px²
    const double ru = f.mu - (M(0, 0) * f.x + M(0, 1) * f.y + M(0, 2));
    const double rv = f.mv - (M(1, 0) * f.x + M(1, 1) * f.y + M(1, 2));
    return f.n_uu * ru * ru + 2.0 * f.n_uv * ru * rv + f.n_vv * rv * rv;
  };
  double thr = params_.outlier_start_px;
  Eigen::Matrix<double, 2, 3> Ahat = Eigen::Matrix<double, 2, 3>::Zero();
  if (warm) {
    // From the current A: the edges within the final threshold of it are the first inliers.
    thr = params_.outlier_final_px;
    Ahat.leftCols<2>() = result_.A.leftCols<2>() * s;
    Ahat.col(2) = result_.A.col(2) + result_.A.leftCols<2>() * Vec2(cx, cy);
    for (FitRow& f : rows_) f.inlier = sqDistance(f, Ahat) <= thr * thr;
  } else {
    for (FitRow& f : rows_) f.inlier = true;
  }
  int inliers = 0;
  for (const FitRow& f : rows_) inliers += f.inlier;
  bool changed = true;
  int fits = 0;
  for (int it = 0; it <= params_.fit_iterations && changed; ++it) {
    if (inliers < params_.min_inliers) {
      sync();
      result_.status = Status::no_estimate;
      result_.message = "too few edges fit the background";
      return false;
    }
    // Eq. 6.1 (§6.1.1): the 2×3 affine background motion A, fitted here.
    // Step 4 (§6.1.1): normal equations of Σ rᵢᵀ Cᵢ⁻¹ rᵢ, r = y − Â [x̂, ŷ, 1]ᵀ.
    double Suu[6] = {0}, Suv[6] = {0}, Svv[6] = {0};  // Σ w · (p pᵀ) upper triangle, p = (x, y, 1)
    double bu[3] = {0}, bv[3] = {0};
    for (const FitRow& f : rows_) {
      if (!f.inlier) continue;
      const double p[3] = {f.x, f.y, 1.0};
      const double pp[6] = {f.x * f.x, f.x * f.y, f.x, f.y * f.y, f.y, 1.0};
      for (int k = 0; k < 6; ++k) {
        Suu[k] += f.w_uu * pp[k];
        Suv[k] += f.w_uv * pp[k];
        Svv[k] += f.w_vv * pp[k];
      }
      const double tu = f.w_uu * f.mu + f.w_uv * f.mv;
      const double tv = f.w_uv * f.mu + f.w_vv * f.mv;
      for (int k = 0; k < 3; ++k) {
        bu[k] += tu * p[k];
        bv[k] += tv * p[k];
      }
    }
    auto sym = [](const double* S, int a, int b) {
      static constexpr int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
      return S[idx[a][b]];
    };
    Mat6 N;
    Vec6d rhs;
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        N(a, c) = sym(Suu, a, c);
        N(a, 3 + c) = sym(Suv, a, c);
        N(3 + a, c) = sym(Suv, a, c);
        N(3 + a, 3 + c) = sym(Svv, a, c);
      }
      rhs(a) = bu[a];
      rhs(3 + a) = bv[a];
    }
    const Eigen::SelfAdjointEigenSolver<Mat6> eig(N, Eigen::EigenvaluesOnly);
    const double emax = eig.eigenvalues()(5), emin = eig.eigenvalues()(0);
    if (!(emax > 0.0) || !(emin > 1e-10 * emax)) {
      sync();
      result_.status = Status::indeterminate;
      result_.message = "edges do not determine the affine motion (degenerate layout)";
      return false;
    }
    const Vec6d a = N.ldlt().solve(rhs);
    if (!a.allFinite()) {
      sync();
      result_.status = Status::indeterminate;
      result_.message = "affine least squares did not converge";
      return false;
    }
    Ahat << a(0), a(1), a(2), a(3), a(4), a(5);
    ++fits;
    if (it == params_.fit_iterations) break;  // the last fit is on the final inlier set
    // Step 5: keep the edges within thr of the fit.
    changed = false;
    inliers = 0;
    const double thr2 = thr * thr;
    for (FitRow& f : rows_) {
      const bool in = sqDistance(f, Ahat) <= thr2;
      changed |= in != f.inlier;
      f.inlier = in;
      inliers += in;
    }
    if (thr > params_.outlier_final_px) {
      changed = true;  // keep tightening
      thr = std::max(params_.outlier_final_px, 0.5 * thr);
    }
  }
  result_.iterations = fits;
  // Back to pixel coordinates: y = Â_lin (x − c)/s + Â_t.
  Mat23 A;
  A.leftCols<2>() = Ahat.leftCols<2>() / s;
  A.col(2) = Ahat.col(2) - A.leftCols<2>() * Vec2(cx, cy);
  result_.A = A;
  double ss = 0.0;
  inliers = 0;
  for (const FitRow& f : rows_) {
    if (!f.inlier) continue;
    ss += std::max(0.0, sqDistance(f, Ahat));
    ++inliers;
  }
  sync();
  result_.inliers = inliers;
  if (inliers < params_.min_inliers) {
    result_.status = Status::no_estimate;
    result_.message = "too few edges fit the background";
    return false;
  }
  result_.residual_px = std::sqrt(ss / inliers);
  return true;
}

void AffineMotionModel::weightEdges(const MotionPrediction& prediction) {
  const bool hand = prediction.kind == MotionPrediction::Kind::hand;
  const Mat23& A = hand ? prediction.A : result_.A;
  for (std::size_t i = 0; i < result_.motion.size(); ++i) {
    const EdgeMotion& em = result_.motion[i];
    WeightedEdge& e = result_.edges[i];
    if (em.matched) continue;
    // A lost edge is farther from any prediction than the window can measure.
    e.weight = em.lost && !hand ? float(params_.lost_weight) : 0.0f;
    if (e.weight > 0.0f) result_.weight_map.at<float>(int(e.v), int(e.u)) = e.weight;
  }
  for (const FitRow& fit : rows_) {  // the matched edges, each with its first match if it had one
    EdgeMotion& em = result_.motion[std::size_t(fit.edge)];
    if (!em.matched) continue;  // lost in the first pass: weighted above
    const int saved = params_.refine ? first_[std::size_t(fit.edge)].first_row : -1;
    const FitRow& f = saved >= 0 ? first_rows_[std::size_t(saved)] : fit;
    WeightedEdge& e = result_.edges[std::size_t(fit.edge)];
    const Vec2 pred = applyAffine(A, Vec2(e.u, e.v));
    const double M = mahalanobisPx(f.mu - pred.x(), f.mv - pred.y(), f.n_uu, f.n_uv, f.n_vv);
    em.mahalanobis = float(M);
    // Step 6 (§6.1.1); with A_hand the weight is inverted, M_hand = max(0, k − M) (§6.1.2).
    const double wgt = hand ? std::max(0.0, params_.hand_k - M) : M;
    e.weight = float(wgt);
    result_.weight_map.at<float>(int(e.v), int(e.u)) = e.weight;
  }
}

void AffineMotionModel::selectSalient() {
  std::vector<int>& idx = order_by_weight_;
  idx.clear();
  const float thr = float(params_.salient_threshold);
  for (std::size_t i = 0; i < result_.edges.size(); ++i) {
    if (result_.edges[i].weight > thr) idx.push_back(int(i));
  }
  const std::size_t n = std::min<std::size_t>(idx.size(), std::size_t(params_.top_n));
  auto heavier = [&](int a, int b) {
    const float wa = result_.edges[a].weight, wb = result_.edges[b].weight;
    return wa > wb || (wa == wb && a < b);
  };
  std::partial_sort(idx.begin(), idx.begin() + std::ptrdiff_t(n), idx.end(), heavier);
  result_.salient.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const WeightedEdge& e = result_.edges[idx[k]];
    const EdgeMotion& m = result_.motion[idx[k]];
    SalientPoint p;
    p.prev_pixel = Vec2(e.u, e.v);
    p.pixel = Vec2(e.u + m.du, e.v + m.dv);
    p.weight = e.weight;
    result_.salient.push_back(p);
  }
}

}  // namespace domo::vision

#include "domo/vision/interest_regions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

void InterestRegionParams::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("InterestRegionParams: " + what); };
  if (scales < 1 || scales > 32) bad("scales must be 1 to 32");
  if (!(min_radius > 0.0) || !(max_radius >= min_radius)) bad("need 0 < min_radius <= max_radius");
  if (scales == 1 && max_radius != min_radius) bad("one scale needs min_radius == max_radius");
  if (reference_width <= 0) bad("reference_width must be > 0");
  if (orientation_bins < 4) bad("orientation_bins must be >= 4");
  if (!(bin_length_per_radius > 0.0)) bad("bin_length_per_radius must be > 0");
  if (!(smoothing_sigma > 0.0)) bad("smoothing_sigma must be > 0");
  if (smoothing_radius < 0 || smoothing_radius > 16) bad("smoothing_radius must be 0 to 16");
  if (max_regions < 0) bad("max_regions must be >= 0");
  if (!(nms_centre_fraction >= 0.0)) bad("nms_centre_fraction must be >= 0");
  if (nms_scale_steps < 0) bad("nms_scale_steps must be >= 0");
}

InterestRegions::InterestRegions(const InterestRegionParams& params) : params_(params), canny_(params.canny) {
  params_.validate();
  const int K = params_.smoothing_radius;
  kernel_.resize(std::size_t(2 * K + 1));
  double sum = 0.0;
  for (int k = -K; k <= K; ++k) {
    const double g = std::exp(-0.5 * k * k / (params_.smoothing_sigma * params_.smoothing_sigma));
    kernel_[std::size_t(k + K)] = float(g);
    sum += g;
  }
  for (float& g : kernel_) g = float(g / sum);
  regions_.reserve(std::size_t(params_.max_regions));
}

void InterestRegions::prepare(cv::Size size) {
  size_ = size;
  const int S = params_.scales, O = params_.orientation_bins, K = params_.smoothing_radius;
  const double k = double(size.width) / params_.reference_width;
  radius_.assign(std::size_t(S), 0.0);
  bin_length_.assign(std::size_t(S), 1);
  pad_.assign(std::size_t(S), 0);
  image_bins_u_.assign(std::size_t(S), 0);
  image_bins_v_.assign(std::size_t(S), 0);
  offset_u_.assign(std::size_t(S), std::vector<int>(std::size_t(O)));
  offset_v_.assign(std::size_t(S), std::vector<int>(std::size_t(O)));
  votes_.assign(std::size_t(S), cv::Mat());
  smoothed_.assign(std::size_t(S), cv::Mat());
  for (int s = 0; s < S; ++s) {
    // Geometrically spaced radii from min_radius to max_radius (8 scales, 2-30 px at 160×120).
    const double r = S == 1
                         ? params_.min_radius
                         : params_.min_radius * std::pow(params_.max_radius / params_.min_radius, double(s) / (S - 1));
    radius_[std::size_t(s)] = r * k;
  }
  margin_ = int(std::ceil(radius_.back())) + 1;
  bin_u_.assign(std::size_t(S), std::vector<int>(std::size_t(size.width + 2 * margin_)));
  bin_v_.assign(std::size_t(S), std::vector<int>(std::size_t(size.height + 2 * margin_)));
  std::size_t bins = 0;
  int max_cols = 0, max_rows = 0;
  for (int s = 0; s < S; ++s) {
    const double rs = radius_[std::size_t(s)];
    const int l = std::max(1, int(std::lround(params_.bin_length_per_radius * rs)));
    bin_length_[std::size_t(s)] = l;
    const int reach = int(std::ceil(rs)) + 1;  // votes land at most this far outside the image, px
    const int pad = (reach + l - 1) / l + 1 + K;
    pad_[std::size_t(s)] = pad;
    for (int o = 0; o < O; ++o) {
      // Normal of an edge whose length runs along θ_o (bin centre): [cos(θ + π/2), sin(θ + π/2)].
      const double theta = -M_PI / 2 + (o + 0.5) * M_PI / O;
      offset_u_[std::size_t(s)][std::size_t(o)] = int(std::lround(rs * std::cos(theta + M_PI / 2)));
      offset_v_[std::size_t(s)][std::size_t(o)] = int(std::lround(rs * std::sin(theta + M_PI / 2)));
    }
    // Eq. 6.4: b = round(x / l_s), shifted by the padding.
    for (int p = -margin_; p < size.width + margin_; ++p) {
      bin_u_[std::size_t(s)][std::size_t(p + margin_)] = int(std::lround(double(p) / l)) + pad;
    }
    for (int p = -margin_; p < size.height + margin_; ++p) {
      bin_v_[std::size_t(s)][std::size_t(p + margin_)] = int(std::lround(double(p) / l)) + pad;
    }
    image_bins_u_[std::size_t(s)] = int(std::lround(double(size.width - 1) / l)) + 1;
    image_bins_v_[std::size_t(s)] = int(std::lround(double(size.height - 1) / l)) + 1;
    const int nbx = image_bins_u_[std::size_t(s)] + 2 * pad, nby = image_bins_v_[std::size_t(s)] + 2 * pad;
    votes_[std::size_t(s)].create(nby, nbx, CV_32FC1);
    smoothed_[std::size_t(s)].create(nby, nbx, CV_32FC1);
    smoothed_[std::size_t(s)].setTo(0.0f);
    bins += std::size_t(image_bins_u_[std::size_t(s)]) * image_bins_v_[std::size_t(s)];
    max_cols = std::max(max_cols, nbx);
    max_rows = std::max(max_rows, nby);
  }
  tmp_.create(max_rows, max_cols, CV_32FC1);
  hmax_.create(max_rows, max_cols, CV_32FC1);
  candidates_.clear();
  candidates_.reserve(bins);
}

cv::Mat InterestRegions::map(int s) const {
  const std::size_t i = std::size_t(s);
  if (smoothed_.empty() || i >= smoothed_.size()) return cv::Mat();
  return smoothed_[i](cv::Rect(pad_[i], pad_[i], image_bins_u_[i], image_bins_v_[i]));
}

void InterestRegions::smooth(int s) {
  // Separable truncated Gaussian (§6.2). The padding is at least K bins, so the taps need no
  // bounds checks; the outer K bins of the result stay zero.
  const cv::Mat& in = votes_[std::size_t(s)];
  cv::Mat& out = smoothed_[std::size_t(s)];
  const int K = params_.smoothing_radius, nx = in.cols, ny = in.rows;
  const float* g = kernel_.data() + K;
  for (int y = 0; y < ny; ++y) {
    const float* __restrict a = in.ptr<float>(y);
    float* __restrict t = tmp_.ptr<float>(y);
    for (int x = K; x < nx - K; ++x) t[x] = g[0] * a[x];
    for (int k = 1; k <= K; ++k) {
      const float gk = g[k];
      for (int x = K; x < nx - K; ++x) t[x] += gk * (a[x - k] + a[x + k]);
    }
  }
  const float norm = params_.normalize_by_circumference ? float(1.0 / (2.0 * M_PI * radius_[std::size_t(s)])) : 1.0f;
  for (int y = K; y < ny - K; ++y) {
    float* __restrict o = out.ptr<float>(y);
    const float* __restrict t0 = tmp_.ptr<float>(y);
    const float g0 = g[0] * norm;
    for (int x = K; x < nx - K; ++x) o[x] = g0 * t0[x];
    for (int k = 1; k <= K; ++k) {
      const float* __restrict tu = tmp_.ptr<float>(y - k);
      const float* __restrict td = tmp_.ptr<float>(y + k);
      const float gk = g[k] * norm;
      for (int x = K; x < nx - K; ++x) o[x] += gk * (tu[x] + td[x]);
    }
  }
}

void InterestRegions::collectPeaks(int s) {
  // Local maxima of the smoothed map over the image's bins: bins equal to their 3×3 maximum.
  const cv::Mat& m = smoothed_[std::size_t(s)];
  const int pad = pad_[std::size_t(s)], nx = image_bins_u_[std::size_t(s)], ny = image_bins_v_[std::size_t(s)];
  for (int y = pad - 1; y <= pad + ny; ++y) {
    const float* __restrict a = m.ptr<float>(y);
    float* __restrict h = hmax_.ptr<float>(y);
    for (int x = pad; x < pad + nx; ++x) h[x] = std::max(std::max(a[x - 1], a[x]), a[x + 1]);
  }
  for (int y = pad; y < pad + ny; ++y) {
    const float* __restrict a = m.ptr<float>(y);
    const float* __restrict h0 = hmax_.ptr<float>(y - 1);
    const float* __restrict h1 = hmax_.ptr<float>(y);
    const float* __restrict h2 = hmax_.ptr<float>(y + 1);
    for (int x = pad; x < pad + nx; ++x) {
      const float c = a[x];
      if (!(c > threshold_)) continue;  // most bins stop here
      if (c >= h0[x] && c >= h1[x] && c >= h2[x]) {
        candidates_.push_back(Candidate{c, s, x, y});
        if (keep_ > 0 && candidates_.size() >= 2 * keep_) pruneCandidates();
      }
    }
  }
}

void InterestRegions::pruneCandidates() {
  // Keep the strongest keep_ peaks; later bins must beat the weakest of them.
  std::nth_element(candidates_.begin(), candidates_.begin() + std::ptrdiff_t(keep_ - 1), candidates_.end(),
                   [](const Candidate& a, const Candidate& b) { return a.response > b.response; });
  threshold_ = std::max(threshold_, candidates_[keep_ - 1].response);
  candidates_.resize(keep_);
}

double InterestRegions::sampleMap(int s, double u, double v) const {
  const cv::Mat& m = smoothed_[std::size_t(s)];
  const int l = bin_length_[std::size_t(s)], pad = pad_[std::size_t(s)];
  const int bx = int(std::lround(u / l)) + pad, by = int(std::lround(v / l)) + pad;
  if (bx < 0 || by < 0 || bx >= m.cols || by >= m.rows) return 0.0;
  return m.at<float>(by, bx);
}

const std::vector<InterestRegion>& InterestRegions::detect(const cv::Mat& gray) {
  unit_edges_.clear();
  if (canny_.detect(gray) != Status::ok) {
    regions_.clear();
    return regions_;
  }
  const std::vector<EdgePixel>& ep = canny_.edges();
  if (unit_edges_.capacity() < ep.size()) unit_edges_.reserve(std::size_t(gray.cols) * gray.rows);
  for (const EdgePixel& e : ep) {
    unit_edges_.push_back(WeightedEdge{float(e.u), float(e.v), edgeOrientation(e.gx, e.gy), 1.0f});
  }
  return detect(unit_edges_, gray.size());
}

const std::vector<InterestRegion>& InterestRegions::detect(const std::vector<WeightedEdge>& edges, cv::Size size) {
  regions_.clear();
  if (size.width <= 0 || size.height <= 0) return regions_;
  if (size != size_) prepare(size);
  const int S = params_.scales, O = params_.orientation_bins;
  const int W = size.width, H = size.height;
  for (cv::Mat& m : votes_) fill(m, 0.0f);

  // Voting (Eq. 6.4): two votes per edge and scale, at ±r_s along the normal.
  const float obin = float(O / M_PI);
  for (const WeightedEdge& e : edges) {
    if (!(e.weight > 0.0f) || !std::isfinite(e.weight) || !std::isfinite(e.theta)) continue;
    const int u = int(std::lround(e.u)), v = int(std::lround(e.v));
    if (u < 0 || v < 0 || u >= W || v >= H) continue;
    const int o = std::clamp(int((e.theta + float(M_PI / 2)) * obin), 0, O - 1);
    for (int s = 0; s < S; ++s) {
      const int du = offset_u_[std::size_t(s)][std::size_t(o)], dv = offset_v_[std::size_t(s)][std::size_t(o)];
      const int* bu = bin_u_[std::size_t(s)].data() + margin_;
      const int* bv = bin_v_[std::size_t(s)].data() + margin_;
      cv::Mat& m = votes_[std::size_t(s)];
      m.ptr<float>(bv[v + dv])[bu[u + du]] += e.weight;
      m.ptr<float>(bv[v - dv])[bu[u - du]] += e.weight;
    }
  }

  // Smoothing and local maxima of every map, ranked across scales. Only the strongest
  // 16 · max_regions peaks are kept while scanning; if suppression exhausts them, all are collected.
  for (int s = 0; s < S; ++s) smooth(s);
  auto collect = [&](std::size_t keep) {
    candidates_.clear();
    keep_ = keep;
    threshold_ = float(params_.min_response);
    for (int s = 0; s < S; ++s) collectPeaks(s);
  };
  const std::size_t keep = std::size_t(16 * std::max(1, params_.max_regions));
  collect(keep);
  auto stronger = [](const Candidate& a, const Candidate& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.scale != b.scale) return a.scale < b.scale;
    return a.by != b.by ? a.by < b.by : a.bx < b.bx;
  };
  std::sort(candidates_.begin(), candidates_.end(), stronger);
  bool complete = threshold_ <= float(params_.min_response);  // nothing was pruned
  select();
  if (!complete && int(regions_.size()) < params_.max_regions) {
    // The kept peaks ran out before max_regions survived suppression: rank all of them (rare).
    collect(0);
    std::sort(candidates_.begin(), candidates_.end(), stronger);
    regions_.clear();
    select();
  }
  return regions_;
}

void InterestRegions::select() {
  const int S = params_.scales;
  for (const Candidate& c : candidates_) {
    if (int(regions_.size()) >= params_.max_regions) break;
    const cv::Mat& m = smoothed_[std::size_t(c.scale)];
    const int l = bin_length_[std::size_t(c.scale)], pad = pad_[std::size_t(c.scale)];
    auto at = [&](int x, int y) {
      return (x < 0 || y < 0 || x >= m.cols || y >= m.rows) ? 0.0 : double(m.at<float>(y, x));
    };
    auto vertex = [](double a, double b, double d) {  // parabola through (-1, a), (0, b), (1, d)
      const double den = a - 2.0 * b + d;
      return den < 0.0 ? std::clamp(0.5 * (a - d) / den, -0.5, 0.5) : 0.0;
    };
    InterestRegion r;
    r.scale = c.scale;
    r.response = c.response;
    r.centre = Vec2((c.bx - pad + vertex(at(c.bx - 1, c.by), c.response, at(c.bx + 1, c.by))) * l,
                    (c.by - pad + vertex(at(c.bx, c.by - 1), c.response, at(c.bx, c.by + 1))) * l);
    r.radius = radius_[std::size_t(c.scale)];
    if (c.scale > 0 && c.scale + 1 < S) {
      const double lo = sampleMap(c.scale - 1, r.centre.x(), r.centre.y());
      const double hi = sampleMap(c.scale + 1, r.centre.x(), r.centre.y());
      const double ratio = radius_[std::size_t(c.scale + 1)] / radius_[std::size_t(c.scale)];
      r.radius *= std::pow(ratio, vertex(lo, c.response, hi));
    }
    bool duplicate = false;
    for (const InterestRegion& a : regions_) {
      const double rmin = std::min(a.radius, r.radius);
      if ((a.centre - r.centre).norm() < params_.nms_centre_fraction * rmin + 1.0 &&
          std::abs(a.scale - r.scale) <= params_.nms_scale_steps) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) regions_.push_back(r);
  }
}

}  // namespace domo::vision

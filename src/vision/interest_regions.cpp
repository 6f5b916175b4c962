#include "domo/vision/interest_regions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::vision {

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

InterestRegions::InterestRegions(const InterestRegionParams& params)
    : params_(params), canny_(params.canny) {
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
  const int S = params_.scales, O = params_.orientation_bins;
  const double k = double(size.width) / params_.reference_width;
  radius_.assign(std::size_t(S), 0.0);
  bin_length_.assign(std::size_t(S), 1);
  offset_u_.assign(std::size_t(S), std::vector<int>(std::size_t(O)));
  offset_v_.assign(std::size_t(S), std::vector<int>(std::size_t(O)));
  bin_u_.assign(std::size_t(S), std::vector<int>(std::size_t(size.width)));
  bin_v_.assign(std::size_t(S), std::vector<int>(std::size_t(size.height)));
  votes_.assign(std::size_t(S), cv::Mat());
  smoothed_.assign(std::size_t(S), cv::Mat());
  std::size_t bins = 0;
  for (int s = 0; s < S; ++s) {
    // Geometrically spaced radii from min_radius to max_radius (8 scales, 2-30 px at 160×120).
    const double r = S == 1 ? params_.min_radius
                            : params_.min_radius * std::pow(params_.max_radius / params_.min_radius, double(s) / (S - 1));
    radius_[std::size_t(s)] = r * k;
    const int l = std::max(1, int(std::lround(params_.bin_length_per_radius * r * k)));
    bin_length_[std::size_t(s)] = l;
    for (int o = 0; o < O; ++o) {
      // Normal of an edge whose length runs along θ_o (bin centre): [cos(θ + π/2), sin(θ + π/2)].
      const double theta = -M_PI / 2 + (o + 0.5) * M_PI / O;
      offset_u_[std::size_t(s)][std::size_t(o)] = int(std::lround(radius_[std::size_t(s)] * std::cos(theta + M_PI / 2)));
      offset_v_[std::size_t(s)][std::size_t(o)] = int(std::lround(radius_[std::size_t(s)] * std::sin(theta + M_PI / 2)));
    }
    for (int p = 0; p < size.width; ++p) bin_u_[std::size_t(s)][std::size_t(p)] = int(std::lround(double(p) / l));
    for (int p = 0; p < size.height; ++p) bin_v_[std::size_t(s)][std::size_t(p)] = int(std::lround(double(p) / l));
    const int nbx = bin_u_[std::size_t(s)].back() + 1, nby = bin_v_[std::size_t(s)].back() + 1;
    votes_[std::size_t(s)].create(nby, nbx, CV_32FC1);
    smoothed_[std::size_t(s)].create(nby, nbx, CV_32FC1);
    bins += std::size_t(nbx) * nby;
  }
  tmp_.create(bin_v_[0].back() + 1, bin_u_[0].back() + 1, CV_32FC1);
  candidates_.clear();
  candidates_.reserve(bins);
}

void InterestRegions::smooth(int s) {
  // Separable truncated Gaussian; bins beyond the map count as zero.
  const cv::Mat& in = votes_[std::size_t(s)];
  cv::Mat& out = smoothed_[std::size_t(s)];
  const int K = params_.smoothing_radius, nx = in.cols, ny = in.rows;
  const float* g = kernel_.data() + K;
  cv::Mat tmp = tmp_(cv::Rect(0, 0, nx, ny));
  for (int y = 0; y < ny; ++y) {
    const float* a = in.ptr<float>(y);
    float* t = tmp.ptr<float>(y);
    for (int x = 0; x < nx; ++x) {
      float acc = 0.0f;
      const int k0 = std::max(-K, -x), k1 = std::min(K, nx - 1 - x);
      for (int k = k0; k <= k1; ++k) acc += g[k] * a[x + k];
      t[x] = acc;
    }
  }
  const float norm = params_.normalize_by_circumference ? float(1.0 / (2.0 * M_PI * radius_[std::size_t(s)])) : 1.0f;
  for (int y = 0; y < ny; ++y) {
    float* o = out.ptr<float>(y);
    std::fill(o, o + nx, 0.0f);
    const int k0 = std::max(-K, -y), k1 = std::min(K, ny - 1 - y);
    for (int k = k0; k <= k1; ++k) {
      const float* t = tmp.ptr<float>(y + k);
      const float gk = g[k] * norm;
      for (int x = 0; x < nx; ++x) o[x] += gk * t[x];
    }
  }
}

double InterestRegions::sampleMap(int s, double u, double v) const {
  const cv::Mat& m = smoothed_[std::size_t(s)];
  const int l = bin_length_[std::size_t(s)];
  const int bx = int(std::lround(u / l)), by = int(std::lround(v / l));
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

const std::vector<InterestRegion>& InterestRegions::detect(const std::vector<WeightedEdge>& edges,
                                                           cv::Size size) {
  regions_.clear();
  if (size.width <= 0 || size.height <= 0) return regions_;
  if (size != size_) prepare(size);
  const int S = params_.scales, O = params_.orientation_bins;
  const int W = size.width, H = size.height;
  for (cv::Mat& m : votes_) m.setTo(0.0f);

  // Voting (Eq. 6.4): two votes per edge and scale, at ±r_s along the normal.
  const float obin = float(O / M_PI);
  for (const WeightedEdge& e : edges) {
    if (!(e.weight > 0.0f) || !std::isfinite(e.weight)) continue;
    const int u = int(std::lround(e.u)), v = int(std::lround(e.v));
    if (u < 0 || v < 0 || u >= W || v >= H || !std::isfinite(e.theta)) continue;
    const int o = std::clamp(int((e.theta + float(M_PI / 2)) * obin), 0, O - 1);
    for (int s = 0; s < S; ++s) {
      const int du = offset_u_[std::size_t(s)][std::size_t(o)], dv = offset_v_[std::size_t(s)][std::size_t(o)];
      const int* bu = bin_u_[std::size_t(s)].data();
      const int* bv = bin_v_[std::size_t(s)].data();
      cv::Mat& m = votes_[std::size_t(s)];
      const int pu = u + du, pv = v + dv, nu = u - du, nv = v - dv;
      if (pu >= 0 && pu < W && pv >= 0 && pv < H) m.at<float>(bv[pv], bu[pu]) += e.weight;
      if (nu >= 0 && nu < W && nv >= 0 && nv < H) m.at<float>(bv[nv], bu[nu]) += e.weight;
    }
  }

  // Smoothing and local maxima of every map.
  candidates_.clear();
  for (int s = 0; s < S; ++s) {
    smooth(s);
    const cv::Mat& m = smoothed_[std::size_t(s)];
    for (int y = 0; y < m.rows; ++y) {
      const float* row = m.ptr<float>(y);
      for (int x = 0; x < m.cols; ++x) {
        const float c = row[x];
        if (!(c > float(params_.min_response))) continue;
        bool peak = true;
        for (int j = -1; j <= 1 && peak; ++j) {
          const int yy = y + j;
          if (yy < 0 || yy >= m.rows) continue;
          const float* r = m.ptr<float>(yy);
          for (int i = -1; i <= 1; ++i) {
            const int xx = x + i;
            if ((i == 0 && j == 0) || xx < 0 || xx >= m.cols) continue;
            const bool before = j < 0 || (j == 0 && i < 0);  // plateaus keep their first bin
            if (before ? !(c > r[xx]) : !(c >= r[xx])) {
              peak = false;
              break;
            }
          }
        }
        if (peak) candidates_.push_back(Candidate{c, s, x, y});
      }
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.scale != b.scale) return a.scale < b.scale;
    return a.by != b.by ? a.by < b.by : a.bx < b.bx;
  });

  // The strongest bins across scales, one per circle.
  for (const Candidate& c : candidates_) {
    if (int(regions_.size()) >= params_.max_regions) break;
    const cv::Mat& m = smoothed_[std::size_t(c.scale)];
    const int l = bin_length_[std::size_t(c.scale)];
    auto at = [&](int x, int y) { return (x < 0 || y < 0 || x >= m.cols || y >= m.rows) ? 0.0 : double(m.at<float>(y, x)); };
    auto vertex = [](double a, double b, double d) {  // parabola through (-1, a), (0, b), (1, d)
      const double den = a - 2.0 * b + d;
      return den < 0.0 ? std::clamp(0.5 * (a - d) / den, -0.5, 0.5) : 0.0;
    };
    InterestRegion r;
    r.scale = c.scale;
    r.response = c.response;
    r.centre = Vec2((c.bx + vertex(at(c.bx - 1, c.by), c.response, at(c.bx + 1, c.by))) * l,
                    (c.by + vertex(at(c.bx, c.by - 1), c.response, at(c.bx, c.by + 1))) * l);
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
  return regions_;
}

}  // namespace domo::vision

// SkinModel: the HSV hue-saturation histogram with decaying weights (thesis §8.1.2).
#include "domo/skills/skin_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace domo::skills {

void SkinModelParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("SkinModelParams.") + f + ": " + why);
  };
  if (hue_bins < 1 || hue_bins > 180) bad("hue_bins", "must be in [1, 180]");
  if (saturation_bins < 1 || saturation_bins > 256) bad("saturation_bins", "must be in [1, 256]");
  if (!(decay_per_step > 0.0 && decay_per_step <= 1.0)) bad("decay_per_step", "must be in (0, 1]");
  if (min_saturation < 0 || min_saturation > 255) bad("min_saturation", "must be in [0, 255]");
  if (min_value < 0 || min_value > 255) bad("min_value", "must be in [0, 255]");
  if (!(smoothing_sigma >= 0.0)) bad("smoothing_sigma", "must be >= 0");
  if (!(patch_x0 >= 0.0 && patch_x0 < patch_x1 && patch_x1 <= 1.0)) bad("patch_x0/patch_x1", "need 0 <= x0 < x1 <= 1");
  if (!(patch_y0 >= 0.0 && patch_y0 < patch_y1 && patch_y1 <= 1.0)) bad("patch_y0/patch_y1", "need 0 <= y0 < y1 <= 1");
}

SkinModel::SkinModel(const SkinModelParams& params) : params_(params) {
  params_.validate();
  bins_ = params_.hue_bins * params_.saturation_bins;
  lifetime_ = std::max(1, static_cast<int>(std::lround(1.0 / params_.decay_per_step)));
  ring_.assign(static_cast<std::size_t>(lifetime_) * std::size_t(bins_), 0u);
  live_count_.assign(std::size_t(bins_), 0.0);
  weights_.assign(std::size_t(bins_), 0.0);
  table_.assign(std::size_t(bins_), 0.0);
  scratch_.assign(std::size_t(bins_), 0.0);
}

int SkinModel::binOf(int hue, int saturation) const noexcept {
  const int h = std::clamp(hue * params_.hue_bins / 180, 0, params_.hue_bins - 1);
  const int s = std::clamp(saturation * params_.saturation_bins / 256, 0, params_.saturation_bins - 1);
  return h * params_.saturation_bins + s;
}

void SkinModel::setImage(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    hsv_.release();
    return;
  }
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);  // 8-bit: H in [0, 180), S and V in [0, 256)
}

void SkinModel::learn(const cv::Rect& box) {
  if (hsv_.empty()) return;
  const cv::Rect patch(box.x + int(std::lround(params_.patch_x0 * box.width)),
                       box.y + int(std::lround(params_.patch_y0 * box.height)),
                       std::max(1, int(std::lround((params_.patch_x1 - params_.patch_x0) * box.width))),
                       std::max(1, int(std::lround((params_.patch_y1 - params_.patch_y0) * box.height))));
  const cv::Rect r = patch & cv::Rect(0, 0, hsv_.cols, hsv_.rows);
  std::uint32_t* slot = &ring_[std::size_t(step_ % lifetime_) * std::size_t(bins_)];
  for (int y = r.y; y < r.y + r.height; ++y) {
    const cv::Vec3b* row = hsv_.ptr<cv::Vec3b>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b& p = row[x];
      if (p[1] < params_.min_saturation || p[2] < params_.min_value) continue;
      const int b = binOf(p[0], p[1]);
      slot[b] += 1;  // a contribution of initial weight 1.0 (§8.1.2)
      live_count_[std::size_t(b)] += 1.0;
      weights_[std::size_t(b)] += 1.0;
      total_weight_ += 1.0;
    }
  }
}

void SkinModel::step() {
  ++step_;
  // Every live contribution loses decay_per_step (§8.1.2: "decremented by a small (.001) amount each time step").
  total_weight_ = 0.0;
  std::uint32_t* expired = &ring_[std::size_t(step_ % lifetime_) * std::size_t(bins_)];
  for (int b = 0; b < bins_; ++b) {
    double& w = weights_[std::size_t(b)];
    w -= params_.decay_per_step * live_count_[std::size_t(b)];
    // Contributions added lifetime_ steps ago have reached weight 0: drop them from the live counts.
    const double n = expired[b];
    live_count_[std::size_t(b)] -= n;
    w -= n * (1.0 - params_.decay_per_step * lifetime_);  // exactly 0 when lifetime · decay = 1
    if (live_count_[std::size_t(b)] <= 0.0) {
      live_count_[std::size_t(b)] = 0.0;
      w = 0.0;
    }
    w = std::max(0.0, w);
    expired[b] = 0;
    total_weight_ += w;
  }
  refreshTable();
}

void SkinModel::refreshTable() {
  // p(k|skin): the (smoothed) bin weight relative to the heaviest bin.
  const int H = params_.hue_bins, S = params_.saturation_bins;
  const double sigma = params_.smoothing_sigma;
  if (sigma > 0.0) {
    const double k1 = std::exp(-0.5 / (sigma * sigma));
    const double k[3] = {k1, 1.0, k1};
    // Separable 3×3: along saturation, then along hue (hue wraps around).
    for (int h = 0; h < H; ++h) {
      for (int s = 0; s < S; ++s) {
        double acc = 0.0, norm = 0.0;
        for (int d = -1; d <= 1; ++d) {
          const int ss = s + d;
          if (ss < 0 || ss >= S) continue;
          acc += k[d + 1] * weights_[std::size_t(h * S + ss)];
          norm += k[d + 1];
        }
        scratch_[std::size_t(h * S + s)] = acc / norm;
      }
    }
    for (int h = 0; h < H; ++h) {
      for (int s = 0; s < S; ++s) {
        double acc = 0.0, norm = 0.0;
        for (int d = -1; d <= 1; ++d) {
          const int hh = (h + d + H) % H;
          acc += k[d + 1] * scratch_[std::size_t(hh * S + s)];
          norm += k[d + 1];
        }
        table_[std::size_t(h * S + s)] = acc / norm;
      }
    }
  } else {
    table_ = weights_;
  }
  const double peak = *std::max_element(table_.begin(), table_.end());
  for (double& t : table_) t = peak > 0.0 ? t / peak : 0.0;
}

double SkinModel::pixelProbability(int hue, int saturation, int value) const noexcept {
  if (saturation < params_.min_saturation || value < params_.min_value) return 0.0;
  return table_[std::size_t(binOf(hue, saturation))];
}

double SkinModel::probability(const cv::Rect& region) const {
  if (hsv_.empty() || !trained()) return 0.0;
  const cv::Rect r = region & cv::Rect(0, 0, hsv_.cols, hsv_.rows);
  if (r.area() <= 0) return 0.0;
  double sum = 0.0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const cv::Vec3b* row = hsv_.ptr<cv::Vec3b>(y);
    for (int x = r.x; x < r.x + r.width; ++x) sum += pixelProbability(row[x][0], row[x][1], row[x][2]);
  }
  return sum / r.area();  // p(K|skin) = 1/n Σ p(k|skin) (§8.1.2)
}

}  // namespace domo::skills

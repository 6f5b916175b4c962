#pragma once
// SkinModel: PersonDetect's online model of the person's skin colour (thesis §8.1.2, Fig. 8-5).
// "When a face is detected, the image patch within the detection bounding box is used to
// automatically update a model of the person's skin color. The patch is first converted from RGB
// to HSV color space. The hue and saturation of each pixel is added to a 2D 16 × 16 bin histogram.
// This defines the probability distribution p(k|skin) ... Given a region K = [k1 ...kn] within the
// image, we compute the probability that the region is skin colored as the average of each pixel:
// p(K|skin) = 1/n Σ p(k|skin). Also, each contribution to the histogram is given an initial weight
// of 1.0. This weight is decremented by a small (.001) amount each time step, biasing the histogram
// toward more recent face detections."
//
// Choices (ours, docs/skills.md): a time step is one processed image; the patch is the central part
// of the detection box (x 25-75 %, y 30-85 %: skin, not hair or background); pixels with low
// saturation or value are left out (their hue is unstable) and score 0; p(k|skin) is the bin's
// weight relative to the heaviest bin after a 3×3 Gaussian smoothing of the histogram (a single
// skin tone otherwise fills one bin and half the skin pixels fall just outside it,
// docs/skills.md "Skin"). Decay is exact: each contribution's weight falls linearly to
// zero over 1/0.001 = 1000 steps. After the first image nothing allocates.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace domo::skills {

struct SkinModelParams {
  int hue_bins = 16;              // hue bins over [0, 180) (OpenCV's 8-bit hue) (§8.1.2)
  int saturation_bins = 16;       // saturation bins over [0, 256) (§8.1.2)
  double decay_per_step = 0.001;  // weight lost by each contribution per time step (§8.1.2)
  int min_saturation = 40;        // pixels below this saturation are not skin (ours, docs/skills.md)
  int min_value = 30;             // pixels below this value are not skin (ours, docs/skills.md)
  // bins: Gaussian smoothing of the histogram before use (ours, docs/skills.md); 0 = none
  double smoothing_sigma = 0.8;
  double patch_x0 = 0.25, patch_x1 = 0.75;  // part of the face box learned from, as fractions of its width (ours)
  double patch_y0 = 0.30, patch_y1 = 0.85;  // ... and of its height (ours)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class SkinModel {
 public:
  explicit SkinModel(const SkinModelParams& params = {});

  /// Converts a BGR image to HSV into the model's buffer; call once per image before learn/probability.
  void setImage(const cv::Mat& bgr);
  /// Adds the central patch of a face box of the current image (a contribution of weight 1 per pixel).
  void learn(const cv::Rect& face_box);
  /// Ends the time step: every contribution loses decay_per_step of weight; refreshes p(k|skin).
  void step();

  /// p(K|skin) over the pixels of `region` (clipped to the image) in the current image; 0 if the
  /// model is empty or the region is outside.
  double probability(const cv::Rect& region) const;
  /// p(k|skin) of one HSV pixel.
  double pixelProbability(int hue, int saturation, int value) const noexcept;

  bool trained() const noexcept { return total_weight_ > 0.0; }
  double totalWeight() const noexcept { return total_weight_; }
  /// The histogram's current weights (hue-major, hue_bins × saturation_bins).
  const std::vector<double>& weights() const noexcept { return weights_; }
  const SkinModelParams& params() const noexcept { return params_; }
  std::int64_t steps() const noexcept { return step_; }

 private:
  int binOf(int hue, int saturation) const noexcept;
  void refreshTable();

  SkinModelParams params_;
  int bins_ = 256;
  int lifetime_ = 1000;              // steps a contribution lives (1 / decay)
  std::vector<std::uint32_t> ring_;  // lifetime_ × bins_: counts added at each of the last steps
  std::vector<double> live_count_;   // Σ counts still alive, per bin
  std::vector<double> weights_;      // Σ of the live contributions' weights, per bin
  std::vector<double> table_;        // p(k|skin) per bin
  std::vector<double> scratch_;
  double total_weight_ = 0.0;
  std::int64_t step_ = 0;
  cv::Mat hsv_;
};

}  // namespace domo::skills

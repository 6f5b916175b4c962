#pragma once
// Synthetic image sequences with ground truth, for the tests, the benchmarks and the pictures in
// docs/vision.md: textured planes warped by known motions, textured foreground objects moving on
// their own, a camera panning over a panorama, and drawn circles over clutter. Everything is
// rendered supersampled and box-filtered (a camera integrates light over each pixel), so edges
// move by fractions of a pixel as they would in a real image. Every function takes a seed.
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "domo/core/random.hpp"
#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::vision::synthetic {

/// A cluttered grey-level texture: a smooth shading plus `shapes` random rectangles, ellipses,
/// bars and discs of random grey levels (sizes from 2 px to a quarter of the texture), blurred by
/// blur_sigma pixels. CV_8UC1.
cv::Mat randomTexture(cv::Size size, Rng& rng, int shapes = 400, double blur_sigma = 1.0);

/// One layer of a rendered image: a texture (CV_8UC1), an optional coverage mask (CV_8UC1, 255 =
/// opaque; empty = opaque everywhere) and the map G from output pixels to texture pixels (a 3×3
/// homography; pixel centres at integer coordinates).
struct Layer {
  cv::Mat texture;
  cv::Mat alpha;
  Mat3 G = Mat3::Identity();
};

/// Renders the layers back to front at `supersample`× resolution, bilinearly sampled, and box-filters
/// the result to `size` (CV_8UC1). If masks is not null, (*masks)[i] is 255 where layer i covers at
/// least half of the output pixel after the layers in front of it.
cv::Mat render(const std::vector<Layer>& layers, cv::Size size, int supersample = 4,
               std::vector<cv::Mat>* masks = nullptr);

/// Adds zero-mean Gaussian noise of standard deviation sigma (grey levels), saturating.
void addNoise(cv::Mat& image, double sigma, Rng& rng);

/// The 3×3 homography of a 2×3 affine map.
Mat3 homography(const Mat23& A);

/// A disc moving with its own affine motion (prev → next, image pixels): textured, or of a uniform
/// grey (a head, a ball).
struct MovingDisc {
  Vec2 centre = Vec2::Zero();    // centre in prev, pixels
  double radius = 10.0;          // pixels
  Mat23 motion = Mat23::Zero();  // prev → next; set with identityAffine() + a translation
  double grey = -1.0;            // ≥ 0: a uniform disc of this grey level; < 0: a random texture
};

/// Two frames of a textured background moving by `background` (prev → next) with discs of another
/// texture moving by their own motions in front of it.
struct AffinePair {
  cv::Mat prev, next;              // CV_8UC1
  Mat23 background;                // the true background motion
  std::vector<cv::Mat> disc_prev;  // coverage mask of each disc in prev (CV_8UC1, 255 inside)
  std::vector<cv::Mat> disc_next;  // ... and in next
};
AffinePair makeAffinePair(cv::Size size, const Mat23& background, const std::vector<MovingDisc>& discs,
                          double noise_sigma, std::uint64_t seed);

/// A camera that rotates about its centre in front of a distant panorama (a textured plane at
/// infinity), with discs moving in the image on top: the ego-motion case of §6.1.2.
class PanoramaCamera {
 public:
  /// The panorama is `span` times the image size and is seen head-on at zero rotation.
  PanoramaCamera(const CameraIntrinsics& cam, std::uint64_t seed, double span = 3.0);

  const CameraIntrinsics& intrinsics() const noexcept { return cam_; }

  /// The image seen with camera orientation R_C0_C (the camera's rotation relative to the
  /// reference view), with discs (centres in this image's pixels) drawn over it.
  cv::Mat view(const Mat3& R_C0_C, const std::vector<MovingDisc>& discs = {}, double noise_sigma = 0.0,
               std::vector<cv::Mat>* disc_masks = nullptr);

  /// The exact image motion of the background between two orientations (a homography, pixels).
  Mat3 backgroundMotion(const Mat3& R_C0_C1, const Mat3& R_C0_C2) const;

 private:
  CameraIntrinsics cam_;
  cv::Mat panorama_, disc_texture_;
  Mat3 K_, K_pan_;
  Rng rng_;
};

/// The least-squares affine approximation of a homography over the pixels of a width × height image
/// (a grid every `step` pixels): the best any affine motion model can do.
Mat23 bestAffine(const Mat3& H, int width, int height, int step = 4);

/// A drawn circle (a filled disc of uniform grey over the clutter).
struct Circle {
  Vec2 centre = Vec2::Zero();  // pixels
  double radius = 0.0;         // pixels
};

/// An image of clutter (random bars and boxes) with `radii.size()` filled discs of contrasting grey
/// placed at random, not overlapping each other. CV_8UC1.
struct CircleScene {
  cv::Mat image;
  std::vector<Circle> circles;
};
CircleScene makeCircleScene(cv::Size size, const std::vector<double>& radii, int clutter, double noise_sigma,
                            std::uint64_t seed);

}  // namespace domo::vision::synthetic

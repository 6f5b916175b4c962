#pragma once
// Procedural drawings for the simulated world (no photographs): the person's face, skin with tone
// variation, and cluttered background textures. The face follows the drawing that OpenCV's stock
// Haar cascades detect 98-100 % of the time at 20-40 px (docs/sim.md, "Measured settings"): what matters is a dark hair cap framing forehead and temples, soft dark eye sockets with a
// lighter nose bridge and cheeks between and below them, a mouth and nose shading.
#include <cstdint>

#include <opencv2/core.hpp>

#include "domo/core/types.hpp"

namespace domo::sim {

struct FaceDrawingParams {
  int width = 200;                         // [px] canvas width (the measured 200×240 canvas)
  int height = 240;                        // [px]
  Vec3 skin_rgb = Vec3(0.80, 0.59, 0.47);  // base skin colour, RGB in [0, 1] (BGR 120,150,205)
  Vec3 hair_rgb = Vec3(0.18, 0.13, 0.10);  // hair colour, also the canvas surround
  double tint_variation = 0.05;            // [-] amplitude of the low-frequency skin tint (±5 %)
  double blur_sigma = 2.5;                 // [px] final Gaussian blur
};

/// Draws a face (BGR, CV_8UC3, width×height). The seed varies the skin tint pattern only.
cv::Mat drawFace(const FaceDrawingParams& params, std::uint64_t seed);

/// A skin texture (BGR) with low-frequency tone variation, so a hue-saturation histogram learned
/// from it spreads over several bins (docs/sim.md, "Measured settings").
cv::Mat drawSkin(const Vec3& skin_rgb, int width, int height, double variation, std::uint64_t seed);

/// A cluttered background (BGR): a gradient with random rectangles, circles, lines, polygons and
/// text in random colours, avoiding saturated greens (so that only the shelf fiducials are green).
cv::Mat drawClutter(int width, int height, std::uint64_t seed);

/// A wood-grain texture (BGR) and a tiled floor texture (BGR).
cv::Mat drawWood(int width, int height, std::uint64_t seed);
cv::Mat drawFloor(int width, int height, std::uint64_t seed);

}  // namespace domo::sim

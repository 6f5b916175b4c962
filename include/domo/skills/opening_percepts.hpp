#pragma once
// The fixed-size values ContainerInsert and ContainerPlace (thesis §10.3) exchange with OpeningDetector, the
// perception outside the tick (opening_detector.hpp): where to search and what one image showed.
#include <cstdint>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::skills {

/// Where to look for the opening: the prediction (TipPriors' role for the container, §10.3.1).
struct OpeningPrior {
  bool valid = false;
  Vec3 centre_W = Vec3::Zero();  // m: the opening's centre; its z is the rim plane's height
  double radius = 0.04;          // m: the opening's radius
  std::uint32_t sequence = 0;    // counts the priors written
};

/// The opening seen in one eye image.
struct OpeningSighting {
  double stamp = 0.0;                   // capture time of the image, s (robot clock)
  std::int64_t frame = -1;              // camera frame index
  Status status = Status::no_estimate;  // ok: a region was taken as the opening
  Vec2 pixel = Vec2::Zero();            // the region's centre, px
  double radius_px = 0.0;               // its radius, px
  double predicted_radius_px = 0.0;     // f r_o / z of the prior, px
  Vec2 predicted = Vec2::Zero();        // the prior centre's pixel
  Vec3 centre_W = Vec3::Zero();         // the eye ray through `pixel` on the rim plane, m
  Vec3 eye_W = Vec3::Zero();            // the camera's focal point at capture (the ray's origin)
  double response = 0.0;                // the region's response
  std::uint32_t prior_sequence = 0;     // of the prior it was searched near
  int regions = 0;                      // regions found in the image
  int candidates = 0;                   // of which passed the prior's filter
};

}  // namespace domo::skills

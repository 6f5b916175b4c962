#pragma once
// Tip detection, thesis §9.1.2: while the wrist rotates, the tip is the fastest-moving point of the
// visual motion model of §6.1 — the maximum of its weighted motion-edge map once the background
// (ego-motion) affine motion is removed. Defined over plain motion edges, so any motion model that
// reports per-edge displacements between two frames plugs in.
#include <cmath>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::tip {

/// An edge pixel of the motion model and its displacement between two consecutive frames.
struct MotionEdge {
  Vec2 pixel = Vec2::Zero();         // position in the first frame, px
  Vec2 displacement = Vec2::Zero();  // motion to the second frame, px
  double weight = 1.0;               // edge weight (e.g. match confidence), >= 0
};

struct TipDetectionParams {
  double min_speed = 1.0;  // px per frame pair, edges slower than this relative to the background are ignored (ours)
};

/// The detection d of §9.1.2: the edge maximising weight × ‖displacement − background motion‖,
/// where the background moves p → A p + b (background = [A | b], 2×3; identity for a still camera).
/// The detection is that edge's position in the second frame (pixel + displacement); pair it with the
/// configuration at the second frame. no_estimate when nothing moves faster than min_speed.
inline Stamped<Vec2> detectFastestPoint(const std::vector<MotionEdge>& edges, const Mat23& background,
                                        const TipDetectionParams& p = {}, double stamp = 0.0) noexcept {
  if (!background.allFinite()) return Stamped<Vec2>{stamp, Status::invalid_input, Vec2::Zero()};
  double best = 0.0;
  const MotionEdge* chosen = nullptr;
  for (const MotionEdge& e : edges) {
    if (!e.pixel.allFinite() || !e.displacement.allFinite() || !(e.weight >= 0.0) || !std::isfinite(e.weight)) continue;
    const Vec2 bg = background.leftCols<2>() * e.pixel + background.col(2) - e.pixel;
    const double speed = (e.displacement - bg).norm();
    if (speed < p.min_speed) continue;
    const double score = e.weight * speed;
    if (score > best) {
      best = score;
      chosen = &e;
    }
  }
  if (!chosen) return Stamped<Vec2>{stamp, Status::no_estimate, Vec2::Zero()};
  return Stamped<Vec2>::make(stamp, Vec2(chosen->pixel + chosen->displacement));
}

/// The identity background motion (a still camera and scene).
inline Mat23 stillBackground() noexcept {
  Mat23 m;
  m << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  return m;
}

}  // namespace domo::tip

#pragma once
// The scene of §6.1.2's hand prediction A_hand on synthetic frames: the hand moves right while
// another object moves left, so that the motion model must pick the hand out. domo_visual_attention
// draws it (docs/images/vision_hand_prediction.png); the vision tests check A_hand on it.
#include "domo/core/types.hpp"
#include "domo/vision/motion_prediction.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::examples {

struct HandScene {
  vision::synthetic::AffinePair pair;  // prev, next and the discs' masks: [0] the hand, [1] the other object
  vision::synthetic::MovingDisc hand, other;
  Vec2 hand_next = Vec2::Zero();  // the hand's centre in next, px
};

/// 160×120 frames over a still textured background (noise σ 1.5 grey levels, seed 31): the hand, a
/// disc of radius 14 px at (48, 62), moves by (4, 1) px; the other object, of the same size at
/// (112, 58), by (−4, 2) px.
inline HandScene handScene() {
  namespace syn = vision::synthetic;
  auto translation = [](double du, double dv) {
    Mat23 A = vision::identityAffine();
    A.col(2) = Vec2(du, dv);
    return A;
  };
  HandScene s;
  s.hand.centre = Vec2(48, 62);
  s.other.centre = Vec2(112, 58);
  s.hand.radius = s.other.radius = 14;
  s.hand.motion = translation(4.0, 1.0);
  s.other.motion = translation(-4.0, 2.0);
  s.hand_next = s.hand.centre + Vec2(4.0, 1.0);
  s.pair = syn::makeAffinePair(cv::Size(160, 120), vision::identityAffine(), {s.hand, s.other}, 1.5, 31);
  return s;
}

}  // namespace domo::examples

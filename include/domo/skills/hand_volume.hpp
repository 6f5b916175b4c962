#pragma once
// The hand's own volume in {H} for the prior p(x_t) of Eq. 9.5 ("approximately zero ... inside the
// robot's body", thesis §9.1.3): capsules over the collision shapes of the palm and finger links of
// the body model, at measured joint angles (the fingers as the grasp holds them). Tip detections that
// fire on the fingers then cannot make a tip inside the hand.
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/robot/types.hpp"
#include "domo/tip/position_prior.hpp"

namespace domo::skills {

/// Capsules covering the collision shapes of `side`'s palm link and every link below it, in {H}, at
/// the 29 joint angles q, each grown by `margin` m. A cylinder is a capsule along its axis; a box is
/// ceil(middle / smallest side) capsules along its longest side, side by side, of radius half its
/// smallest side; a sphere a capsule of zero length.
std::vector<tip::BodyCapsule> handVolume(const body::RobotModel& model, body::Side side, const robot::JointVector& q,
                                         double margin = 0.005);

}  // namespace domo::skills

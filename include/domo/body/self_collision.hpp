#pragma once
// Self-collision queries on the URDF collision primitives (FCL, kept behind a pimpl): each arm's
// links (upper arm, forearm, palm, fingers) against the body (torso, neck, head) and against the
// other arm's links. Used to keep reaching postures off the torso and to keep the hands apart in
// bimanual work (thesis §4.3.3: postures that "avoid contact with the body").
#include <memory>
#include <string>
#include <vector>

#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"

namespace domo::body {

struct SelfCollisionParams {
  bool arm_vs_body = true;       // check each arm's links against the torso, neck and head
  bool arm_vs_arm = true;        // check the right arm's links against the left arm's
  bool compute_distance = true;  // also compute the minimum distance over all checked pairs
  double contact_margin = 0.0;   // m; shapes closer than this count as colliding (≥ 0)
};

/// A checked pair of links (indices into RobotModel::links()).
struct LinkPair {
  int link_a = -1;
  int link_b = -1;
  std::string name_a;
  std::string name_b;
};

struct SelfCollisionResult {
  std::vector<LinkPair> colliding;  // pairs in contact (or closer than contact_margin)
  // m over all checked pairs; ≤ 0 when colliding; +inf if distances are off and nothing touches
  double min_distance = 0.0;
  LinkPair closest;  // the pair at min_distance
  bool inCollision() const noexcept { return !colliding.empty(); }
};

class SelfCollision {
 public:
  /// Builds the collision objects from model's primitives. The model must outlive this object.
  /// Throws std::invalid_argument if params.contact_margin is negative or not finite.
  explicit SelfCollision(const RobotModel& model, const SelfCollisionParams& params = {});
  ~SelfCollision();
  SelfCollision(SelfCollision&&) noexcept;
  SelfCollision& operator=(SelfCollision&&) noexcept;
  SelfCollision(const SelfCollision&) = delete;
  SelfCollision& operator=(const SelfCollision&) = delete;

  /// Checks the posture q (29 actuated joints, joints.hpp order); runs forward kinematics on an
  /// internal RobotData. Not for 1 kHz loops: it fills a vector of pairs.
  SelfCollisionResult check(const Eigen::Ref<const VecX>& q);
  /// Checks the posture whose forward kinematics are already in data.
  SelfCollisionResult check(const RobotData& data);

  /// The link pairs that are checked.
  std::vector<LinkPair> checkedPairs() const;
  const SelfCollisionParams& params() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::body

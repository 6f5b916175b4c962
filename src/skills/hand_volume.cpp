// The hand's volume in {H} (hand_volume.hpp).
#include "domo/skills/hand_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include "domo/body/kinematics.hpp"

namespace domo::skills {

namespace {
void addShape(const body::CollisionShape& c, const Iso3& T_H_link, double margin, std::vector<tip::BodyCapsule>& out) {
  const Iso3 T = T_H_link * c.origin;
  using Type = body::CollisionShape::Type;
  if (c.type == Type::sphere) {
    out.push_back({T.translation(), T.translation(), c.size.x() + margin});
  } else if (c.type == Type::cylinder) {
    const double r = c.size.x(), half = 0.5 * c.size.y();
    // The flat ends are covered by the capsule's caps of radius r (slightly beyond the cylinder).
    const double l = std::max(0.0, half - r);
    out.push_back({T * Vec3(0, 0, -l), T * Vec3(0, 0, l), r + margin});
  } else {
    std::array<int, 3> ax{0, 1, 2};
    std::sort(ax.begin(), ax.end(), [&](int i, int j) { return c.size[i] > c.size[j]; });
    const double a = c.size[ax[0]], b = c.size[ax[1]], s = c.size[ax[2]];
    const int n = std::max(1, static_cast<int>(std::ceil(b / std::max(s, 1e-6))));
    const double r = 0.5 * s, half = std::max(0.0, 0.5 * a - r);
    for (int k = 0; k < n; ++k) {
      Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero();
      const double off = n == 1 ? 0.0 : -0.5 * b + r + (b - s) * k / (n - 1);
      p0[ax[0]] = -half;
      p1[ax[0]] = half;
      p0[ax[1]] = p1[ax[1]] = off;
      out.push_back({T * p0, T * p1, r + margin});
    }
  }
}
}  // namespace

std::vector<tip::BodyCapsule> handVolume(const body::RobotModel& model, body::Side side, const robot::JointVector& q,
                                         double margin) {
  const std::string prefix(body::sideName(side));
  const int palm = model.linkIndex(prefix + "_palm");
  const int hand = model.linkIndex(prefix + "_hand");
  body::RobotData data(model);
  const VecX qv = q;
  body::forwardKinematics(model, data, qv);
  const Iso3 T_H_W = body::linkPose(data, hand).inverse(Eigen::Isometry);
  std::vector<tip::BodyCapsule> out;
  for (int i = 0; i < static_cast<int>(model.links().size()); ++i) {
    int l = i;
    while (l >= 0 && l != palm) l = model.link(l).parent_link;
    if (l != palm) continue;  // not the palm or below it
    for (const body::CollisionShape& c : model.link(i).collisions)
      addShape(c, T_H_W * body::linkPose(data, i), margin, out);
  }
  return out;
}

}  // namespace domo::skills

// ArmModel construction from the whole-body RobotModel (thesis §4.3, Fig. 4-5, Fig. 4-12).
#include "domo/body/arm_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/body/kinematics.hpp"

namespace domo::body {

ArmModel::ArmModel(const RobotModel& model, Side side, const HandVec& hand_posture) : side_(side) {
  const Chain& chain = model.armChain(side);
  if (chain.model_joints.size() != 6) {
    throw std::invalid_argument("ArmModel: chain '" + chain.name + "' has " +
                                std::to_string(chain.model_joints.size()) + " joints, expected 6");
  }
  if (!model.supportJoints(chain.base_link).empty()) {
    throw std::invalid_argument("ArmModel: the base of chain '" + chain.name + "' is not fixed to {W}");
  }
  gravity_ = model.gravity();

  // Reference posture: arm at zero, this hand at hand_posture, everything else at zero.
  VecX q0 = VecX::Zero(static_cast<Eigen::Index>(kJointCount));
  q0.segment<4>(static_cast<Eigen::Index>(handBegin(side))) = hand_posture;
  RobotData data(model);
  body::forwardKinematics(model, data, q0);

  std::array<int, 6> body_link{};
  Iso3 prev = data.link_poses[static_cast<std::size_t>(chain.base_link)];
  base_ = prev;
  for (std::size_t i = 0; i < 6; ++i) {
    const JointInfo& j = model.joint(chain.model_joints[i]);
    if (j.type != JointType::revolute && j.type != JointType::continuous) {
      throw std::invalid_argument("ArmModel: joint '" + j.name + "' is not revolute");
    }
    body_link[i] = j.child_link;
    // the arm joints are at zero, so T_W_child = T_W_parent · origin; fixed joints in between fold in
    const Iso3& Tc = data.link_poses[static_cast<std::size_t>(j.child_link)];
    const Iso3 off = prev.inverse() * Tc;
    offset_R_[i] = off.linear();
    offset_p_[i] = off.translation();
    axis_[i] = j.axis;
    aat_[i] = j.axis * j.axis.transpose();
    offset_identity_[i] = offset_R_[i] == Mat3::Identity();
    coordinate_axis_[i] = -1;
    coordinate_sign_[i] = 1.0;
    for (int c = 0; c < 3; ++c) {
      if (std::abs(j.axis[c]) == 1.0 && j.axis[(c + 1) % 3] == 0.0 && j.axis[(c + 2) % 3] == 0.0) {
        coordinate_axis_[i] = c;
        coordinate_sign_[i] = j.axis[c] > 0.0 ? 1.0 : -1.0;
      }
    }
    prev = Tc;
    const auto a = static_cast<Eigen::Index>(i);
    lower_[a] = j.limits.lower;
    upper_[a] = j.limits.upper;
    velocity_[a] = j.limits.velocity;
    effort_[a] = j.limits.effort;
  }
  tip_ = prev.inverse() * data.link_poses[static_cast<std::size_t>(chain.tip_link)];

  // Lump every link into the arm body it rides on (the nearest arm link among its ancestors).
  std::array<double, 6> m{};
  std::array<Vec3, 6> mc{};
  for (auto& v : mc) v.setZero();
  std::vector<int> owner(model.links().size(), -1);
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (std::size_t i = 6; i-- > 0;) {
      if (model.isAncestor(body_link[i], static_cast<int>(l))) {
        owner[l] = static_cast<int>(i);
        break;
      }
    }
    if (owner[l] < 0) continue;
    const auto b = static_cast<std::size_t>(owner[l]);
    const LinkInfo& li = model.links()[l];
    m[b] += li.mass;
    mc[b] += li.mass * (data.link_poses[l] * li.com);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const Iso3& Tb = data.link_poses[static_cast<std::size_t>(body_link[i])];
    mass_[i] = m[i];
    const Vec3 c_W = m[i] > 0.0 ? Vec3(mc[i] / m[i]) : Tb.translation();
    com_[i] = Tb.inverse() * c_W;
    Mat3 I_W = Mat3::Zero();
    for (std::size_t l = 0; l < model.links().size(); ++l) {
      if (owner[l] != static_cast<int>(i)) continue;
      const LinkInfo& li = model.links()[l];
      const Iso3& T = data.link_poses[l];
      const Vec3 d = T * li.com - c_W;
      I_W += T.linear() * li.inertia * T.linear().transpose() +
             li.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());  // parallel axis
    }
    inertia_[i] = Tb.linear().transpose() * I_W * Tb.linear();
  }

  Kinematics k;
  forwardKinematics(ArmVec::Zero(), k);
  shoulder_ = k.origins[0];
  l1_ = (k.origins[3] - k.origins[0]).norm();
  l2_ = (k.origins[4] - k.origins[3]).norm();
}

}  // namespace domo::body

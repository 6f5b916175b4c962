// Whole-model forward kinematics, Jacobians, G(Θ) and M(Θ) (thesis §4.1, §4.3.2, §7.2.2).
#include "domo/body/kinematics.hpp"

#include <stdexcept>
#include <string>

#include "domo/core/se3.hpp"

namespace domo::body {

namespace {

inline std::size_t u(int i) { return static_cast<std::size_t>(i); }

// Spatial inertia about the {W} origin, [v; ω] ordering: h = [p; L] = I [v; ω].
Mat6 spatialInertia(double m, const Vec3& c, const Mat3& Ic) {
  const Mat3 C = crossMatrix(c);
  Mat6 I;
  I.topLeftCorner<3, 3>() = m * Mat3::Identity();
  I.topRightCorner<3, 3>() = -m * C;
  I.bottomLeftCorner<3, 3>() = m * C;
  I.bottomRightCorner<3, 3>() = Ic - m * C * C;
  return I;
}

}  // namespace

RobotData::RobotData(const RobotModel& model)
    : q(VecX::Zero(static_cast<Eigen::Index>(kJointCount))),
      joint_positions(VecX::Zero(static_cast<Eigen::Index>(model.joints().size()))),
      link_poses(model.links().size(), Iso3::Identity()),
      joint_axes(model.joints().size(), Vec3::UnitZ()),
      gravity_torques(VecX::Zero(static_cast<Eigen::Index>(kJointCount))),
      mass_matrix(MatX::Zero(static_cast<Eigen::Index>(kJointCount), static_cast<Eigen::Index>(kJointCount))),
      tau(VecX::Zero(static_cast<Eigen::Index>(kJointCount))),
      subtree_moment(model.links().size(), Vec3::Zero()),
      subtree_mass(model.links().size(), 0.0),
      composite_inertia(model.links().size(), Mat6::Zero()),
      motion(model.joints().size(), Vec6::Zero()),
      expanded_mass(MatX::Zero(static_cast<Eigen::Index>(model.joints().size()),
                               static_cast<Eigen::Index>(model.joints().size()))) {}

void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VecX>& q) {
  if (q.size() != static_cast<Eigen::Index>(kJointCount)) {
    throw std::invalid_argument("forwardKinematics: q has " + std::to_string(q.size()) + " entries, expected 29");
  }
  data.q = q;
  const auto& joints = model.joints();
  data.link_poses[0] = Iso3::Identity();  // the root link (torso) is {W}
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointInfo& j = joints[k];
    const Iso3& Tp = data.link_poses[u(j.parent_link)];
    Iso3& T = data.link_poses[u(j.child_link)];
    T = Tp * j.origin;
    double qk = 0.0;
    if (j.isMovable()) {
      qk = j.multiplier * q[j.master] + j.offset;
      data.joint_axes[k] = T.linear() * j.axis;
      if (j.type == JointType::prismatic) {
        T.translation() += data.joint_axes[k] * qk;
      } else {
        T.linear() = T.linear() * Eigen::AngleAxisd(qk, j.axis).toRotationMatrix();
      }
    }
    data.joint_positions[static_cast<Eigen::Index>(k)] = qk;
  }
}

const Iso3& framePose(const RobotModel& model, const RobotData& data, std::string_view link_name) {
  return data.link_poses[u(model.linkIndex(link_name))];
}

void linkJacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& p_W, Matrix6X& J) {
  if (J.cols() != static_cast<Eigen::Index>(kJointCount)) J.resize(6, static_cast<Eigen::Index>(kJointCount));
  J.setZero();
  for (int k : model.supportJoints(link)) {
    const JointInfo& j = model.joints()[u(k)];
    const Vec3& a = data.joint_axes[u(k)];
    Vec6 col;
    if (j.type == JointType::prismatic) {
      col << a, Vec3::Zero();
    } else {
      const Vec3& o = data.link_poses[u(j.child_link)].translation();  // a point on the axis
      col << a.cross(p_W - o), a;
    }
    J.col(j.master) += j.multiplier * col;
  }
}

void linkJacobian(const RobotModel& model, const RobotData& data, int link, Matrix6X& J) {
  linkJacobian(model, data, link, data.link_poses[u(link)].translation(), J);
}

void chainJacobian(const RobotModel& model, const RobotData& data, const Chain& chain, Matrix6X& J) {
  const auto n = static_cast<Eigen::Index>(chain.model_joints.size());
  if (J.cols() != n) J.resize(6, n);
  const Vec3& p = data.link_poses[u(chain.tip_link)].translation();
  for (Eigen::Index c = 0; c < n; ++c) {
    const int k = chain.model_joints[static_cast<std::size_t>(c)];
    const JointInfo& j = model.joints()[u(k)];
    const Vec3& a = data.joint_axes[u(k)];
    if (j.type == JointType::prismatic) {
      J.col(c) << a, Vec3::Zero();
    } else {
      J.col(c) << a.cross(p - data.link_poses[u(j.child_link)].translation()), a;
    }
  }
}

// G(Θ) = ∂U/∂Θ with U = −Σ m gᵀ c: joint k carries the point masses of its subtree,
// G_k = −(a × (Σ m c − M o))ᵀ g (revolute) — thesis §4.3.2, point masses (Gourdeau 2005).
const VecX& computeGravityTorques(const RobotModel& model, RobotData& data) {
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    data.subtree_mass[i] = links[i].mass;
    data.subtree_moment[i] = links[i].mass * (data.link_poses[i] * links[i].com);
  }
  for (std::size_t i = links.size() - 1; i > 0; --i) {
    const auto p = u(links[i].parent_link);
    data.subtree_mass[p] += data.subtree_mass[i];
    data.subtree_moment[p] += data.subtree_moment[i];
  }
  const Vec3& g = model.gravity();
  data.gravity_torques.setZero();
  const auto& joints = model.joints();
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointInfo& j = joints[k];
    if (!j.isMovable()) continue;
    const auto c = u(j.child_link);
    const Vec3& a = data.joint_axes[k];
    double tk;
    if (j.type == JointType::prismatic) {
      tk = -data.subtree_mass[c] * a.dot(g);
    } else {
      const Vec3 r = data.subtree_moment[c] - data.subtree_mass[c] * data.link_poses[c].translation();
      tk = -a.cross(r).dot(g);
    }
    data.gravity_torques[j.master] += j.multiplier * tk;
  }
  return data.gravity_torques;
}

double potentialEnergy(const RobotModel& model, const RobotData& data) {
  double U = 0.0;
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    U -= links[i].mass * model.gravity().dot(data.link_poses[i] * links[i].com);
  }
  return U;
}

// Composite-rigid-body algorithm (Featherstone) in {W}-origin spatial coordinates over every URDF
// joint, then M = Tᵀ M_full T with T the mimic map (q_joint = multiplier * q[master]).
const MatX& computeMassMatrix(const RobotModel& model, RobotData& data) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Iso3& T = data.link_poses[i];
    const Mat3 Ic = T.linear() * links[i].inertia * T.linear().transpose();
    data.composite_inertia[i] = spatialInertia(links[i].mass, T * links[i].com, Ic);
  }
  for (std::size_t i = links.size() - 1; i > 0; --i) {
    data.composite_inertia[u(links[i].parent_link)] += data.composite_inertia[i];
  }
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointInfo& j = joints[k];
    const Vec3& a = data.joint_axes[k];
    if (!j.isMovable()) {
      data.motion[k].setZero();
    } else if (j.type == JointType::prismatic) {
      data.motion[k] << a, Vec3::Zero();
    } else {
      // unit twist of a rotation about the axis through o: v(origin) = o × a, ω = a
      data.motion[k] << data.link_poses[u(j.child_link)].translation().cross(a), a;
    }
  }
  MatX& Mf = data.expanded_mass;
  Mf.setZero();
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (!joints[k].isMovable()) continue;
    const Vec6 F = data.composite_inertia[u(joints[k].child_link)] * data.motion[k];
    // k's ancestors (and k) are the support joints of k's child link
    for (int a : model.supportJoints(joints[k].child_link)) {
      const double v = data.motion[u(a)].dot(F);
      Mf(static_cast<Eigen::Index>(k), a) = v;
      Mf(a, static_cast<Eigen::Index>(k)) = v;
    }
  }
  MatX& M = data.mass_matrix;
  M.setZero();
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (!joints[k].isMovable()) continue;
    for (std::size_t l = 0; l < joints.size(); ++l) {
      if (!joints[l].isMovable()) continue;
      const double v = Mf(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l));
      if (v == 0.0) continue;
      M(joints[k].master, joints[l].master) += joints[k].multiplier * joints[l].multiplier * v;
    }
  }
  return M;
}

// τ = M(Θ)Θ̈ + G(Θ), V(Θ, Θ̇) = 0 (Eq. in thesis §7.2.2).
const VecX& inverseDynamics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VecX>& qdd) {
  if (qdd.size() != static_cast<Eigen::Index>(kJointCount)) {
    throw std::invalid_argument("inverseDynamics: qdd has " + std::to_string(qdd.size()) + " entries, expected 29");
  }
  computeGravityTorques(model, data);
  computeMassMatrix(model, data);
  data.tau.noalias() = data.mass_matrix * qdd;
  data.tau += data.gravity_torques;
  return data.tau;
}

}  // namespace domo::body

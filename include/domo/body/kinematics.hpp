#pragma once
// Forward kinematics, Jacobians, gravity torques and the simplified dynamics of the whole Domo
// model (thesis §4.1, §4.3.2, §7.2.2). Free functions over (const RobotModel&, RobotData&),
// Pinocchio style; each states what must have been computed first. After RobotData is
// constructed none of them allocates.
#include <string_view>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"

namespace domo::body {

using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // a Jacobian, rows [v; ω]

/// Mutable data for one RobotModel: the joint positions of the last forwardKinematics() call
/// and the results and workspaces of the algorithms. Sized once at construction.
struct RobotData {
  explicit RobotData(const RobotModel& model);

  VecX q;                        // the 29 actuated positions of the last forwardKinematics()
  VecX joint_positions;          // every URDF joint (mimics evaluated, 0 for fixed joints)
  std::vector<Iso3> link_poses;  // T_W_link for every link
  std::vector<Vec3> joint_axes;  // each joint's axis in {W}
  VecX gravity_torques;          // G(Θ), 29 (computeGravityTorques)
  MatX mass_matrix;              // M(Θ), 29×29 (computeMassMatrix)
  VecX tau;                      // M(Θ)Θ̈ + G(Θ), 29 (inverseDynamics)
  // workspaces
  std::vector<Vec3> subtree_moment;                                     // Σ m c over each link's subtree (kg m)
  std::vector<double> subtree_mass;                                     // kg
  std::vector<Mat6, Eigen::aligned_allocator<Mat6>> composite_inertia;  // spatial, about the {W} origin
  std::vector<Vec6, Eigen::aligned_allocator<Vec6>> motion;             // each joint's unit twist in {W}
  MatX expanded_mass;  // M over every URDF joint before mimic contraction
};

/// Places every link for the 29 actuated joint positions q (joints.hpp order); mimic joints are
/// evaluated from their masters. Precondition: q.size() == 29 (std::invalid_argument otherwise,
/// a check done before any work). Does not clamp q to the joint limits.
void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VecX>& q);

/// T_W_link of a link or of a named frame (e.g. "right_hand", "left_camera").
/// @warning forwardKinematics must have been called first.
inline const Iso3& linkPose(const RobotData& data, int link) { return data.link_poses[static_cast<std::size_t>(link)]; }
const Iso3& framePose(const RobotModel& model, const RobotData& data, std::string_view link_name);

/// Geometric Jacobian of the point p_W (in {W}) rigidly attached to link `link`: the 6×29
/// matrix with [v_p; ω_link] = J q̇, both in {W}. Mimic joints add their multiplier times their
/// column to their master's column. J is resized to 6×29 if needed (allocating only then).
/// @warning forwardKinematics must have been called first.
void linkJacobian(const RobotModel& model, const RobotData& data, int link, const Vec3& p_W, Matrix6X& J);
/// Jacobian of the link frame origin.
void linkJacobian(const RobotModel& model, const RobotData& data, int link, Matrix6X& J);
/// The columns of a chain's actuated joints (base → tip) of the Jacobian of the chain's tip frame
/// origin: 6 × chain.actuated.size(). J is resized if needed.
/// @warning forwardKinematics must have been called first.
void chainJacobian(const RobotModel& model, const RobotData& data, const Chain& chain, Matrix6X& J);

/// G(Θ) = ∂U/∂Θ, the joint torques that hold the robot still against gravity, from point masses at
/// the link centres of mass (thesis §4.3.2, Gourdeau 2005). Stores and returns data.gravity_torques.
/// @warning forwardKinematics must have been called first.
const VecX& computeGravityTorques(const RobotModel& model, RobotData& data);

/// Potential energy U(Θ) = −Σ m gᵀ c in J (zero at the {W} origin height).
/// @warning forwardKinematics must have been called first.
double potentialEnergy(const RobotModel& model, const RobotData& data);

/// Joint-space inertia M(Θ) (29×29, symmetric positive definite) of the rigid links — each link's
/// mass at its centre of mass plus its rotational inertia — by the composite-rigid-body
/// algorithm over every URDF joint, contracted onto the 29 actuated joints through the mimic
/// couplings (so ½ Θ̇ᵀ M Θ̇ is the kinetic energy). Stores and returns data.mass_matrix.
/// @warning forwardKinematics must have been called first.
const MatX& computeMassMatrix(const RobotModel& model, RobotData& data);

/// τ = M(Θ)Θ̈ + G(Θ), the simplified dynamics of thesis §7.2.2 (V(Θ, Θ̇) = 0). Computes G and M;
/// stores and returns data.tau. Precondition: qdd.size() == 29 (std::invalid_argument otherwise).
/// @warning forwardKinematics must have been called first.
const VecX& inverseDynamics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VecX>& qdd);

}  // namespace domo::body

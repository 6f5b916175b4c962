#pragma once
// Eigen aliases used across libdomo. SI units everywhere; angles in radians.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace domo {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;  // a wrench [f; m] or a twist [v; w]
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;  // a 2x3 affine image motion
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Iso3 = Eigen::Isometry3d;  // a rigid transform T_B_A (maps {A} coordinates to {B})
using Quat = Eigen::Quaterniond;

}  // namespace domo

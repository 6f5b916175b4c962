#pragma once
// RobotModel: the immutable kinematic and inertial description of Domo, loaded from
// data/domo.urdf (thesis ch. 4, Fig. 4-1; docs/body-model.md). Mutable quantities (joint
// positions, link poses, workspaces) live in RobotData (kinematics.hpp); algorithms are free
// functions over (const RobotModel&, RobotData&, inputs), as in Pinocchio.
//
// The model exposes Domo's 29 actuated joints in the order of joints.hpp. Passive joints (finger
// knuckles, the mirrored spread finger) are URDF <mimic> joints evaluated from their masters:
// q_mimic = multiplier * q_master + offset.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "domo/body/cable_coupling.hpp"
#include "domo/body/joints.hpp"
#include "domo/core/types.hpp"

namespace domo::body {

/// Thrown when a URDF cannot be loaded; what() names the file, the element and the problem.
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, std::string element, const std::string& problem);
  const std::string& file() const noexcept { return file_; }        ///< file path or source name
  const std::string& element() const noexcept { return element_; }  ///< e.g. "joint 'right_elbow_pitch'"

 private:
  std::string file_;
  std::string element_;
};

/// What RobotModel refuses in a URDF (a ModelError names the file, the element and the limit);
/// docs/reliability.md "Bad input". The bounds are far outside any humanoid's values: they catch
/// corrupt or hostile files, whose numbers would otherwise load and give NaN or infinite dynamics.
struct UrdfLimits {
  static constexpr std::size_t max_bytes = std::size_t{16} << 20;  // the whole document (domo.urdf: 38 kB)
  static constexpr int max_depth = 64;               // element nesting, checked before parsing (URDF uses ~5)
  static constexpr double max_coordinate = 1e3;      // m: every |x|, |y|, |z| of an <origin>, every shape size
  static constexpr double max_mass = 1e4;            // kg per link; an <inertial> mass must also be > 0
  static constexpr double max_inertia = 1e4;         // kg m²: every |element| of an <inertia>
  static constexpr double max_joint_limit = 1e3;     // rad (m): |lower|, |upper| of a <limit>
  static constexpr double max_rate_or_effort = 1e6;  // rad/s (m/s) and N m (N): <limit> velocity, effort
  static constexpr double max_mimic_factor = 1e3;    // |multiplier|, |offset| of a <mimic>
};

enum class JointType { revolute, continuous, prismatic, fixed };

struct JointLimits {
  double lower = 0.0;     // rad (m for prismatic); −inf for continuous joints
  double upper = 0.0;     // rad (m); +inf for continuous joints
  double velocity = 0.0;  // rad/s (m/s), ≥ 0
  double effort = 0.0;    // N m (N), ≥ 0
};

/// One URDF joint. Joint k connects link parent_link to link k + 1 (links are stored root first).
struct JointInfo {
  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;            // index into RobotModel::links()
  int child_link = -1;             // = k + 1
  Iso3 origin = Iso3::Identity();  // T_parent_child at zero joint position
  Vec3 axis = Vec3::UnitZ();       // unit axis in the child frame (unused for fixed joints)
  JointLimits limits;
  int actuated = -1;        // index in joints.hpp order (0..28), or −1
  int master = -1;          // actuated index that drives this joint (itself if actuated), −1 if fixed
  double multiplier = 0.0;  // q_joint = multiplier * q[master] + offset (1 for actuated joints)
  double offset = 0.0;      // rad (m)
  bool isMovable() const noexcept { return type != JointType::fixed; }
  bool isMimic() const noexcept { return isMovable() && actuated < 0; }
};

/// A primitive collision shape attached to a link (URDF <collision>).
struct CollisionShape {
  enum class Type { box, cylinder, sphere };
  Type type = Type::sphere;
  // box: x, y, z side lengths; cylinder: radius, length (along local z), 0; sphere: radius, 0, 0 (m)
  Vec3 size = Vec3::Zero();
  Iso3 origin = Iso3::Identity();  // T_link_shape
};

struct LinkInfo {
  std::string name;
  int parent_joint = -1;        // joint whose child this is (−1 for the root)
  int parent_link = -1;         // −1 for the root
  double mass = 0.0;            // kg, ≥ 0
  Vec3 com = Vec3::Zero();      // centre of mass in the link frame (m)
  Mat3 inertia = Mat3::Zero();  // rotational inertia about the COM, in link axes (kg m²)
  std::vector<CollisionShape> collisions;
};

/// A serial chain from a base link to a tip link (e.g. torso → {H}).
struct Chain {
  std::string name;
  int base_link = -1;
  int tip_link = -1;
  std::vector<int> model_joints;  // movable joints from base to tip (indices into joints())
  std::vector<int> actuated;      // their actuated indices (joints.hpp order)
};

/// Named chains every Domo model has.
inline constexpr std::string_view kRightArmChain = "right_arm";                 // torso → right_hand {H}
inline constexpr std::string_view kLeftArmChain = "left_arm";                   // torso → left_hand {H}
inline constexpr std::string_view kHeadRightCameraChain = "head_right_camera";  // torso → right_camera {C}
inline constexpr std::string_view kHeadLeftCameraChain = "head_left_camera";    // torso → left_camera {C}

struct RobotModelOptions {
  CableCouplingParams cable_coupling;  // elbow–wrist cable coupling, thesis §4.3.1
  Vec3 gravity{0.0, 0.0, -9.81};       // gravity in {W} (m/s²); {W} is z up
};

class RobotModel {
 public:
  /// Loads and validates a URDF file. Throws ModelError naming the file and the element; a file
  /// larger than UrdfLimits::max_bytes is refused before it is read.
  static RobotModel fromFile(const std::string& path, const RobotModelOptions& options = {});
  /// Loads from URDF text; source_name is used in error messages in place of a file name. Text
  /// larger than UrdfLimits::max_bytes or nested deeper than UrdfLimits::max_depth is refused
  /// before parsing; every number must be finite and within UrdfLimits; inertias must be positive
  /// semi-definite and satisfy the triangle inequality of principal moments.
  static RobotModel fromString(const std::string& urdf_xml, const std::string& source_name = "<string>",
                               const RobotModelOptions& options = {});
  /// data/domo.urdf, located with domo::dataPath().
  static RobotModel loadDefault(const RobotModelOptions& options = {});

  const std::string& name() const noexcept { return name_; }
  const std::string& source() const noexcept { return source_; }
  std::size_t actuatedCount() const noexcept { return kJointCount; }  ///< 29
  const std::vector<LinkInfo>& links() const noexcept { return links_; }
  const std::vector<JointInfo>& joints() const noexcept { return joints_; }
  const LinkInfo& link(int i) const { return links_.at(static_cast<std::size_t>(i)); }
  const JointInfo& joint(int k) const { return joints_.at(static_cast<std::size_t>(k)); }

  /// Index of a link / URDF joint by name; throws std::out_of_range naming it when absent.
  int linkIndex(std::string_view name) const;
  int jointIndex(std::string_view name) const;
  bool hasLink(std::string_view name) const noexcept;
  /// URDF joint index of actuated joint j.
  int modelJoint(Joint j) const noexcept { return actuated_to_model_[index(j)]; }

  /// Movable joints between the root and link i, root first (what moves link i).
  const std::vector<int>& supportJoints(int link) const { return support_.at(static_cast<std::size_t>(link)); }
  /// True if link a is link d or one of its ancestors.
  bool isAncestor(int a, int d) const noexcept;

  /// Named chains (kRightArmChain, ...). Throws std::out_of_range listing the known chains.
  const Chain& chain(std::string_view name) const;
  const std::vector<Chain>& chains() const noexcept { return chains_; }
  const Chain& armChain(Side s) const { return chain(s == Side::right ? kRightArmChain : kLeftArmChain); }

  /// Actuated joint limits in joints.hpp order.
  const VecX& lowerLimits() const noexcept { return lower_; }
  const VecX& upperLimits() const noexcept { return upper_; }
  const VecX& velocityLimits() const noexcept { return velocity_; }
  const VecX& effortLimits() const noexcept { return effort_; }

  const Vec3& gravity() const noexcept { return gravity_; }
  /// Elbow–wrist cable coupling of both arms (thesis §4.3.1).
  const CableCoupling& cableCoupling() const noexcept { return coupling_; }
  double totalMass() const noexcept;

 private:
  RobotModel() = default;
  friend struct RobotModelBuilder;

  std::string name_;
  std::string source_;
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
  std::vector<std::vector<int>> support_;
  std::vector<int> actuated_to_model_;
  std::vector<Chain> chains_;
  VecX lower_, upper_, velocity_, effort_;
  Vec3 gravity_{0.0, 0.0, -9.81};
  CableCoupling coupling_;
};

}  // namespace domo::body

#pragma once
// The compiled MuJoCo world (internal to domo::sim): model and data, the ids of everything the
// simulation addresses by name, and small helpers over mjModel/mjData. MuJoCo headers stay here
// and in the .cpp files of src/sim/.
#include <array>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <mujoco/mujoco.h>

#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"
#include "scene_builder.hpp"

namespace domo::sim::detail {

/// Installs mju_user_warning / mju_user_error handlers once per process: warnings are counted and
/// the last one kept (no MUJOCO_LOG.TXT), errors throw std::runtime_error.
void installMujocoHandlers();
/// Number of MuJoCo warnings seen so far in this process, and the last message.
std::size_t mujocoWarningCount() noexcept;
std::string lastMujocoWarning();

/// Writes a pose as MuJoCo stores it (a freejoint's qpos, a weld's relative pose): the position,
/// then the unit quaternion w x y z — 7 numbers.
inline void writePose(const Iso3& T, mjtNum* out) noexcept {
  const Quat q(T.rotation());
  out[0] = T.translation().x();
  out[1] = T.translation().y();
  out[2] = T.translation().z();
  out[3] = q.w();
  out[4] = q.x();
  out[5] = q.y();
  out[6] = q.z();
}

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

struct ObjectIds {
  std::string name;
  int body = -1;
  int qpos = -1;                             // freejoint qpos address (7: position, quaternion w x y z)
  int dof = -1;                              // freejoint dof address (6)
  std::array<int, 2> person_grip{{-1, -1}};  // weld ids (person right, left hand)
  std::array<int, 2> palm_fix{{-1, -1}};     // weld ids (robot right, left palm)
  int first_geom = -1, geom_count = 0;
  ObjectSpec spec;
};

class World {
 public:
  World(const body::RobotModel& robot, const Scenario& scenario, const SimParams& params);
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  mjModel* m() const noexcept { return model_.get(); }
  mjData* d() const noexcept { return data_.get(); }
  const std::string& xml() const noexcept { return xml_; }

  int body(const std::string& name) const;  // throws std::out_of_range naming it
  int geom(const std::string& name) const;
  int camera(const std::string& name) const;
  int bodyOrMinus1(const std::string& name) const noexcept;

  // The 29 actuated joints (joints.hpp order) and every URDF movable joint.
  const std::array<int, body::kJointCount>& jointQpos() const noexcept { return joint_qpos_; }
  const std::array<int, body::kJointCount>& jointDof() const noexcept { return joint_dof_; }

  const std::vector<ObjectIds>& objects() const noexcept { return objects_; }
  const ObjectIds* object(const std::string& name) const noexcept;
  /// The same, throwing std::out_of_range naming it for an unknown object.
  const ObjectIds& objectNamed(const std::string& name) const;
  int personBody(const std::string& name) const noexcept { return bodyOrMinus1(name); }
  int mocapOf(int body) const noexcept { return body >= 0 ? m()->body_mocapid[body] : -1; }
  int palmBody(int side) const noexcept { return palm_body_[static_cast<std::size_t>(side)]; }
  int forearmBody(int side) const noexcept { return forearm_body_[static_cast<std::size_t>(side)]; }
  int handFrameBody(int side) const noexcept { return hand_body_[static_cast<std::size_t>(side)]; }
  /// Where a cylinder of radius r sits in a power grasp, in the palm link's frame: against the palm
  /// face, between the thumb (finger 0) and the two fingers, from the URDF's finger joint origins.
  Vec3 graspPointInPalm(int side, double radius) const noexcept {
    const GraspGeometry& g = grasp_[static_cast<std::size_t>(side)];
    return Vec3(0.0, g.palm_face + radius + 0.004, g.height);
  }
  /// Is geom g part of the robot's hand `side` (palm or finger)?
  bool isHandGeom(int side, int g) const noexcept;
  /// The total contact force [N, {W}] that the robot's hand `side` (palm and fingers) exerts on
  /// `body`, from the contacts of the last step (mj_contactForce).
  Vec3 handContactForceOn(int side, int body) const noexcept;

  /// Pose of a body in {W} (the MuJoCo world frame is {W}).
  Iso3 bodyPose(int body) const noexcept;
  /// Pose in {W} of the camera a MuJoCo camera renders from, as {C} (z along the optical axis, y
  /// down), at the last mj_forward / mj_step.
  Iso3 cameraPose(int camera) const noexcept;
  /// The calibration error drawn from SimParams::calibration (applied to the eye cameras here and
  /// to the measured head angles by the physics stage).
  const CalibrationDraw& calibration() const noexcept { return calibration_; }
  /// Applies force f [N] at point p [m, {W}] of a body through xfrc_applied (added to what is
  /// there); nothing for body < 0.
  void addForce(int body, const Vec3& f, const Vec3& p) noexcept;
  /// Writes the current relative pose body1→body2 into a weld and activates it (no snap: docs/sim.md, "Measured settings").
  void activateWeld(int eq) noexcept;
  void deactivateWeld(int eq) noexcept;
  bool weldActive(int eq) const noexcept { return eq >= 0 && m()->eq_active[eq] != 0; }
  /// Resets every weld to inactive (eq_active lives in mjModel in 2.2.2 and survives mj_resetData).
  void resetWelds() noexcept;

 private:
  CalibrationDraw calibration_;
  std::string xml_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::array<int, body::kJointCount> joint_qpos_{};
  std::array<int, body::kJointCount> joint_dof_{};
  std::vector<ObjectIds> objects_;
  std::array<int, 2> palm_body_{{-1, -1}};
  std::array<int, 2> forearm_body_{{-1, -1}};
  std::array<int, 2> hand_body_{{-1, -1}};
  std::vector<std::array<bool, 2>> hand_geom_;  // per geom: belongs to right / left hand
  struct GraspGeometry {
    double palm_face = 0.015;  // [m] palm-link y of the palm surface (finger 0 stands on it)
    double height = -0.072;    // [m] palm-link z of a grasped cylinder's axis
  };
  std::array<GraspGeometry, 2> grasp_{};
};

}  // namespace domo::sim::detail

#pragma once
// Generates the MuJoCo model (MJCF text) of the simulated Domo and its world: the robot from the
// RobotModel loaded from data/domo.urdf (the one source of kinematics, masses and limits), plus
// the scene template parts that the URDF does not describe (contact parameters, cameras,
// couplings, the world of a Scenario and the person's mocap bodies). Internal to domo::sim.
#include <string>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/sim/calibration.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"

namespace domo::sim::detail {

/// A texture declared as a flat placeholder in the MJCF and filled with generated pixels after
/// compilation (overwrite tex_rgb before the render context exists).
struct TextureFill {
  enum class Kind { face, skin, clutter_wall, wood, floor };
  std::string name;
  Kind kind = Kind::clutter_wall;
  int width = 0;
  int height = 0;
  std::uint64_t seed = 0;
};

struct SceneDescription {
  std::string xml;                    // the MJCF document
  std::vector<TextureFill> textures;  // textures to fill after compiling
};

/// Builds the MJCF for a robot model and a scenario, the eye cameras placed and focused as
/// `calibration` says. Throws std::invalid_argument for a robot model that cannot be expressed
/// (e.g. a movable link without mass).
SceneDescription buildScene(const body::RobotModel& robot, const Scenario& scenario, const SimParams& params,
                            const CalibrationDraw& calibration);

// Names shared between the builder and the runtime.
inline constexpr const char* kPersonRoot = "person";
inline constexpr const char* kPersonHand[2] = {"person_right_hand", "person_left_hand"};
inline constexpr const char* kPersonUpperArm[2] = {"person_right_upper_arm", "person_left_upper_arm"};
inline constexpr const char* kPersonForearm[2] = {"person_right_forearm", "person_left_forearm"};
inline constexpr const char* kShelfBody = "shelf";
inline constexpr const char* kExternalCamera = "external";
inline constexpr const char* kEyeCamera[2] = {"right_eye_camera", "left_eye_camera"};
/// Weld from a person's hand (0 right, 1 left) to an object.
std::string personGripName(int hand, const std::string& object);
/// Weld from a robot palm (0 right, 1 left) to an object (test fixtures).
std::string palmFixName(int side, const std::string& object);

}  // namespace domo::sim::detail

#pragma once
// Scenarios for the simulated Domo (docs/sim.md "Scenario format"): the world around the robot
// (table, shelf with two green fiducials, the everyday objects of the thesis, a cluttered textured
// background, day or night lighting), the scripted collaborator (SimPerson) and, optionally, a
// scripted robot motion for demonstrations. Scenarios are JSON files (nlohmann-json); loading
// validates every key and throws ScenarioError naming the file, the key and the reason.
//
// Frames: every position is in {W}, the robot's torso base frame of data/domo.urdf (x forward,
// y left, z up). The floor is at z = −robot.base_height.
#include <cstddef>
#include <cstdint>
#include <map>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "domo/core/types.hpp"

namespace domo::sim {

/// Thrown for a bad scenario: what() is "<file>: <key>: <reason>".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key, std::string reason);
  const std::string& file() const noexcept { return file_; }      ///< file path or source name
  const std::string& key() const noexcept { return key_; }        ///< JSON path, e.g. "objects[2].diameter"
  const std::string& reason() const noexcept { return reason_; }  ///< what was wrong

 private:
  std::string file_, key_, reason_;
};

/// The everyday objects of the thesis (§7.5, §8.3, §9.5, §10.2-10.4).
enum class ObjectKind {
  bottle,        // cylinder; thesis bottles 40-75 mm diameter, 100-200 mm long
  paper_cup,     // tapered open cup
  bowl,          // wide open container
  mug,           // coffee mug with a handle
  jar,           // glass jar, open top
  mixing_spoon,  // long wooden spoon
  small_spoon,   // teaspoon
  paint_brush,   // handle, ferrule and bristles
  paint_roller,  // handle, frame and roller
  hose,          // a hose bent by about 60 degrees
  box,           // a box for bimanual fixturing (§10.2)
  cracker_box,   // a cereal/cracker box
};

/// Name used in scenario files ("bottle", "paper_cup", ...).
std::string toString(ObjectKind kind);
/// Parses a kind name; nullopt for an unknown name.
std::optional<ObjectKind> objectKindFromString(const std::string& name);
/// True for the containers with a real opening (cup, bowl, mug, jar).
bool isContainer(ObjectKind kind) noexcept;

/// One free object. Dimensions not given in the file take the kind's defaults (objectDefaults()).
struct ObjectSpec {
  std::string name;  // unique name (MuJoCo body name)
  ObjectKind kind = ObjectKind::bottle;
  Vec3 position = Vec3::Zero();       // [m] initial position of the object frame in {W}
  Vec3 rpy = Vec3::Zero();            // [rad] initial roll, pitch, yaw (extrinsic x, y, z)
  double diameter = 0.06;             // [m] bottle/container outer diameter (top for a cup); handle diameter for tools
  double length = 0.18;               // [m] bottle/tool length; container height
  Vec3 size = Vec3(0.3, 0.22, 0.16);  // [m] box extents x, y, z (box, cracker_box)
  double bend = 60.0;                 // [deg] hose: the angle between its two segments' axes (0: straight)
  double mass = 0.3;                  // [kg] total mass
  double friction = 0.7;              // [-] sliding friction coefficient of its surface
  Vec3 color = Vec3(0.2, 0.5, 0.8);   // RGB in [0, 1]
  std::string held_by;                // "" (free), "person_right" or "person_left": starts in the person's hand
};

/// The kind's default dimensions, mass, friction and colour (position and name left empty).
ObjectSpec objectDefaults(ObjectKind kind);

/// A static coloured sphere (no collision): a calibration target or a visual landmark.
struct MarkerSpec {
  std::string name;
  Vec3 position = Vec3::Zero();      // [m] centre in {W}
  double radius = 0.01;              // [m]
  Vec3 color = Vec3(1.0, 0.0, 0.0);  // RGB
};

struct TableSpec {
  bool enabled = true;
  // [m] centre of the table top surface in {W} (near edge clear of the swinging arms)
  Vec3 position = Vec3(0.8, 0.0, -0.15);
  Vec2 size = Vec2(0.6, 1.4);           // [m] top extent along x and y
  double friction = 0.6;                // [-]
  Vec3 color = Vec3(0.55, 0.38, 0.22);  // RGB of the top
};

/// A movement of the shelf during the run (the robot must re-detect it, §10.4).
struct ShelfMove {
  double time = 0.0;      // [s] when the move starts
  Vec3 position;          // [m] new position of the leading-edge centre
  double duration = 1.0;  // [s] the move is linear over this time
};

/// A shelf board with two green fiducial stickers on its leading edge (§7.4 ShelfDetect).
struct ShelfSpec {
  bool enabled = true;
  Vec3 position = Vec3(0.45, 0.45, 0.08);  // [m] centre of the top of the leading edge in {W}
  double yaw = -0.6;   // [rad] heading of the board's inward normal (board extends from the edge along this heading)
  double width = 0.5;  // [m] along the leading edge
  double depth = 0.3;  // [m] from the leading edge back
  double thickness = 0.02;                      // [m] board thickness
  double fiducial_spacing = 0.3;                // [m] between the two sticker centres along the edge
  double fiducial_size = 0.03;                  // [m] square sticker side
  Vec3 fiducial_color = Vec3(0.1, 0.85, 0.15);  // RGB of the stickers (saturated green)
  Vec3 color = Vec3(0.85, 0.85, 0.8);           // RGB of the board
  std::vector<ShelfMove> moves;                 // scripted moves, sorted by time
};

enum class LightingPreset { day, night };

struct LightingSpec {
  LightingPreset preset = LightingPreset::day;
  double intensity = 1.0;  // [-] scales the preset's light levels
};

struct BackgroundSpec {
  bool clutter = true;         // cluttered, textured walls (books, posters, shelves)
  std::uint64_t seed = 1;      // texture seed
  double wall_distance = 2.2;  // [m] front wall distance from the robot along x
};

/// The external viewpoint camera (videos, documentation images).
struct ViewSpec {
  Vec3 position = Vec3(-0.85, -1.25, 0.85);  // [m] camera position in {W}
  Vec3 target = Vec3(0.55, 0.1, 0.05);       // [m] the point it looks at
  double fovy_deg = 55.0;                    // [deg] vertical field of view
};

/// One step of a scripted person. Steps run in order; a step starts at max(end of the previous
/// step, at). Which fields matter depends on the action (docs/sim.md lists them).
struct PersonAction {
  enum class Type {
    wait,             // duration
    move_to,          // position (feet, {W}), yaw, duration
    wander,           // area_min/area_max, duration: seeded random walk
    wave,             // hand, duration, frequency
    say,              // text
    hand_over,        // object, hand, orientation_error_deg, timeout: into the robot's open, extended, still hand
    take_back,        // object, hand, timeout: when the robot offers it
    push_arm,         // side, force, duration: push the robot's forearm
    grab_arm,         // side, duration, stiffness: hold the robot's wrist where it is
    pull_object,      // object, hand, force, duration: pull an object the robot holds (box)
    displace_object,  // object, hand, distance, stiffness, duration: move a held object toward themselves, then let go
    take_away,        // object, hand: take an object out of the robot's hand or off the table
    pick_up,          // object, hand: take an object into the person's hand
    present,          // hand, position, duration: hold the hand (and any object in it) at a point
    retract,          // hand, duration: bring the hand back to the side
    wait_held,        // object, timeout: wait until the robot's hands hold the object (the person watches)
    wait_released,    // object, timeout: wait until no robot hand touches the object
  };
  Type type = Type::wait;
  std::optional<double> at;            // [s] earliest start time
  double duration = 1.0;               // [s]
  std::string text;                    // say
  std::string object;                  // object name
  std::string hand = "right";          // the person's hand: "right" or "left"
  std::string side = "right";          // the robot's arm: "right" or "left"
  Vec3 position = Vec3::Zero();        // [m] target position in {W}
  double yaw = 0.0;                    // [rad] facing direction of the person (0 faces −x, toward the robot)
  Vec3 area_min = Vec3::Zero();        // [m] wander area corner (feet, {W})
  Vec3 area_max = Vec3::Zero();        // [m]
  double frequency = 1.5;              // [Hz] wave frequency
  double force = 15.0;                 // [N] push/pull force
  double stiffness = 300.0;            // [N/m] grab spring; displace_object's grip
  double distance = 0.15;              // [m] displace_object: how far the object is moved toward the person
  double orientation_error_deg = 9.0;  // [deg] std. dev. of the handed object's orientation error (§8.3.1: about 9°)
  // [deg] hand_over: present the object with exactly this orientation error (about a seeded random axis
  // perpendicular to its axis) instead of drawing it from N(0, orientation_error_deg)
  std::optional<double> presentation_error_deg;
  // hand_over: the person presses the object into the palm with a peak force drawn from this range
  // [N], reached over a rise time drawn from press_time [s], then keeps supporting it with
  // support_force [N] until the fingers close; take_back: pulls with a peak force drawn from
  // pull_force [N] over a rise time drawn from press_time until the hand opens (docs/sim.md)
  std::array<double, 2> press_force{{2.0, 8.0}};
  std::array<double, 2> press_time{{0.2, 0.6}};
  double support_force = 1.0;
  std::array<double, 2> pull_force{{3.0, 8.0}};
  double timeout = 15.0;  // [s] how long to wait for the robot
};

std::string toString(PersonAction::Type t);

struct PersonSpec {
  bool enabled = true;
  Vec3 position = Vec3(1.0, 0.0, 0.0);  // [m] feet position x, y in {W} (z is ignored: the person stands on the floor)
  double yaw = 0.0;                     // [rad] 0 = facing the robot (−x)
  double height = 1.72;                 // [m] standing height
  double head_width = 0.17;             // [m]
  Vec3 skin_rgb = Vec3(0.80, 0.59, 0.47);  // RGB base skin tone; the textures add tone variation
  Vec3 shirt_rgb = Vec3(0.25, 0.3, 0.55);
  Vec3 hair_rgb = Vec3(0.18, 0.13, 0.10);
  double speech_noise_db = 30.0;  // [dB] SNR of the microphone noise floor added to spoken audio
  std::vector<PersonAction> script;
};

/// A scripted motion of the robot for demonstrations (used when no skill drives it).
struct RobotAction {
  enum class Type {
    posture,     // joints (name → angle), stiffness, duration: minimum-jerk move in joint space
    hand,        // side, grip ("open" | "close"), torque
    wait,        // duration
    wait_grasp,  // side, timeout: until an object is between the fingers, then continue
    look_at,     // position: point the head and eyes at a world point
  };
  Type type = Type::wait;
  std::optional<double> at;              // [s] earliest start
  double duration = 1.0;                 // [s]
  std::map<std::string, double> joints;  // posture targets [rad] by joint name (joints.hpp)
  double stiffness = 0.6;                // Kps in [0, 1]
  std::string side = "right";
  std::string grip = "open";
  double torque = 0.3;           // [N m] grip bias torque per finger
  double timeout = 10.0;         // [s]
  Vec3 position = Vec3::Zero();  // look_at target in {W}
};

std::string toString(RobotAction::Type t);

struct RobotSpec {
  double base_height = 0.9;                       // [m] height of the torso base {W} above the floor
  std::map<std::string, double> initial_posture;  // joint name → angle [rad]; others 0
  std::vector<RobotAction> script;                // optional scripted motion
};

struct Scenario {
  std::string name = "empty";
  std::string source = "<defaults>";  // file path or source name
  std::uint64_t seed = 1;             // master seed: person behaviours, textures, noise
  double duration = 10.0;             // [s] default run length for tools
  RobotSpec robot;
  TableSpec table;
  ShelfSpec shelf;
  std::vector<ObjectSpec> objects;
  std::vector<MarkerSpec> markers;
  PersonSpec person;
  LightingSpec lighting;
  BackgroundSpec background;
  ViewSpec external_view;

  const ObjectSpec* findObject(const std::string& name) const noexcept;
};

/// Scenario files (and texts) larger than this are refused before parsing.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{16} << 20;

/// Loads and validates a scenario file. Throws ScenarioError("<path>", key, reason) and nothing
/// else for any content: malformed JSON and numbers no double holds (1e400) name the key where
/// they occur (docs/reliability.md).
Scenario loadScenario(const std::string& path);
/// Parses scenario JSON text; source_name is used in errors in place of a file name.
Scenario parseScenario(const std::string& json_text, const std::string& source_name = "<string>");
/// Checks cross-references and ranges (object names unique, script objects exist, ...).
/// Throws ScenarioError. Called by loadScenario/parseScenario; call it after editing a Scenario in code.
void validate(const Scenario& scenario);

/// A scenario with only the robot (no table, shelf, objects or person), plain background.
Scenario emptyScenario();

}  // namespace domo::sim

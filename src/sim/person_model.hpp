#pragma once
// The person's behaviours (internal to domo::sim; public facade: domo/sim/sim_person.hpp). Mocap
// bodies for the body, the hands and the arm segments; welds carry objects; forces push and pull.
// update() runs at the physics rate and does not allocate.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "domo/actuation/joint_controller.hpp"
#include "domo/core/random.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"
#include "world.hpp"

namespace domo::sim::detail {

/// Minimum-jerk interpolation s(τ) in [0, 1] for τ in [0, 1].
inline double minimumJerk(double tau) noexcept {
  const double t = tau < 0 ? 0 : (tau > 1 ? 1 : tau);
  return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}

struct SpokenEvent {
  double time = 0.0;
  int text_index = -1;  // index into PersonModel::texts_
};

class PersonModel {
 public:
  PersonModel(World& world, const Scenario& scenario, std::uint64_t seed);

  /// Setup-time: add a behaviour (texts and audio are prepared here).
  void enqueue(const PersonAction& a);
  void clear();

  /// One physics step at time t [s] (before mj_step). Sets mocap poses, welds and forces.
  void update(double t, double dt, const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept;

  bool idle() const noexcept { return current_ >= actions_.size(); }
  int currentIndex() const noexcept { return idle() ? -1 : static_cast<int>(current_); }
  std::string currentName() const;
  int finished() const noexcept { return finished_; }
  int failed() const noexcept { return failed_; }

  Vec3 headPosition() const noexcept;
  Vec3 faceNormal() const noexcept { return forward_; }
  double headWidth() const noexcept { return spec_.head_width; }
  Vec3 handPosition(int h) const noexcept { return hand_pos_[static_cast<std::size_t>(h)]; }
  Vec3 feet() const noexcept { return feet_; }
  int holdingObject(int h) const noexcept { return held_[static_cast<std::size_t>(h)]; }
  const std::string& objectName(int i) const { return world_.objects()[static_cast<std::size_t>(i)].name; }
  double lastHandOverError() const noexcept { return last_error_; }
  /// The peak force [N] drawn for the last press (hand_over) or pull (take_back), and the largest
  /// force the hand measured through the object (for scoring).
  double lastPressPeak() const noexcept { return press_peak_; }
  double lastPressMeasured() const noexcept { return press_measured_max_; }

  /// Spoken events: a ring of the last 64 (no allocation in update()); event i is valid for
  /// spokenTotal() − 64 <= i < spokenTotal().
  std::size_t spokenTotal() const noexcept { return spoken_total_; }
  const SpokenEvent& spoken(std::size_t i) const noexcept { return spoken_[i % spoken_.size()]; }
  const std::string& text(int i) const { return texts_[static_cast<std::size_t>(i)]; }
  /// Audio for each text (16 kHz), filled by the owner when speech audio is enabled.
  std::vector<std::vector<std::int16_t>>& audio() noexcept { return audio_; }
  const std::vector<std::int16_t>* audioFor(int text_index) const noexcept;

  /// The owner sets this to synthesise audio for new texts at enqueue time.
  std::vector<std::int16_t> (*synthesise)(const std::string& text, void* ctx) = nullptr;
  void* synth_ctx = nullptr;

 private:
  enum class Phase { start, approach, present, press, wait_robot, release, retract, done };

  void startAction(double t) noexcept;
  void finishAction(double t, bool ok) noexcept;
  void stepAction(double t, double dt, const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept;
  void placeBody(double t) noexcept;
  void setHandTarget(int h, const Vec3& p, const Quat& q) noexcept;
  void updateArms() noexcept;
  void restPose(int h, Vec3& p, Quat& q) const noexcept;
  Vec3 shoulder(int h) const noexcept;
  bool robotHandReady(int side, double t, const actuation::JointArray<actuation::JointMeasurement>& joints) noexcept;
  bool robotGrasping(int side, int object,
                     const actuation::JointArray<actuation::JointMeasurement>& joints) const noexcept;
  bool fingersOpen(int side, const actuation::JointArray<actuation::JointMeasurement>& joints) const noexcept;
  int objectIndex(const std::string& name) const noexcept;
  int handIndex(const std::string& name) const noexcept { return name == "left" ? 1 : 0; }
  int sideIndex(const std::string& name) const noexcept { return name == "left" ? 1 : 0; }
  void grip(int h, int object) noexcept;
  void releaseGrip(int h) noexcept;
  /// Hand pose that puts the held object at T_W_O (using the weld's relative pose).
  void handForObjectPose(int h, const Iso3& T_W_O, Vec3& p, Quat& q) const noexcept;
  /// Draws the press (or pull) profile of action a: peak force and rise time.
  void drawPress(const PersonAction& a, bool pull, double t) noexcept;

  World& world_;
  // Mocap bodies, looked up once (no string construction in update()).
  int root_body_ = -1;
  std::array<int, 2> hand_body_{{-1, -1}}, upper_body_{{-1, -1}}, fore_body_{{-1, -1}};
  PersonSpec spec_;
  Rng rng_;
  double floor_z_ = 0.0;
  std::vector<PersonAction> actions_;
  std::vector<int> action_text_;  // text index per action (say), −1 otherwise
  std::vector<std::string> texts_;
  std::vector<std::vector<std::int16_t>> audio_;
  std::size_t current_ = 0;
  bool started_ = false;
  double action_start_ = 0.0;
  Phase phase_ = Phase::start;
  double phase_start_ = 0.0;
  int finished_ = 0, failed_ = 0;

  // Body.
  Vec3 feet_ = Vec3::Zero();
  double heading_offset_ = 0.0;  // yaw relative to facing the robot
  Vec3 forward_ = -Vec3::UnitX();
  Vec3 move_from_ = Vec3::Zero(), move_to_ = Vec3::Zero();
  double yaw_from_ = 0.0, yaw_to_ = 0.0;
  // Hands.
  std::array<Vec3, 2> hand_pos_{};
  std::array<Quat, 2> hand_quat_{};
  std::array<Vec3, 2> from_pos_{};
  std::array<Quat, 2> from_quat_{};
  std::array<Vec3, 2> to_pos_{};
  std::array<Quat, 2> to_quat_{};
  std::array<int, 2> held_{{-1, -1}};
  std::array<int, 2> grip_eq_{{-1, -1}};
  // Interaction.
  int target_object_ = -1;
  int target_side_ = 0;
  double still_since_ = -1.0;
  Iso3 target_pose_ = Iso3::Identity();
  Quat error_rotation_ = Quat::Identity();
  double last_error_ = 0.0;
  Vec3 anchor_ = Vec3::Zero();  // grab anchor in {W}
  Vec3 anchor_local_ = Vec3::Zero();
  int force_body_ = -1;
  // Press and pull (hand_over, take_back).
  double press_peak_ = 0.0, press_rise_ = 0.3, press_offset_ = 0.0, press_measured_max_ = 0.0;
  double press_cycle_start_ = 0.0;  // [s] start of the current press or tug
  double press_felt_ = 0.0;         // [N] the pressing force felt, low-passed
  Vec3 press_dir_ = Vec3::UnitX();  // into the palm (hand_over) or toward the person (take_back)
  // Wander.
  double wander_next_ = 0.0;
  // Events.
  std::array<SpokenEvent, 64> spoken_{};
  std::size_t spoken_total_ = 0;
};

}  // namespace domo::sim::detail

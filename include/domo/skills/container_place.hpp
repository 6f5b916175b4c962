#pragma once
// ContainerPlace (thesis §10.3.1, Fig. 10-11, Fig. 10-12): sets a grasped container down on a table and
// localises its opening, to assist ContainerInsert.
//
//   Ready         Activate AssistedGrasp and wait for GraspDetect to signal a grasp.
//   Compensatory  Using CompliantLower and low arm stiffness, lower the object down onto a table,
//                 allowing it to align with the surface.
//   Precondition  Using WatchHand, direct the eye gaze near to the container opening.
//   Detect        Using InterestRegions, visually detect the container opening near the location
//                 predicted by TipPriors. Using TipEstimate, compute the likely opening location in the
//                 hand frame.
//
// Ours (docs/containers.md): Ready waits for GraspDetect (the grasp is the caller's: AssistedGrasp or a
// fixture); Compensatory = CompliantLower (its arm stiffness low, CompliantLowerModuleParams) until
// ContactDetect (tared at the start) or a stall, then PostureMove holds the measured posture — the
// container stays held on the table ("the table is used as a stable support during insertion"); Precondition
// = WatchHand on the prior x_q of the opening in {H} until centred (or centre_timeout); Detect =
// OpeningDetector's sightings (outside the tick) near x_q through the measured arm, min_sightings
// agreeing ones make the opening, published in {H} on "ContainerPlace.<side>.Opening" (ObjectTip: its
// centre, radius = the prior's) and in {W} by opening(); Control/Success hold for hold_time; with
// `release` the hand then opens (GraspRelease) and the skill ends once GraspDetect is off. No contact
// within max_descent fails (no_surface), no opening within look_timeout fails (no_opening). Activation:
// raised on the arm's task arbitrator. Ticks never allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/opening_percepts.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

struct ContainerPlaceModules {
  ArmPrimitives arm;  // holds the container
  PostureMove& move;  // holds the arm once the container stands
  CompliantLowerModule& lower;
  WatchHand& watch;  // watching this arm
  LatestValue<OpeningSighting>& openings;
  LatestValue<OpeningPrior>& search;
};

struct ContainerPlaceParams {
  double task_priority = 1.0;
  double move_boost = 3.0;
  double lower_boost = 3.0;
  double watch_boost = 2.0;
  double grasp_boost = 2.0;
  double release_boost = 3.0;
  Vec3 opening_H = Vec3(0.05, 0.0, 0.05);  // x_q: the opening's centre in {H} (TipPriors' prediction; the caller's)
  double opening_radius = 0.04;            // m
  int min_sightings = 3;                   // agreeing sightings make the opening (ours)
  double agree = 0.025;                    // m: sightings this close to their running mean agree (ours)
  double opening_gain = 0.3;               // weight of a new agreeing sighting in the running mean (ours)
  double sighting_age = 0.5;               // s (ours)
  double settle_time = 0.3;                // s: contact ignored before; centred this long (ours)
  double lower_timeout = 8.0;              // s (ours)
  double centre_timeout = 3.0;             // s: the gaze not centred by then: detect anyway (ours)
  double look_timeout = 4.0;               // s (ours)
  double stall_speed = 0.01;               // m/s: the hand slower than this ... (ours, as SurfacePlace)
  double stall_time = 0.3;                 // s: ... this long counts as a contact (ours)
  double align_time = 0.3;       // s CompliantLower keeps pressing after the contact: the container aligns (ours)
  double hold_time = 0.5;        // s (ours)
  double grasp_grace = 0.3;      // s (as TipUse)
  bool release = false;          // open the hand at the end (the thesis keeps holding)
  double release_timeout = 3.0;  // s (ours)
  slate::ManualSkillParams skill{};
  void validate() const;
};

enum class ContainerPlaceOutcome : std::uint8_t { none, placed, no_surface, no_opening, timeout };
const char* toString(ContainerPlaceOutcome o) noexcept;

class ContainerPlace final : public slate::ManualSkill {
 public:
  ContainerPlace(slate::Process& p, const ContainerPlaceModules& modules, const ContainerPlaceParams& params = {});

  /// The opening in {H} ("ContainerPlace.<side>.Opening").
  slate::Wire<ObjectTip>& output() noexcept { return *out_wire_; }
  ContainerPlaceOutcome outcome() const noexcept { return outcome_; }
  bool openingFound() const noexcept { return found_; }
  const Vec3& opening() const noexcept { return opening_W_; }  // {W}
  const ObjectTip& openingH() const noexcept { return out_; }
  double contactTime() const noexcept { return contact_time_; }
  double descent() const noexcept { return descent_; }
  const ContainerPlaceParams& params() const noexcept { return params_; }

 protected:
  bool activated() override;
  bool ready() override;
  slate::StageResult compensatory() override;
  slate::StageResult precondition() override;
  slate::StageResult detect() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

 private:
  Iso3 handPose() const noexcept;
  void hold() noexcept;
  void requestTare() noexcept;

  ContainerPlaceModules m_;
  ContainerPlaceParams params_;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<ContactState> contact_;
  slate::Reader<std::uint32_t> tare_now_;
  slate::Writer<std::uint32_t> tare_;
  slate::Reader<CompliantLowerStatus> lower_status_;
  slate::Reader<WatchHandStatus> watch_status_;
  slate::Reader<MotorStatus> release_status_;
  slate::Writer<PostureGoal> move_goal_;
  slate::Writer<Stamped<Vec3>> watch_point_;
  slate::Wire<ObjectTip>* out_wire_ = nullptr;
  slate::Writer<ObjectTip> out_w_;
  slate::Raise move_raise_, lower_raise_, watch_raise_, grasp_raise_, release_raise_;
  PostureGoal posture_{};
  OpeningPrior search_{};
  ObjectTip out_;
  Vec3 opening_W_ = Vec3::Zero();
  Vec3 candidate_W_ = Vec3::Zero();
  int agreeing_ = 0;
  std::int64_t last_frame_ = -1;
  std::uint32_t requested_tare_ = 0;
  ContainerPlaceOutcome outcome_ = ContainerPlaceOutcome::none;
  double contact_time_ = -1.0;
  double descent_ = 0.0;
  double grasped_at_ = -1.0;
  double since_ = -1.0;
  double stall_since_ = -1.0;
  double contact_since_ = -1.0;
  bool released_ = false;
  bool found_ = false;
  bool finished_ = false;
};

}  // namespace domo::skills

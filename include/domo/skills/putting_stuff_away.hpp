#pragma once
// PuttingStuffAway (thesis §10.4, Fig. 10-16; Appendix A 22: "Assists a person by putting items on a
// shelf"): takes items from a person and puts them on a shelf, layering SurfaceTest, AssistedGrasp,
// SwitchHands and SurfacePlace into one task.
//
//   Ready          Wait until ShelfDetect signals the presence of a shelf.
//   Compensatory   Using SurfaceTest, verify the location of the shelf surface.
//   Ready          Activate AssistedGrasp to take an item from a person and wait for GraspDetect.
//   Precondition   Use SwitchHands to transfer the object to the hand nearest the shelf.
//   Control        Using SurfacePlace, deposit the item on the shelf.
//   Success        Use ContactDetect to signal when the object makes contact with the shelf.
//
// "If a person suddenly removes the grasped object from the Domo's hand during SwitchHands, then Domo
// will automatically direct its gaze back to the person and AssistedGrasp will wait to be handed another
// object. Or if the shelf is moved unexpectedly, SurfaceTest will automatically retest the location of
// the surface."
//
// Ours (docs/putting-stuff-away.md), on the template's stages. "The arm" is the arm nearest the shelf: the
// one the surface graph (SurfaceTest, SurfacePlace) is declared on; AssistedGrasp's arm is nearest the
// person — the same arm, or the other one, and then SwitchHands passes the item.
//   Ready         ShelfDetect has seen the shelf since the request (or a surface is already tested);
//                 while not, ShelfSeek (VisualSearch) is raised on the head.
//   Compensatory  ShelfSeek fixates the shelf and ShelfDetect's edge is compared with the edge of the last
//                 tested surface; unseen before, or farther than `moved_distance`, SurfaceTest is raised
//                 on the arm's task arbitrator until it finishes (found: on; otherwise again, at most
//                 max_tests). A surface tested in an earlier run and still where it was is not re-tested
//                 (§10.4.1: "the SurfaceTest module executed only once at the start of the experiment").
//   Precondition  (the second Ready) with the hands empty and the shelf last compared more than
//                 recheck_time ago, the shelf is looked at again (moved → back to Compensatory); then
//                 AssistedGrasp raised until it succeeds with GraspDetect on (again after a failure, at most
//                 max_takes); held by the other arm, SwitchHands raised until it succeeds with the arm's
//                 GraspDetect on (at most max_transfers); both hands empty during SwitchHands (before its
//                 own release) → AssistedGrasp again.
//   Detect        RetractArm brings the arm in while ShelfSeek looks at the shelf again: moved by more than
//                 moved_distance → back to Compensatory (SurfaceTest again, before the placement, with the
//                 item in the hand: the hand lowered onto the shelf may knock it out).
//   Control       SurfacePlace raised until it succeeds (upright or lying down by η, its own choice;
//                 its Success is ContactDetect / the stall on the shelf and the release), at most
//                 max_places attempts. The shelf is not watched while it runs.
//   Success       done once SurfacePlace has relinquished the arm (RetractArm).
// GraspDetect off for longer than lost_time from Detect until SurfacePlace lets go: the item was taken
// away → back to Precondition (AssistedGrasp raises PersonSeek: the gaze returns to the person).
//
// Activation: like the other task skills, raised on a task arbitrator of its arms (its fixed priority there
// is declared but it never requests the arbitrator: the skills it raises do); VocalRequest's "shelf" binds
// to it by name. The raise must be held for the whole task (VocalRequest's request_ms). The layered skills'
// finishing counts and SurfaceTest's model are read from the modules (one process). Ticks never allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/assisted_grasp.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/grasp_tip_prior.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/skills/surface_place.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/skills/surface_test.hpp"
#include "domo/skills/switch_hands.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules PuttingStuffAway layers (references: never missing).
struct PuttingStuffAwayModules {
  ArmPrimitives arm;               // the arm nearest the shelf: it tests the shelf and places the item
  slate::Wire<ShelfState>& shelf;  // ShelfDetect's output
  ShelfSeek& seek;                 // on the head
  SurfaceTest& test;               // on arm
  AssistedGrasp& take;             // on the arm nearest the person (arm, or the other one)
  SurfacePlace& place;             // on arm; its tip wire written by GraspTipPrior
  // From take's arm (the holder) to arm (the receiver); required when take is on the other arm.
  SwitchHands* transfer = nullptr;
};

struct PuttingStuffAwayParams {
  double task_priority = 1.0;    // fixed priority on the task arbitrator (never requested)
  double skill_boost = 10.0;     // raise of SurfaceTest, AssistedGrasp and SurfacePlace on the task arbitrator
  double seek_boost = 2.0;       // raise of ShelfSeek on the head (above PersonSeek's 1.0; ours)
  double moved_distance = 0.05;  // m: ShelfDetect's edge this far from the tested edge: the shelf moved (ours)
  double look_time = 1.0;        // s the shelf must be seen before it is compared (ours: ShelfDetect's low-pass)
  double look_timeout = 6.0;     // s: Compensatory without a sighting fails; Detect goes on with the model (ours)
  double lost_time = 0.5;        // s GraspDetect off before the item counts as taken away (ours)
  double recheck_time = 3.0;     // s: the shelf last compared longer ago is looked at before a hand-over (ours)
  double retract_timeout = 4.0;  // s Detect waits for RetractArm before the placement (ours)
  int max_tests = 2;             // SurfaceTest runs without a found surface before giving up (ours)
  int max_takes = 3;             // AssistedGrasp failures before giving up (ours)
  int max_places = 2;            // SurfacePlace failures before giving up (ours)
  int max_transfers = 2;         // SwitchHands failures before giving up (ours)
  slate::ManualSkillParams skill{};
  void validate() const;
};

enum class PuttingStuffAwayOutcome : std::uint8_t {
  none,
  placed,
  no_shelf,
  no_surface,
  not_taken,
  not_transferred,
  not_placed
};
const char* toString(PuttingStuffAwayOutcome o) noexcept;

/// Why the skill last went back to an earlier stage (none: it did not).
enum class PuttingStuffAwayRetry : std::uint8_t { none, shelf_moved, item_lost };
const char* toString(PuttingStuffAwayRetry r) noexcept;

class PuttingStuffAway final : public slate::ManualSkill {
 public:
  PuttingStuffAway(slate::Process& p, const PuttingStuffAwayModules& modules,
                   const PuttingStuffAwayParams& params = {});

  /// Declares GraspTipPrior (SurfacePlace's tip from the measured grasp and the prior "a bottle of length
  /// L") and PuttingStuffAway on the chapter 8 and the surface graphs of one arm (declared on the same
  /// primitives `arm`). Throws on bad parameters or graphs of different arms.
  static PuttingStuffAway& declare(slate::Process& p, const ArmPrimitives& arm, const CooperativeSkills& c,
                                   const SurfaceSkills& s, const PuttingStuffAwayParams& params = {},
                                   const GraspTipPriorParams& tip = {});
  /// The two-arm composition of Fig. 10-16: the chapter 8 graph on `take_arm` (nearest the person), the
  /// surface graph on `place_arm` (nearest the shelf) and SwitchHands from the first to the second, whose tip
  /// wire must be `take_tip`'s output. Adds GraspTipPrior on place_arm (SurfacePlace's tip, its top end from
  /// take_tip's when the grasp forms). Throws on graphs of the wrong arms.
  static PuttingStuffAway& declare(slate::Process& p, const ArmPrimitives& take_arm, const CooperativeSkills& c,
                                   const ArmPrimitives& place_arm, const SurfaceSkills& s, SwitchHands& transfer,
                                   const GraspTipPrior& take_tip, const PuttingStuffAwayParams& params = {},
                                   const GraspTipPriorParams& tip = {});

  PuttingStuffAwayOutcome outcome() const noexcept { return outcome_; }
  PuttingStuffAwayRetry lastRetry() const noexcept { return last_retry_; }
  /// SurfaceTest runs this skill requested, in all runs.
  int tests() const noexcept { return tests_; }
  /// Times the shelf was seen elsewhere than where it was tested.
  int shelfMoves() const noexcept { return shelf_moves_; }
  /// AssistedGrasp requests, in all runs.
  int takes() const noexcept { return takes_; }
  /// Times the held item was lost (taken away) before SurfacePlace let go.
  int itemsLost() const noexcept { return items_lost_; }
  /// SurfacePlace requests, in all runs.
  int places() const noexcept { return places_; }
  /// SwitchHands requests, in all runs (0 with one arm).
  int transfers() const noexcept { return transfers_; }
  bool twoArms() const noexcept { return two_arms_; }
  /// The surface this skill places on (SurfaceTest's last found model; outcome none before).
  const SurfaceModel& surface() const noexcept { return surface_; }
  /// ShelfDetect's edge at the last comparison, and its distance from the tested edge (m).
  const Vec3& seenEdge() const noexcept { return seen_edge_; }
  double edgeShift() const noexcept { return edge_shift_; }
  /// The GraspTipPrior declare() added (nullptr when constructed directly).
  const GraspTipPrior* tipPrior() const noexcept { return tip_prior_; }
  const PuttingStuffAwayParams& params() const noexcept { return params_; }

 protected:
  bool activated() override;
  bool ready() override;
  void seekReadiness() override;
  slate::StageResult compensatory() override;
  slate::StageResult precondition() override;
  slate::StageResult detect() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

 private:
  enum class Look : std::uint8_t { looking, untested, same, moved, unseen };
  /// Raises ShelfSeek and compares ShelfDetect's edge with the tested one once seen for look_time.
  Look look() noexcept;
  void startLook() noexcept;
  /// The held item is lost (GraspDetect of the placing arm off for lost_time).
  bool itemLost() noexcept;
  /// The same for the taking arm's GraspDetect.
  bool takenItemLost() noexcept;
  slate::StageResult transfer() noexcept;
  /// Starts raising `skill` (its counts noted) unless one was raised less than a gap ago; false then.
  bool begin(const slate::ManualSkill& skill) noexcept;
  void end() noexcept;
  slate::StageResult fail(PuttingStuffAwayOutcome o) noexcept;

  PuttingStuffAwayModules m_;
  PuttingStuffAwayParams params_;
  slate::Reader<ShelfState> shelf_;
  slate::Reader<GraspPercept> grasp_, take_grasp_;
  slate::Reader<MotorStatus> retract_status_;
  slate::Raise seek_raise_, test_raise_, take_raise_, place_raise_, transfer_raise_;
  SurfaceModel surface_;
  const GraspTipPrior* tip_prior_ = nullptr;
  PuttingStuffAwayOutcome outcome_ = PuttingStuffAwayOutcome::none;
  PuttingStuffAwayRetry last_retry_ = PuttingStuffAwayRetry::none;
  Vec3 seen_edge_ = Vec3::Zero();
  double edge_shift_ = 0.0;
  double seen_since_ = -1.0;
  double look_start_ = 0.0;
  double compared_at_ = -1.0e9;  // when ShelfDetect's edge was last compared with the tested one
  double ended_at_ = -1.0;       // when the last raised skill finished
  double grasp_off_since_ = -1.0, take_off_since_ = -1.0;
  std::uint64_t sub_successes_ = 0, sub_failures_ = 0;  // the raised skill's counts when it was raised
  int tests_ = 0, shelf_moves_ = 0, takes_ = 0, items_lost_ = 0, places_ = 0, transfers_ = 0;
  int run_tests_ = 0, run_take_failures_ = 0, run_place_failures_ = 0, run_transfer_failures_ = 0;
  bool two_arms_ = false;
  bool transferring_ = false;  // Precondition: SwitchHands raised (after AssistedGrasp)
  bool testing_ = false;       // Compensatory: SurfaceTest raised (after the look)
  bool raising_ = false;       // the current stage's skill is raised (Precondition, Control)
  bool shelf_seen_ = false;
  bool retesting_ = false;  // the shelf was seen elsewhere; not yet found there
  bool finished_ = false;
};

}  // namespace domo::skills

#pragma once
// SurfaceReach (thesis Appendix A 28: "Reaches to just above a known surface"; §7.5: "SurfaceReach
// positions the arm just above the shelf surface"): an arm primitive on one arm that brings a grasped
// object above the place where SurfaceTest touched the surface, with the object's alignment axis along
// the surface normal (upright) or parallel to the surface (lying down). It acts while a skill raises it
// (SurfacePlace in Precondition) and uses SurfaceTest's surface model ("SurfaceTest.<side>.Surface").
//
// Ours (docs/surface.md): the role of TipPose with Domo's 2-DOF wrist is a 17 × 17 search over the two
// wrist joints for the inverse-kinematics posture whose axis is nearest its goal direction; the wrist
// height puts the object's lowest point `clearance` above the surface; the move is minimum-jerk in joint
// space through SurfaceTest's approach posture (close to the body), so that the object does not pass
// under the shelf's edge. The plan is made in the tick that takes the arm or sees a new goal sequence
// (289 IK solves, allocation-free); status "SurfaceReach.<side>.Status" (MotorStatus: moving, arrived at
// the end of the move, failed when no posture was found or the goal or the surface is unusable) and
// "SurfaceReach.<side>.Plan" (SurfaceReachPlan).
#include <cstdint>

#include "domo/kinematics/arm_kit.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/motor_module.hpp"
#include "domo/skills/surface_test.hpp"

namespace domo::skills {

enum class Placement : std::uint8_t { upright, lying_down };
const char* toString(Placement p) noexcept;

/// What SurfaceReach aligns ("SurfaceReach.<side>.Goal", written by the skill that raises it).
struct SurfaceReachGoal {
  bool valid = false;
  Placement placement = Placement::upright;
  Vec3 axis_H = Vec3::UnitZ();  // the alignment axis to orient, {H} (from the grasp centre to the tip)
  Vec3 base_H = Vec3::Zero();   // the object's end opposite the tip, {H}: its lowest point when upright
  double half_width = 0.03;     // m from the axis to the object's side: its lowest point when lying down
  std::uint32_t sequence = 0;   // a new sequence plans a new reach
};

/// The reach SurfaceReach planned for a goal.
struct SurfaceReachPlan {
  bool planned = false;          // a posture was found for `sequence`
  std::uint32_t sequence = 0;    // the goal it was planned for
  ArmVec goal = ArmVec::Zero();  // the posture above the surface
  double alignment_error = 0.0;  // rad between the axis and its goal direction at `goal`
  Vec3 hand_W = Vec3::Zero();    // {H} origin at `goal`
  bool via_approach = false;     // the move goes through SurfaceTest's approach posture
};

struct SurfaceReachParams {
  double fixed_priority = 0.0;  // on the arm arbitrator: acts only when raised (ours)
  double stiffness = 0.5;       // Kps of the move (ours)
  double stiffness_priority = 2.0;
  double clearance = 0.05;  // m: the object's lowest point this high above the surface (ours)
  // m: the wrist goes this far past the point where SurfaceTest touched the board (ours: the object sits in
  // front of the palm, already past it)
  double inset = 0.0;
  double lying_margin = 0.02;  // m added below the axis for a lying object (ours)
  int wrist_steps = 16;        // the wrist search's grid: (steps + 1)² postures (ours)
  double max_speed = 0.6;      // rad/s (ours)
  double min_duration = 1.5;   // s per move
  int period_ms = 10;
  void validate() const;
};

class SurfaceReach final : public ArmMotorModule {
 public:
  SurfaceReach(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<SurfaceModel>& surface,
               const SurfaceReachParams& params = {});
  slate::Wire<SurfaceReachGoal>& goal() noexcept { return *goal_wire_; }
  slate::Wire<SurfaceReachPlan>& plan() noexcept { return *plan_wire_; }
  const SurfaceReachParams& params() const noexcept { return params_; }

 private:
  void update() noexcept;
  bool planFor(const SurfaceReachGoal& g, const SurfaceModel& s) noexcept;

  SurfaceReachParams params_;
  const kinematics::ArmKit& kit_;
  slate::Reader<SurfaceModel> surface_;
  slate::Wire<SurfaceReachGoal>* goal_wire_ = nullptr;
  slate::Reader<SurfaceReachGoal> goal_;
  slate::Wire<SurfaceReachPlan>* plan_wire_ = nullptr;
  slate::Writer<SurfaceReachPlan> plan_out_;
  SurfaceReachPlan plan_;
  bool have_plan_ = false;  // plan_ was made since the arm was taken
  bool to_goal_ = false;    // the second leg (approach posture → goal) is running
};

}  // namespace domo::skills

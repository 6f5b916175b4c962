#pragma once
// BimanualServo as a Slate module (thesis §10.2.1, Fig. 10-6; Appendix A 6: "Grasps a box with two
// hands and positions it near a person"). One module on both arms: while a skill raises it on both arm
// arbitrators it runs control::BimanualServo on the measured postures — the box centre x_b on the arc
// of radius r at height z_b facing the person's azimuth θ_p, the palms squeezing it with the virtual
// springs entered as joint biases Δθ = σJᵀf, the width d = ‖x_r − x_l‖ from the measured posture.
//
// θ_p comes from what the robot senses: the face PersonDetect keeps in the Sensory EgoSphere
// (PersonState::face_W, in {W}); without a face the last heading is kept ("If BimanualServo loses
// track of the person, then it waits until PersonSeek redetects the person"), rate-limited (ours).
// z_b and the palms' opening come from the goal wire "BimanualServo.Goal" (BimanualPlace lowers and
// opens through it). Status on "BimanualServo.Status": the phase, the measured width and box centre
// (forward kinematics of the measured joints), the spring forces' resultant, interaction and moment,
// and whether the box is lost — the palms closing by more than `lost_closing` from the width they
// held, or closer than `min_box_width` (nothing between them resisted the squeeze); once lost, the
// squeeze stops and the palms are held at the width they held. The tick never
// allocates. Competes at fixed priority 0 on both arms: acts only while raised.
#include <cstdint>

#include "domo/control/bimanual_servo.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

/// What the servo holds the box at ("BimanualServo.Goal"); invalid: the params' height, squeezing.
struct BimanualGoal {
  bool valid = false;
  double height = 0.0;  // z_b of the box centre ({W}, m)
  bool open = false;    // let go: the palms move apart by `open_width` each, no squeeze
};

enum class BimanualPhase : std::uint8_t {
  idle,       // not raised
  squeezing,  // raised: the palms close on the box, the width not yet steady
  holding,    // the width steady at ≥ min_box_width: the box is between the palms
  lost,       // the palms closed past the box (it was taken away or slipped out)
  opening,    // the goal says open
  failed      // a non-finite posture or heading: no command
};
const char* toString(BimanualPhase p) noexcept;

struct BimanualServoStatus {
  BimanualPhase phase = BimanualPhase::idle;
  double since = -1.0;           // process time the phase began, s
  double width = 0.0;            // d = ‖x_r − x_l‖ measured (m)
  double held_width = 0.0;       // the width when holding began (m)
  double heading = 0.0;          // θ_p used (rad)
  bool person = false;           // θ_p from a face seen now (false: the last heading kept)
  Vec3 box_W = Vec3::Zero();     // x_b = (x_r + x_l)/2, measured ({W})
  Vec3 target_W = Vec3::Zero();  // x_d
  double error = 0.0;            // ‖x_b − x_d‖ (m)
  double resultant = 0.0;        // ‖f_b‖ (N)
  double interaction = 0.0;      // ‖t_b‖ (N)
  double moment = 0.0;           // ‖m_b‖ (N m)
  bool reached = false;          // both arms' IK(x̂) within the workspace and limits
};

struct BimanualServoModuleParams {
  control::BimanualServoParams servo = simulatedDomoServo();  // r, z_b, k_f, σ, Kps
  /// control::BimanualServoParams for the simulated Domo (ours, docs/two-hands.md): σ ≈ 1/(Kps Kpp) of the
  /// shoulder at Kps 0.3 so that Δθ = σJᵀf gives about f at the palm ("given the appropriate scalar σ"),
  /// k_f 150 N/m, and the box error servoed at most 2 cm at a time.
  static control::BimanualServoParams simulatedDomoServo() {
    control::BimanualServoParams p;
    p.sigma = 0.11;
    p.squeeze_gain = 150.0;
    p.max_box_error = 0.02;
    return p;
  }
  double wrist_stiffness = 0.3;     // Kps of the wrists (ours: low, "the wrist compliance ... realigns", §10.2.1)
  double stiffness_priority = 3.0;  // on both arms' stiffness arbitrators (above PostureMove's 2)
  double max_heading_rate = 0.5;    // rad/s: θ_p changes no faster (ours)
  double min_box_width = 0.12;      // m: palms closer than this hold nothing (ours)
  double lost_closing = 0.04;       // m: palms this much closer than the held width: lost (ours)
  double steady_band = 0.005;       // m: the width within this of where it was counts as steady (ours)
  double steady_time = 0.3;         // s of steady width before holding (ours)
  double lost_time = 0.02;          // s a loss condition must last (ours: the free palms close at ~1 m/s)
  double open_width = 0.08;         // m each palm's target moves out when opening (ours)
  int period_ms = 10;
  void validate() const;
};

class BimanualServoModule final : public slate::Module {
 public:
  /// Declares "BimanualServo", its goal and status wires, both arms at fixed priority 0, both arms'
  /// stiffness requests; `person` is PersonDetect's output.
  BimanualServoModule(slate::Process& p, const BodyModules& body, slate::Wire<PersonState>& person,
                      const BimanualServoModuleParams& params = {});

  slate::Wire<BimanualGoal>& goal() noexcept { return *goal_wire_; }
  slate::Wire<BimanualServoStatus>& status() noexcept { return *status_wire_; }
  const BimanualServoStatus& lastStatus() const noexcept { return s_; }
  const control::BimanualServo::Result& lastStep() const noexcept { return last_; }
  const BimanualServoModuleParams& params() const noexcept { return params_; }
  /// The palm contact point of an arm in its {H} (control::palmContactPoint).
  const Vec3& palmPoint(body::Side s) const noexcept { return servo_.palmPoint(s); }

 private:
  void update() noexcept;
  void setPhase(BimanualPhase p, double t) noexcept;

  BimanualServoModuleParams params_;
  robot::RobotBridge& bridge_;
  const kinematics::BodyKit& kit_;
  control::BimanualServo servo_;
  slate::Writer<robot::ArmCommand> right_, left_;
  control::ArmStiffnessRequest right_stiffness_, left_stiffness_;
  slate::Reader<PersonState> person_;
  slate::Wire<BimanualGoal>* goal_wire_ = nullptr;
  slate::Reader<BimanualGoal> goal_;
  slate::Wire<BimanualServoStatus>* status_wire_ = nullptr;
  slate::Writer<BimanualServoStatus> status_out_;
  BimanualServoStatus s_;
  control::BimanualServo::Result last_;
  bool owned_ = false;
  double heading_ = 0.0;
  double steady_width_ = 0.0;
  double steady_since_ = -1.0;
  double lost_since_ = -1.0;
  double open_width_ = 0.0;
};

}  // namespace domo::skills

#pragma once
// ContactDetect and GraspDetect as Slate modules, one instance per arm / hand (thesis Appendix A 9:
// "ContactDetect: Detects external contact with the arm"; 13: "GraspDetect: Detects when the hand
// is grasping an object"). They run the learned detectors of domo::learning on the proprioceptive
// stream the robot bridge imports every cycle and publish their findings on wires:
//
//   ContactDetect.<side>      reads the arm's joints and the stiffness StiffnessAdapt grants the arm
//                             (control::StiffnessAdapt's "JointStiffness": the detector chosen by Kps,
//                             §7.2), writes "ContactDetect.<side>.Contact" (ContactState). A module that
//                             expects contact with an object in the hand asks for a tare (the object's
//                             weight is not in the body model) by writing a new sequence number on
//                             "ContactDetect.<side>.Tare" (arbitrated: any module may compete for it).
//   GraspDetect.<side>        reads the hand's joints, writes "GraspDetect.<side>.Grasp" (GraspPercept).
//
// Their ticks never allocate.
#include <cstdint>
#include <string>

#include "domo/body/arm_model.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct ContactDetectModuleParams {
  int period_ms = 10;  // ms
  int min_cycles = 2;  // a contact is signalled once the detector agreed this many consecutive cycles (ours)
};

class ContactDetect final : public slate::Module {
 public:
  /// `detector` is the learned ContactDetect for this arm; `stiffness` is StiffnessAdapt's output.
  ContactDetect(slate::Process& p, robot::RobotBridge& bridge, body::Side side, learning::ContactDetect detector,
                slate::Wire<control::JointStiffness>& stiffness, const ContactDetectModuleParams& params = {});

  slate::Wire<ContactState>& output() noexcept { return *output_; }
  slate::Wire<std::uint32_t>& tareWire() noexcept { return *tare_wire_; }
  slate::Arbitrator& tareArbitrator() noexcept { return *tare_arb_; }
  body::Side side() const noexcept { return side_; }
  std::uint64_t contacts() const noexcept { return contacts_; }

 private:
  void update() noexcept;

  robot::RobotBridge& bridge_;
  body::Side side_;
  learning::ContactDetect detector_;
  ContactDetectModuleParams params_;
  slate::Reader<control::JointStiffness> stiffness_;
  slate::Arbitrator* tare_arb_ = nullptr;
  slate::Wire<std::uint32_t>* tare_wire_ = nullptr;
  slate::Reader<std::uint32_t> tare_;
  slate::Wire<ContactState>* output_ = nullptr;
  slate::Writer<ContactState> writer_;
  std::uint32_t served_tare_ = 0;
  int agreeing_ = 0;
  double since_ = -1.0;
  std::uint64_t contacts_ = 0;
};

struct GraspDetectModuleParams {
  int period_ms = 10;       // ms
  double open_angle = 0.3;  // rad: the hand counts as open when every knuckle is below this (ours)
};

class GraspDetect final : public slate::Module {
 public:
  GraspDetect(slate::Process& p, robot::RobotBridge& bridge, body::Side side, learning::GraspDetect detector,
              const GraspDetectModuleParams& params = {});

  slate::Wire<GraspPercept>& output() noexcept { return *output_; }
  body::Side side() const noexcept { return side_; }

 private:
  void update() noexcept;

  robot::RobotBridge& bridge_;
  body::Side side_;
  learning::GraspDetect detector_;
  GraspDetectModuleParams params_;
  slate::Wire<GraspPercept>* output_ = nullptr;
  slate::Writer<GraspPercept> writer_;
  double since_ = -1.0;
};

}  // namespace domo::skills

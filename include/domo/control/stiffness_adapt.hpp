#pragma once
// StiffnessAdapt as a Slate module (thesis §7.1, §5.2.1): the stiffness of each joint group is a
// resource. Per group the process has an arbitrator "<Group>Stiffness" and an arbitrated wire
// "Stiffness:<group>" carrying Kps ∈ [0, 1]; a module that needs a stiffness competes on the group's
// arbitrator with its fixed priority (claim(), in its constructor) and writes the Kps it wants —
// writing is its request, and boosts raise it for a cycle, as for any Slate resource. At the end of
// every cycle Slate's arbitrator grants the group to the highest-priority requester; the
// StiffnessAdapt module then takes, per group, the value its owner wrote (or the default when no
// module requests the group) through a StiffnessArbiter and publishes the per-joint stiffness on
// the wire "JointStiffness", which the arm and hand controllers read when they build their
// commands ("the request with the highest priority ... is then transmitted to the DSP controller").
//
// Unlike StiffnessArbiter's own requests, which expire every cycle, a Slate request lasts until the
// module releases the group (Module::release), so a module keeps its stiffness while it runs.
#include <array>

#include "domo/body/joints.hpp"
#include "domo/control/stiffness_requests.hpp"
#include "domo/slate/module.hpp"

namespace domo::control {

using JointStiffness = std::array<double, body::kJointCount>;  // Kps per joint, joints.hpp order

/// The per-group arbitrators and wires, declared on a process before the modules that use them.
struct StiffnessWires {
  std::array<slate::Arbitrator*, kJointGroupCount> arbitrators{};
  std::array<slate::Wire<double>*, kJointGroupCount> wires{};

  /// Declares them on p (names "RightArmStiffness" / "Stiffness:right_arm", ...).
  static StiffnessWires declare(slate::Process& p, const StiffnessParams& params = {}, int hysteresis_ms = 0);
  /// For a requesting module's constructor: compete for group g and get the writer of its Kps.
  slate::Writer<double> claim(slate::Module& m, JointGroup g, double fixed_priority) const;
  slate::Arbitrator& arbitrator(JointGroup g) const noexcept { return *arbitrators[static_cast<std::size_t>(g)]; }
  slate::Wire<double>& wire(JointGroup g) const noexcept { return *wires[static_cast<std::size_t>(g)]; }
};

/// One module's requests to StiffnessAdapt for one arm's arm and wrist groups (§7.1): declared in the
/// module's constructor (competes on both groups' arbitrators, writes both wires); at run time it
/// requests a Kps for each group or withdraws both. Never allocates after construction.
class ArmStiffnessRequest {
 public:
  ArmStiffnessRequest() = default;
  ArmStiffnessRequest(slate::Module& m, const StiffnessWires& wires, body::Side side, double fixed_priority);
  void request(double arm_kps, double wrist_kps) noexcept {
    arm_.write(arm_kps);
    wrist_.write(wrist_kps);
  }
  void request(double kps) noexcept { request(kps, kps); }
  /// Withdraw both requests (StiffnessAdapt then serves the next requester, or Kps 1).
  void release() noexcept;

 private:
  slate::Module* module_ = nullptr;
  slate::Arbitrator* arm_arbitrator_ = nullptr;
  slate::Arbitrator* wrist_arbitrator_ = nullptr;
  slate::Writer<double> arm_, wrist_;
};

class StiffnessAdapt final : public slate::Module {
 public:
  /// Declares the module "StiffnessAdapt", its thread (every period_ms) and its output wire
  /// "JointStiffness" (joints outside every group keep Kps = 1).
  StiffnessAdapt(slate::Process& p, const StiffnessWires& wires, const StiffnessParams& params = {},
                 int period_ms = 10);

  slate::Wire<JointStiffness>& output() noexcept { return *output_wire_; }
  /// The last resolution (winner module id per group, or StiffnessArbiter::kNoRequester).
  const StiffnessArbiter& arbiter() const noexcept { return arbiter_; }

 private:
  void update() noexcept;

  StiffnessWires wires_;
  std::array<slate::Reader<double>, kJointGroupCount> readers_{};
  slate::Wire<JointStiffness>* output_wire_ = nullptr;
  slate::Writer<JointStiffness> output_;
  StiffnessArbiter arbiter_;
};

}  // namespace domo::control

#pragma once
// RobotBridge: binds a Robot to a Slate process (thesis §5.2.1, Fig. 5-2; docs/robot-interface.md).
//
//  * State in: at the start of every cycle the robot's state is read into the process — "the
//    robot's proprioceptive stream is automatically imported into the process global namespace" —
//    so every module sees the same snapshot during a cycle (state()).
//  * Resources: each arm, each hand, the head and the voice is a wire governed by an arbitrator
//    ("RightArm", ..., "Voice"; wires "RightArmCommand", ...). A module that wants an arm declares
//    its fixed priority and writes the arm's wire (claimArm); at the end of the cycle the arbitrator
//    decides who owns it, and only the owner's command is forwarded. So two modules can never
//    command one arm in one cycle.
//  * Commands out: at the end of every cycle (after the commit) the owners' commands are checked
//    (checkCommand) and sent to the robot together; a resource whose command is invalid is rejected
//    — counted, never forwarded — while the other resources are still sent. Owned resources are sent
//    every cycle, which also feeds the DSPs' command watchdog (§5.1).
//
// Both hooks run inside the tick: no allocation, no exceptions.
#include <array>
#include <cstdint>
#include <string>

#include "domo/robot/robot.hpp"
#include "domo/slate/module.hpp"

namespace domo::robot {

struct RobotBridgeParams {
  std::array<int, kResourceCount> hysteresis_ms{};  // arbitrator hysteresis per resource, ms (0: none) (ours)
};

class RobotBridge final : public slate::CycleHook {
 public:
  /// Declares the six resource arbitrators and wires on `process` and registers the cycle hooks.
  RobotBridge(slate::Process& process, Robot& robot, const RobotBridgeParams& params = {});

  // --- the proprioceptive stream --------------------------------------------------------------
  /// The state read at the start of the current cycle.
  const RobotState& state() const noexcept { return state_; }
  /// Status of that read (ok, stale, no_estimate, invalid_input).
  Status stateStatus() const noexcept { return state_status_; }

  // --- resources ------------------------------------------------------------------------------
  slate::Arbitrator& arbitrator(Resource r) noexcept { return *arbitrators_[static_cast<std::size_t>(r)]; }
  const slate::Arbitrator& arbitrator(Resource r) const noexcept { return *arbitrators_[static_cast<std::size_t>(r)]; }
  slate::Wire<ArmCommand>& armWire(Side s) noexcept { return s == Side::right ? *right_arm_ : *left_arm_; }
  slate::Wire<HandCommand>& handWire(Side s) noexcept { return s == Side::right ? *right_hand_ : *left_hand_; }
  slate::Wire<HeadCommand>& headWire() noexcept { return *head_; }
  slate::Wire<Utterance>& voiceWire() noexcept { return *voice_; }
  /// The module that owns a resource this cycle (slate::kNoModule if none).
  slate::ModuleId owner(Resource r) const noexcept { return arbitrator(r).owner(); }
  /// The owner's module name, "none" when nobody owns r (for inspection and tests: allocates).
  std::string ownerName(Resource r) const;

  /// Declaration helpers: the module competes for the resource with `fixed_priority` and writes its
  /// wire (call from the module's constructor).
  slate::Writer<ArmCommand> claimArm(slate::Module& m, Side s, double fixed_priority);
  slate::Writer<HandCommand> claimHand(slate::Module& m, Side s, double fixed_priority);
  slate::Writer<HeadCommand> claimHead(slate::Module& m, double fixed_priority);
  slate::Writer<Utterance> claimVoice(slate::Module& m, double fixed_priority);

  // --- what happened --------------------------------------------------------------------------
  std::uint64_t rejected(Resource r) const noexcept { return rejected_[static_cast<std::size_t>(r)]; }
  const CommandCheck& lastRejection(Resource r) const noexcept { return last_rejection_[static_cast<std::size_t>(r)]; }
  std::uint64_t commandsSent() const noexcept { return sent_; }
  std::uint64_t utterancesSpoken() const noexcept { return spoken_; }
  /// The command sent at the end of the last cycle (mask 0 if nothing was sent).
  const RobotCommand& lastCommand() const noexcept { return command_; }

  void beginCycle(const slate::CycleInfo& cycle) noexcept override;
  void endCycle(const slate::CycleInfo& cycle) noexcept override;

 private:
  template <std::size_t N>
  void gather(Resource r, const slate::Wire<GroupCommand<N>>& wire) noexcept;

  slate::Process& process_;
  Robot& robot_;
  std::array<slate::Arbitrator*, kResourceCount> arbitrators_{};
  slate::Wire<ArmCommand>* right_arm_ = nullptr;
  slate::Wire<ArmCommand>* left_arm_ = nullptr;
  slate::Wire<HandCommand>* right_hand_ = nullptr;
  slate::Wire<HandCommand>* left_hand_ = nullptr;
  slate::Wire<HeadCommand>* head_ = nullptr;
  slate::Wire<Utterance>* voice_ = nullptr;
  RobotState state_;
  Status state_status_ = Status::no_estimate;
  RobotCommand command_;
  std::array<std::uint64_t, kResourceCount> rejected_{};
  std::array<CommandCheck, kResourceCount> last_rejection_{};
  std::uint64_t sent_ = 0;
  std::uint64_t spoken_ = 0;
  std::uint32_t last_utterance_ = 0;
  slate::ModuleId last_speaker_ = slate::kNoModule;
};

}  // namespace domo::robot

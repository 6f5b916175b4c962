#include "domo/robot/robot_bridge.hpp"

#include <string>

#include "domo/slate/process.hpp"

namespace domo::robot {

std::string RobotBridge::ownerName(Resource r) const {
  const slate::ModuleId id = owner(r);
  return id == slate::kNoModule ? "none" : process_.moduleName(id);
}

RobotBridge::RobotBridge(slate::Process& process, Robot& robot, const RobotBridgeParams& params)
    : process_(process), robot_(robot) {
  for (Resource r : kResources) {
    arbitrators_[static_cast<std::size_t>(r)] =
        &process.arbitrator(std::string(name(r)), params.hysteresis_ms[static_cast<std::size_t>(r)]);
  }
  auto wireName = [](Resource r) { return std::string(name(r)) + "Command"; };
  right_arm_ = &process.wire<ArmCommand>(wireName(Resource::right_arm), arbitrator(Resource::right_arm));
  left_arm_ = &process.wire<ArmCommand>(wireName(Resource::left_arm), arbitrator(Resource::left_arm));
  right_hand_ = &process.wire<HandCommand>(wireName(Resource::right_hand), arbitrator(Resource::right_hand));
  left_hand_ = &process.wire<HandCommand>(wireName(Resource::left_hand), arbitrator(Resource::left_hand));
  head_ = &process.wire<HeadCommand>(wireName(Resource::head), arbitrator(Resource::head));
  voice_ = &process.wire<Utterance>(wireName(Resource::voice), arbitrator(Resource::voice));
  process.addCycleHook(*this);
}

slate::Writer<ArmCommand> RobotBridge::claimArm(slate::Module& m, Side s, double fixed_priority) {
  m.competes(arbitrator(arm(s)), fixed_priority);
  return m.writes(armWire(s));
}

slate::Writer<HandCommand> RobotBridge::claimHand(slate::Module& m, Side s, double fixed_priority) {
  m.competes(arbitrator(hand(s)), fixed_priority);
  return m.writes(handWire(s));
}

slate::Writer<HeadCommand> RobotBridge::claimHead(slate::Module& m, double fixed_priority) {
  m.competes(arbitrator(Resource::head), fixed_priority);
  return m.writes(headWire());
}

slate::Writer<Utterance> RobotBridge::claimVoice(slate::Module& m, double fixed_priority) {
  m.competes(arbitrator(Resource::voice), fixed_priority);
  return m.writes(voiceWire());
}

void RobotBridge::beginCycle(const slate::CycleInfo&) noexcept { state_status_ = robot_.readState(state_); }

template <std::size_t N>
void RobotBridge::gather(Resource r, const slate::Wire<GroupCommand<N>>& wire) noexcept {
  const auto ri = static_cast<std::size_t>(r);
  const slate::ModuleId owner = arbitrators_[ri]->owner();
  // Only the owner's command is forwarded, and only once the owner has written one.
  if (owner == slate::kNoModule || wire.publishedWriter() != owner) return;
  const JointRange range = joints(r);
  const GroupCommand<N>& g = wire.value();
  for (std::size_t k = 0; k < N; ++k) {
    const CommandCheck c = checkCommand(static_cast<Joint>(range.first + k), g.joints[k], robot_.limits());
    if (!c.ok()) {
      ++rejected_[ri];
      last_rejection_[ri] = c;
      return;  // the whole resource is rejected, never forwarded
    }
  }
  for (std::size_t k = 0; k < N; ++k) command_.set(static_cast<Joint>(range.first + k), g.joints[k]);
}

void RobotBridge::endCycle(const slate::CycleInfo& cycle) noexcept {
  command_.clear();
  gather(Resource::right_arm, *right_arm_);
  gather(Resource::left_arm, *left_arm_);
  gather(Resource::right_hand, *right_hand_);
  gather(Resource::left_hand, *left_hand_);
  gather(Resource::head, *head_);
  if (command_.mask != 0) {
    const CommandCheck c = robot_.command(command_);
    if (c.ok()) ++sent_;
  }
  // Voice: an utterance the owner wrote this cycle is spoken once (the same writer and sequence
  // number again is a repeat, not a new phrase).
  const slate::ModuleId voice_owner = arbitrator(Resource::voice).owner();
  const Utterance& u = voice_->value();
  if (voice_owner != slate::kNoModule && voice_->publishedWriter() == voice_owner &&
      voice_->writtenCycle() == cycle.index && u.sequence != 0 &&
      !(voice_owner == last_speaker_ && u.sequence == last_utterance_)) {
    last_speaker_ = voice_owner;
    last_utterance_ = u.sequence;
    if (robot_.say(u.view()) == Status::ok) ++spoken_;
  }
}

}  // namespace domo::robot

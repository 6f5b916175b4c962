// StiffnessAdapt on Slate arbitrators (thesis §7.1, §5.2.1).
#include "domo/control/stiffness_adapt.hpp"

#include <string>

namespace domo::control {

namespace {

std::string camel(JointGroup g) {
  std::string out;
  bool up = true;
  for (char c : toString(g)) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(c - 'a' + 'A') : c;
    up = false;
  }
  return out;
}

}  // namespace

StiffnessWires StiffnessWires::declare(slate::Process& p, const StiffnessParams& params, int hysteresis_ms) {
  StiffnessWires w;
  for (std::size_t g = 0; g < kJointGroupCount; ++g) {
    const auto group = static_cast<JointGroup>(g);
    w.arbitrators[g] = &p.arbitrator(camel(group) + "Stiffness", hysteresis_ms);
    w.wires[g] =
        &p.wire<double>("Stiffness:" + std::string(toString(group)), *w.arbitrators[g], params.default_stiffness[g]);
  }
  return w;
}

slate::Writer<double> StiffnessWires::claim(slate::Module& m, JointGroup g, double fixed_priority) const {
  m.competes(arbitrator(g), fixed_priority);
  return m.writes(wire(g));
}

ArmStiffnessRequest::ArmStiffnessRequest(slate::Module& m, const StiffnessWires& wires, body::Side side,
                                         double fixed_priority)
    : module_(&m),
      arm_arbitrator_(&wires.arbitrator(armGroup(side))),
      wrist_arbitrator_(&wires.arbitrator(wristGroup(side))),
      arm_(wires.claim(m, armGroup(side), fixed_priority)),
      wrist_(wires.claim(m, wristGroup(side), fixed_priority)) {}

void ArmStiffnessRequest::release() noexcept {
  if (!module_) return;
  module_->release(*arm_arbitrator_);
  module_->release(*wrist_arbitrator_);
}

StiffnessAdapt::StiffnessAdapt(slate::Process& p, const StiffnessWires& wires, const StiffnessParams& params,
                               int period_ms)
    : Module(p, "StiffnessAdapt"), wires_(wires), arbiter_(params) {
  for (std::size_t g = 0; g < kJointGroupCount; ++g) readers_[g] = reads(*wires_.wires[g]);
  JointStiffness initial;
  initial.fill(1.0);
  arbiter_.fill(initial);
  output_wire_ = &p.wire<JointStiffness>("JointStiffness", initial);
  output_ = writes(*output_wire_);
  addThread("adapt", period_ms, [this] { update(); });
}

void StiffnessAdapt::update() noexcept {
  for (std::size_t g = 0; g < kJointGroupCount; ++g) {
    const slate::Arbitrator& a = *wires_.arbitrators[g];
    const slate::ModuleId owner = a.owner();
    // the owner is the highest-priority requester (§7.1); a value outside [0, 1] is rejected and
    // the group falls back to its default
    if (owner != slate::kNoModule && readers_[g].writer() == owner) {
      arbiter_.request(static_cast<JointGroup>(g), a.lastPriority(owner), readers_[g].get(), static_cast<int>(owner));
    }
  }
  arbiter_.resolve();
  JointStiffness k = output_wire_->value();
  arbiter_.fill(k);
  output_.write(k);
}

}  // namespace domo::control

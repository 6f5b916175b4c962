#include "domo/slate/module.hpp"

#include <cmath>

namespace domo::slate {

Module::Module(Process& process, std::string name) : process_(&process), name_(std::move(name)), id_(kNoModule) {
  if (process.constructing_modules_ <= 0) {
    throw DeclarationError("module '" + name_ + "' must be created with Process::add<" +
                           "ModuleType>(...), not constructed directly");
  }
  process.registerModule(*this);
}

Module::~Module() = default;

void Module::checkDeclaring(const char* what) const {
  if (process_->started()) {
    throw DeclarationError("module '" + name_ + "': cannot declare " + what + " after the process started");
  }
}

Thread& Module::addThread(std::string name, int period_ms, Thread::Body body) {
  checkDeclaring("a thread");
  if (name.empty()) throw DeclarationError("module '" + name_ + "': a thread needs a name");
  for (const Thread* t : threads_) {
    if (t->name() == name) throw DeclarationError("module '" + name_ + "': duplicate thread name '" + name + "'");
  }
  for (const Fsa* f : fsas_) {
    if (f->name() == name) throw DeclarationError("module '" + name_ + "': '" + name + "' is already an FSA");
  }
  if (!body) throw DeclarationError("module '" + name_ + "': thread '" + name + "' has no callable");
  const std::string full = name_ + "." + name;
  std::unique_ptr<Thread> t(new Thread(std::move(name), period_ms, id_, std::move(body)));
  t->entry_ = process_->schedule(*t, period_ms, full);
  threads_.push_back(t.get());
  owned_threads_.push_back(std::move(t));
  return *threads_.back();
}

Fsa& Module::addFsa(std::string name, int period_ms) {
  checkDeclaring("an FSA");
  if (name.empty()) throw DeclarationError("module '" + name_ + "': an FSA needs a name");
  for (const Fsa* f : fsas_) {
    if (f->name() == name) throw DeclarationError("module '" + name_ + "': duplicate FSA name '" + name + "'");
  }
  for (const Thread* t : threads_) {
    if (t->name() == name) throw DeclarationError("module '" + name_ + "': '" + name + "' is already a thread");
  }
  const std::string full = name_ + "." + name;
  const auto index = static_cast<std::uint16_t>(process_->fsas_.size());
  std::unique_ptr<Fsa> f(new Fsa(std::move(name), period_ms, id_, index, process_->scheduler_.quantumNs(),
                                 &process_->trace_, &process_->cycle_));
  process_->schedule(*f, period_ms, full);
  process_->registerFsa(f.get());
  fsas_.push_back(f.get());
  owned_fsas_.push_back(std::move(f));
  return *fsas_.back();
}

std::size_t Module::declareWriter(WireBase& wire) {
  checkDeclaring("a written wire");
  for (const WireBase* w : writes_) {
    if (w == &wire)
      throw DeclarationError("module '" + name_ + "' declares that it writes '" + wire.name() + "' twice");
  }
  if (!wire.arbitrator() && !wire.writers().empty()) {
    throw DeclarationError("wire '" + wire.name() + "' already has the writer '" +
                           process_->moduleName(wire.writers().front()) + "'; module '" + name_ +
                           "' cannot also write it: a wire with several writers needs an arbitrator");
  }
  const std::size_t slot = wire.addWriter(id_);
  writes_.push_back(&wire);
  return slot;
}

void Module::declareReader(WireBase& wire) {
  checkDeclaring("a read wire");
  for (const WireBase* w : reads_) {
    if (w == &wire) return;  // reading twice is harmless
  }
  wire.addReader(id_);
  reads_.push_back(&wire);
}

void Module::competes(Arbitrator& arbitrator, double fixed_priority) {
  checkDeclaring("a priority");
  arbitrator.addCandidate(id_, fixed_priority, name_);
  priorities_.push_back(Priority{&arbitrator, fixed_priority});
}

Raise Module::raises(Arbitrator& arbitrator, const Module& target, double increment, std::string why) {
  checkDeclaring("a raise");
  if (&target.process() != process_) {
    throw DeclarationError("module '" + name_ + "' declares a raise of '" + target.name() + "' of another process");
  }
  if (!std::isfinite(increment) || !(increment > 0.0)) {
    throw DeclarationError("module '" + name_ + "': the raise of '" + target.name() + "' on arbitrator '" +
                           arbitrator.name() + "' must be finite and positive");
  }
  if (!arbitrator.competes(target.id())) {
    throw DeclarationError("module '" + name_ + "' declares a raise of '" + target.name() + "' on arbitrator '" +
                           arbitrator.name() + "', but '" + target.name() +
                           "' does not compete there (declare the target's priority first)");
  }
  auto d = std::make_unique<RaiseDeclaration>();
  d->arbitrator = &arbitrator;
  d->raiser = id_;
  d->target = target.id();
  d->increment = increment;
  d->why = std::move(why);
  raises_.push_back(std::move(d));
  return Raise(&arbitrator, raises_.back().get());
}

Status Raise::raise() const noexcept { return decl_ ? raiseBy(decl_->increment) : Status::invalid_input; }

Status Raise::raiseBy(double increment) const noexcept {
  if (!decl_) return Status::invalid_input;
  const Status s = arbitrator_->adjust(decl_->target, increment);
  if (s == Status::ok) ++decl_->performed;
  return s;
}

}  // namespace domo::slate

#pragma once
// Thread: "a small amount of computation such as processing an image frame or updating a sensor
// model ... A thread cannot yield and therefore the method must run within a fraction of the
// scheduler time quanta. The scheduler will call the class method at a defined update rate"
// (thesis §5.2.1). Declared by a module (Module::addThread).
#include <functional>
#include <string>
#include <utility>

#include "domo/slate/scheduler.hpp"

namespace domo::slate {

class Thread final : public Schedulable {
 public:
  using Body = std::function<void()>;

  const std::string& name() const noexcept { return name_; }
  int periodMs() const noexcept { return period_ms_; }
  ModuleId module() const noexcept { return module_; }
  std::size_t entry() const noexcept { return entry_; }

  void update(const CycleInfo&) override { body_(); }

 private:
  friend class Module;
  Thread(std::string name, int period_ms, ModuleId module, Body body)
      : name_(std::move(name)), period_ms_(period_ms), module_(module), body_(std::move(body)) {}

  std::string name_;
  int period_ms_;
  ModuleId module_;
  Body body_;
  std::size_t entry_ = 0;
};

}  // namespace domo::slate

#pragma once
// Small modules used by the Slate tests: a module whose threads are given as callables.
#include <functional>
#include <string>
#include <utility>

#include "domo/slate/module.hpp"

namespace domo::slate::test {

/// A module that exposes the declaration API, so a test can declare threads and wires from outside.
class Open : public Module {
 public:
  Open(Process& p, std::string name) : Module(p, std::move(name)) {}
};

}  // namespace domo::slate::test

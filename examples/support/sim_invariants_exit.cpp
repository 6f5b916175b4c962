// Compiled into every example program that can run the simulated Domo: when the program ends
// normally and a simulated robot broke a safety invariant during the run (sim/invariants.hpp), it
// says so and the program exits with status 4 instead of its own.
#include <cstdio>
#include <cstdlib>

#include "domo/sim/invariants.hpp"

namespace {

struct InvariantExitCheck {
  ~InvariantExitCheck() {
    if (domo::sim::invariantViolations() == 0) return;
    std::fflush(stdout);
    std::fprintf(stderr, "%llu safety invariant violation(s) on the simulated robot; first: %s\n",
                 static_cast<unsigned long long>(domo::sim::invariantViolations()),
                 domo::sim::firstInvariantViolation().c_str());
    std::fflush(stderr);
    std::_Exit(4);
  }
};
const InvariantExitCheck check;

}  // namespace

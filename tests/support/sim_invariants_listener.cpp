// Linked into every test that links domo::sim (domo_add_test): a test during which a simulated Domo
// broke a safety invariant (sim/invariants.hpp) fails, naming the first violation; the test program
// then exits with status 1 even if the test's own assertions passed.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "domo/sim/invariants.hpp"

namespace {

class SimInvariantListener final : public ::testing::EmptyTestEventListener {
 public:
  void OnTestStart(const ::testing::TestInfo&) override { before_ = domo::sim::invariantViolations(); }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    const std::uint64_t now = domo::sim::invariantViolations();
    if (now == before_) return;
    failed_ = true;
    std::fprintf(stderr, "[ INVARIANT ] %s.%s: %llu safety invariant violation(s) on the simulated robot; first: %s\n",
                 info.test_suite_name(), info.name(), static_cast<unsigned long long>(now - before_),
                 domo::sim::firstInvariantViolation().c_str());
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override {
    if (failed_) {
      std::fflush(stdout);
      std::fflush(stderr);
      std::_Exit(1);
    }
  }

 private:
  std::uint64_t before_ = 0;
  bool failed_ = false;
};

const bool registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new SimInvariantListener);
  return true;
}();

}  // namespace

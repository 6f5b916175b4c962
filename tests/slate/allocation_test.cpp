// Real-time discipline: after start-up a Slate cycle allocates nothing — threads, FSA transitions
// with their trace events, arbitration, wire copies, monostables, ports and a manual skill.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "busy_process.hpp"

namespace domo::slate {
namespace {

TEST(Allocation, ACycleAllocatesNothingAfterStartUp) {
  SteppedClock clock;
  ProcessParams params;
  params.trace_capacity = 1 << 16;
  test::BusyProcess b(11, clock, params);
  b.p.start();
  const std::uint64_t transitions_before = b.p.traceBuffer().events().size();
  domo::test::AllocationCounter count;
  b.p.runCycles(3000);  // no trace sink: events stay in the preallocated buffer
  EXPECT_EQ(count.allocations(), 0u);
  // The run did exercise the tracing and arbitration paths.
  EXPECT_GT(b.p.traceBuffer().events().size(), transitions_before + 100);
  EXPECT_GT(b.p.findArbitrator("ArmArb").ownerChanges(), 5u);
}

TEST(Allocation, AlsoWithAWallClockAndProfiling) {
  WallClock clock;
  ProcessParams params;
  params.quantum_ms = 10;
  test::BusyProcess b(5, clock, params);
  b.p.start();
  domo::test::AllocationCounter count;
  for (int i = 0; i < 200; ++i) b.p.runCycle();  // back to back, without sleeping
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::slate

// Determinism: the same inputs give the same trace (and the same live state), cycle for cycle.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>

#include "busy_process.hpp"

namespace domo::slate {
namespace {

std::string runTrace(std::uint64_t seed, std::string* dump = nullptr) {
  SteppedClock clock;
  ProcessParams params;
  params.trace_capacity = 1 << 16;
  test::BusyProcess b(seed, clock, params);
  std::ostringstream trace;
  b.p.setTraceSink(&trace);
  b.p.runCycles(2000);
  if (dump) *dump = b.p.dump();
  return trace.str();
}

TEST(Determinism, SameInputsSameTrace) {
  std::string dump1, dump2;
  const std::string a = runTrace(7, &dump1);
  const std::string b = runTrace(7, &dump2);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(dump1, dump2);
  const std::string c = runTrace(8);
  EXPECT_NE(a, c);  // the trace does depend on the inputs
}

TEST(Determinism, TraceIsValidJsonLines) {
  const std::string trace = runTrace(3);
  std::istringstream in(trace);
  std::string line;
  int fsa = 0, ownership = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);  // throws on invalid JSON
    ASSERT_TRUE(j.contains("cycle"));
    ASSERT_TRUE(j.contains("event"));
    const std::string ev = j["event"];
    if (ev == "fsa") {
      ++fsa;
      EXPECT_TRUE(j.contains("module") && j.contains("from") && j.contains("to") && j.contains("reason"));
    } else if (ev == "ownership") {
      ++ownership;
      EXPECT_TRUE(j.contains("arbitrator") && j.contains("priority"));
    }
  }
  EXPECT_GT(fsa, 50);
  EXPECT_GT(ownership, 5);
}

TEST(Determinism, FullTraceBufferDropsAndSaysSo) {
  SteppedClock clock;
  ProcessParams params;
  params.trace_capacity = 4;
  test::BusyProcess b(7, clock, params);
  b.p.runCycles(500);
  EXPECT_EQ(b.p.traceBuffer().events().size(), 4u);
  EXPECT_GT(b.p.traceBuffer().dropped(), 0u);
  const std::string out = b.p.drainTrace();
  EXPECT_NE(out.find("\"event\":\"trace_dropped\""), std::string::npos);
  EXPECT_EQ(b.p.traceBuffer().events().size(), 0u);
}

}  // namespace
}  // namespace domo::slate

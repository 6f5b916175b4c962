#pragma once
// The safety invariants of every simulated Domo in this process (safety/invariant_monitor.hpp, checked
// on every 1 kHz step unless SimParams::check_invariants is false): how many broke so far and the
// first one, as "<invariant> at tick N (t s), joint j: value (limit l)". The test suite fails a test
// during which the count grows and the example programs exit non-zero (docs/reliability.md
// "Invariants"); SimRobot::invariants() has one robot's own monitor.
#include <cstdint>
#include <string>

namespace domo::sim {

std::uint64_t invariantViolations() noexcept;
/// "" while invariantViolations() is 0.
std::string firstInvariantViolation();

}  // namespace domo::sim

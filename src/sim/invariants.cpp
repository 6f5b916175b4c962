#include "domo/sim/invariants.hpp"

#include <atomic>

#include "sim_physics.hpp"

namespace domo::sim {

namespace {
std::atomic<std::uint64_t> g_violations{0};
std::atomic<bool> g_first_claimed{false};
std::atomic<bool> g_first_written{false};
char g_first[320] = {0};
}  // namespace

std::uint64_t invariantViolations() noexcept { return g_violations.load(); }

std::string firstInvariantViolation() {
  if (!g_first_written.load(std::memory_order_acquire)) return {};
  return g_first;
}

namespace detail {
void reportInvariantViolations(const safety::InvariantMonitor& monitor, std::uint64_t added) noexcept {
  if (!g_first_claimed.exchange(true)) {
    monitor.describe(g_first, sizeof g_first);
    g_first_written.store(true, std::memory_order_release);
  }
  g_violations.fetch_add(added);
}
}  // namespace detail

}  // namespace domo::sim

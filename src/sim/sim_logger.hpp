#pragma once
// Logging, the last stage of the pipeline (internal to domo::sim; pipeline in docs/sim.md): the
// JSON state log, one line per call (SimRobot::stateJson; domo_sim_view writes one every 10 ms).
// Not part of the tick: a line is written on demand, between steps, and allocates.
#include <string>

#include "sim_physics.hpp"
#include "sim_world_script.hpp"

namespace domo::sim::detail {

class StateLogger {
 public:
  /// Logs the state of `physics` and `script`. Keeps references to both.
  StateLogger(const Physics& physics, const WorldScript& script) noexcept : physics_(physics), script_(script) {}

  /// One JSON object (one line): the time, joint and motor states, object poses, the person's
  /// state, the watchdog and the contact and constraint counts.
  std::string line() const;

 private:
  const Physics& physics_;
  const WorldScript& script_;
};

}  // namespace domo::sim::detail

// PerceptionRunner: PersonDetector outside the Slate tick.
#include "domo/skills/perception_runner.hpp"

#include <cmath>

namespace domo::skills {

PerceptionRunner::PerceptionRunner(robot::Robot& robot, PersonDetector& detector, LatestValue<PersonPercept>& out,
                                   robot::Eye eye)
    : robot_(robot), detector_(detector), out_(out), eye_(eye) {}

bool PerceptionRunner::poll() {
  if (robot_.grabFrame(eye_, frame_) != Status::ok) return false;
  if (frame_.index == last_index_ || frame_.image.empty()) return false;
  last_index_ = frame_.index;
  out_.write(detector_.process(frame_));
  ++processed_;
  return true;
}

void runWithPerception(slate::Process& process, PerceptionRunner& perception, double seconds,
                       const std::function<void()>& after_cycle) {
  const std::int64_t cycles = static_cast<std::int64_t>(std::llround(seconds * 1000.0 / process.params().quantum_ms));
  for (std::int64_t i = 0; i < cycles; ++i) {
    process.runCycles(1);  // one tick, then the clock advances (and steps the simulated robot) one quantum
    perception.poll();
    if (after_cycle) after_cycle();
  }
}

}  // namespace domo::skills

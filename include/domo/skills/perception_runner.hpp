#pragma once
// PerceptionRunner: runs PersonDetector on the robot's right-eye images outside the Slate tick and
// hands the results to PersonDetect through a LatestValue (docs/skills.md, "Perception outside the
// tick"). The face detector allocates inside OpenCV, so it never runs in a tick:
//  * in simulation, runWithPerception() alternates one Slate cycle (which advances the simulated
//    robot by one quantum) with one poll(), so runs stay deterministic (lockstep, like the speech
//    layer's recognition worker on a stepped clock);
//  * on hardware, a thread of the application calls poll() in a loop.
#include <cstdint>
#include <functional>

#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/skills/person_detector.hpp"
#include "domo/slate/process.hpp"

namespace domo::skills {

class PerceptionRunner {
 public:
  PerceptionRunner(robot::Robot& robot, PersonDetector& detector, LatestValue<PersonPercept>& out,
                   robot::Eye eye = robot::Eye::right);

  /// Takes the newest frame of the eye; if it is new, processes it and publishes the percept.
  /// Returns true if a frame was processed. Allocates (OpenCV): not for a Slate tick.
  bool poll();

  std::int64_t processed() const noexcept { return processed_; }
  const robot::CameraFrame& frame() const noexcept { return frame_; }
  const PersonDetector& detector() const noexcept { return detector_; }

 private:
  robot::Robot& robot_;
  PersonDetector& detector_;
  LatestValue<PersonPercept>& out_;
  robot::Eye eye_;
  robot::CameraFrame frame_;
  std::int64_t last_index_ = -1;
  std::int64_t processed_ = 0;
};

/// Runs `process` for `seconds` of process time, one cycle at a time, polling the perception after
/// every cycle, and calling `after_cycle` (if given) after that.
void runWithPerception(slate::Process& process, PerceptionRunner& perception, double seconds,
                       const std::function<void()>& after_cycle = {});

}  // namespace domo::skills

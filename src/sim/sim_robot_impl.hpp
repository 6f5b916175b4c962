#pragma once
// SimRobot::Impl (internal to domo::sim): the simulation as a pipeline of stages, each a class in
// its own file owning its own state (docs/sim.md "Pipeline"). tick() runs them in order, once per
// physics step; the state log is written on demand between ticks.
#include <cstdint>

#include "domo/sim/sim_robot.hpp"
#include "sim_eyes.hpp"
#include "sim_logger.hpp"
#include "sim_microphone.hpp"
#include "sim_physics.hpp"
#include "sim_speaker.hpp"
#include "sim_world_script.hpp"

namespace domo::sim {

struct SimRobot::Impl {
  Scenario scenario;
  SimParams params;
  detail::Physics physics;        // physics + DSP: the MuJoCo world, the SEA motors, the DSPs
  detail::Eyes eyes;              // sensor: the two eye cameras
  detail::WorldScript script;     // world scripting: external forces, the shelf, the person, objects
  detail::Microphone microphone;  // sensor: the person's speech, as text and as audio
  detail::Speaker speaker;        // the robot's voice (robot::Robot::say)
  detail::StateLogger logger;     // logging: the JSON state log
  // robot::Robot::readState: a new sequence number once per physics step.
  std::uint64_t state_sequence = 0;
  std::int64_t last_state_step = -1;

  Impl(const body::RobotModel& m, const Scenario& s, const SimParams& p)
      : scenario(s),
        params(p),
        physics(m, scenario, params),
        eyes(physics.world(), physics.model(), params, scenario.seed),
        script(physics.world(), scenario),
        microphone(script.person(), scenario, params),
        logger(physics, script) {
    physics.refresh();
  }

  /// One physics step (1 ms at the default rate).
  void tick() noexcept {
    const double t = physics.time();
    // 1. World scripting: external forces and the shelf, then the person, who reacts to the
    //    joints as the DSPs sample them.
    script.moveBodies(t);
    physics.measure();
    script.updatePerson(t, physics.dt(), physics.measurements());
    // 2. Physics + DSP: the DSP layer, the SEAs and mj_step; time advances one step.
    physics.step(t);
    // 3. Sensors: the microphone records the step; the eyes render when a frame is due (the
    //    poses mj_step left, those of the step's start), with the pose the robot computes from
    //    the joints as the DSPs sampled them in that state.
    if (microphone.audioEnabled()) microphone.record(t, physics.dt());
    eyes.captureIfDue(physics.time(), physics.renderedMeasurements());
  }
};

}  // namespace domo::sim

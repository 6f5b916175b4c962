#pragma once
// The example program of thesis §5.2.2: a controller for Braitenberg's vehicles 2a and 2b with the
// SeekLight and AvoidLight modules. "The modules are prioritized so the robot will drive towards a
// light source by default. However, if it senses too much light, then AvoidLight assumes control of
// the motor wire and the robot turns away from the light. The wire arbitrator ensures that
// AvoidLight is active for at least 1000ms. The motor threads run every 100ms while the inhibit
// thread runs every 500ms." docs/slate.md walks through it; examples/braitenberg.cpp drives a
// simulated vehicle with it.
#include <array>

#include "domo/slate/module.hpp"

namespace domo::slate::braitenberg {

/// Two light readings (left, right) and two motor speeds (left, right).
using Light = std::array<double, 2>;
using Motors = std::array<double, 2>;

/// The vehicle: the pseudo-code's slate.robot.sensors and slate.robot.motors.
class Vehicle {
 public:
  virtual ~Vehicle() = default;
  virtual Light light() const noexcept = 0;
  virtual void drive(const Motors& motors) noexcept = 0;
};

struct Params {
  double seek_priority = 2.0;     // SeekLight's fixed priority on MotorArb (§5.2.2)
  double avoid_priority = 1.0;    // AvoidLight's fixed priority on MotorArb (§5.2.2)
  double avoid_increment = 3.0;   // priority added to AvoidLight when there is too much light (§5.2.2)
  double too_much_light = 100.0;  // light[0] + light[1] above which AvoidLight is raised (§5.2.2)
  int hysteresis_ms = 1000;       // MotorArb hysteresis, ms (§5.2.2)
  int motor_period_ms = 100;      // period of the motor and output threads, ms (§5.2.2)
  int inhibit_period_ms = 500;    // period of the inhibit thread, ms (§5.2.2)
};

/// Vehicle 2b: crossed connections, turns towards the light.
class SeekLight : public Module {
 public:
  SeekLight(Process& p, Vehicle& vehicle, Wire<Motors>& motors, Arbitrator& arb, const Params& params)
      : Module(p, "SeekLight"), vehicle_(vehicle), motors_(writes(motors)) {
    competes(arb, params.seek_priority);
    addThread("motor_thread", params.motor_period_ms, [this] {
      const Light light = vehicle_.light();
      motors_.write({light[1], light[0]});
    });
  }

 private:
  Vehicle& vehicle_;
  Writer<Motors> motors_;
};

/// Vehicle 2a: uncrossed connections, turns away from the light.
class AvoidLight : public Module {
 public:
  AvoidLight(Process& p, Vehicle& vehicle, Wire<Motors>& motors, Arbitrator& arb, const Params& params)
      : Module(p, "AvoidLight"), vehicle_(vehicle), motors_(writes(motors)) {
    competes(arb, params.avoid_priority);
    addThread("motor_thread", params.motor_period_ms, [this] {
      const Light light = vehicle_.light();
      motors_.write({light[0], light[1]});
    });
  }

 private:
  Vehicle& vehicle_;
  Writer<Motors> motors_;
};

/// Sends the arbitrated motor wire to the vehicle and raises AvoidLight when there is too much light.
class MotorWriter : public Module {
 public:
  MotorWriter(Process& p, Vehicle& vehicle, Wire<Motors>& motors, Arbitrator& arb, const AvoidLight& avoid,
              const Params& params)
      : Module(p, "MotorWriter"),
        vehicle_(vehicle),
        motors_(reads(motors)),
        inhibit_(raises(arb, avoid, params.avoid_increment, "too much light")),
        params_(params) {
    addThread("output_thread", params.motor_period_ms, [this] { vehicle_.drive(*motors_); });
    addThread("inhibit_thread", params.inhibit_period_ms, [this] {
      const Light light = vehicle_.light();
      if (light[0] + light[1] > params_.too_much_light) inhibit_.raise();
    });
  }

 private:
  Vehicle& vehicle_;
  Reader<Motors> motors_;
  Raise inhibit_;  // AvoidLight on the motor arbitrator
  Params params_;
};

/// The §5.2.2 "Slate declarations": the arbitrator, the motor wire and the three modules.
struct Program {
  Arbitrator& arbitrator;
  Wire<Motors>& motors;
  SeekLight& seek;
  AvoidLight& avoid;
  MotorWriter& writer;

  static Program declare(Process& p, Vehicle& vehicle, const Params& params = {}) {
    Arbitrator& a = p.arbitrator("MotorArb", params.hysteresis_ms);
    Wire<Motors>& w = p.wire<Motors>("Wire:Motors", a);
    SeekLight& seek = p.add<SeekLight>(vehicle, w, a, params);
    AvoidLight& avoid = p.add<AvoidLight>(vehicle, w, a, params);
    MotorWriter& writer = p.add<MotorWriter>(vehicle, w, a, avoid, params);
    return Program{a, w, seek, avoid, writer};
  }
};

}  // namespace domo::slate::braitenberg

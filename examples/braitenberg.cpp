// The Slate example program of thesis §5.2.2: Braitenberg's vehicles 2a and 2b (AvoidLight and
// SeekLight) on a simulated two-wheeled vehicle near a lamp. The vehicle drives towards the light
// (SeekLight, the default) until it senses too much light; then AvoidLight takes the motor wire for
// at least 1000 ms and it turns away. Prints the vehicle's track, the JSON-lines trace of ownership
// changes and the final state of the process.
//
//   domo_braitenberg [seconds=20]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "domo/core/clock.hpp"
#include "domo/slate/braitenberg.hpp"
#include "support/cli.hpp"

namespace {

using domo::slate::braitenberg::Light;
using domo::slate::braitenberg::Motors;

// A differential-drive vehicle with two light sensors, stepped by the simulated clock at 1 kHz.
class PlanarVehicle final : public domo::slate::braitenberg::Vehicle, public domo::Steppable {
 public:
  Light light() const noexcept override { return {sense(+kSensorAngle), sense(-kSensorAngle)}; }
  void drive(const Motors& m) noexcept override { motors_ = m; }

  void advance(std::int64_t, std::int64_t dt_ns) noexcept override {
    for (std::int64_t t = 0; t < dt_ns; t += domo::kNanosecondsPerMillisecond) {
      const double dt = 1e-3;
      double vl = kGain * kLeftWheel * motors_[0], vr = kGain * motors_[1];  // wheel speeds, m/s
      const double fastest = std::max(std::abs(vl), std::abs(vr));
      if (fastest > kMaxSpeed) {  // the motors saturate together, keeping the turn
        vl *= kMaxSpeed / fastest;
        vr *= kMaxSpeed / fastest;
      }
      heading_ += (vr - vl) / kWheelBase * dt;
      x_ += 0.5 * (vl + vr) * std::cos(heading_) * dt;
      y_ += 0.5 * (vl + vr) * std::sin(heading_) * dt;
    }
  }
  double x() const { return x_; }
  double y() const { return y_; }
  double heading() const { return heading_; }

 private:
  static constexpr double kSensorAngle = 1.0;   // sensors face ±1 rad from the heading (left +), rad
  static constexpr double kSensorOffset = 0.1;  // sensor distance from the centre, m
  static constexpr double kGain = 0.02;         // wheel speed per unit of light, m/s
  static constexpr double kWheelBase = 0.2;     // m
  static constexpr double kMaxSpeed = 0.3;      // top wheel speed, m/s
  static constexpr double kLeftWheel = 1.1;     // the left wheel is 10 % stronger: no real vehicle is symmetric
  static constexpr double kLamp = 200.0;        // light at the lamp; 200 / (1 + (d / 0.3 m)^2) at distance d

  // A directional photocell with a cardioid response: full along its axis, none from straight behind.
  double sense(double angle) const noexcept {
    const double sx = x_ + kSensorOffset * std::cos(heading_ + angle);
    const double sy = y_ + kSensorOffset * std::sin(heading_ + angle);
    const double d2 = sx * sx + sy * sy;  // the lamp is at the origin
    const double d = std::sqrt(d2);
    const double facing = d > 1e-9 ? (-sx * std::cos(heading_ + angle) - sy * std::sin(heading_ + angle)) / d : 1.0;
    return kLamp / (1.0 + d2 / 0.09) * 0.5 * (1.0 + facing);
  }

  double x_ = -2.0, y_ = 0.6, heading_ = 0.0;
  Motors motors_{0.0, 0.0};
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20.0;
  CLI::App app{"Braitenberg's vehicles 2a and 2b (thesis §5.2.2) on Slate: a simulated vehicle near a lamp.",
               "domo_braitenberg"};
  app.add_option("seconds", seconds, "simulated seconds")->check(domo::examples::positive())->capture_default_str();
  if (const auto code = domo::examples::parseCommandLine(app, argc, argv)) return *code;
  domo::SteppedClock clock;  // simulated time: deterministic, faster than real time
  PlanarVehicle vehicle;
  clock.attach(vehicle);  // each 10 ms quantum steps the vehicle
  domo::slate::Process process(clock, domo::slate::ProcessParams{"braitenberg"});
  const auto program = domo::slate::braitenberg::Program::declare(process, vehicle);
  std::cout << program.arbitrator.name() << " wiring:\n" << process.wiring() << "\n";

  std::cout << "   t [s]     x [m]     y [m]  heading  owner\n";
  const auto cycles = static_cast<int>(std::lround(seconds * 100));
  for (int k = 0; k < cycles; ++k) {
    process.runCycles(1);
    if (k % 50 == 0) {
      std::printf("%8.2f  %8.3f  %8.3f  %7.2f  %s\n", process.now(), vehicle.x(), vehicle.y(),
                  std::atan2(std::sin(vehicle.heading()), std::cos(vehicle.heading())),
                  process.moduleName(program.arbitrator.owner()).c_str());
    }
  }
  std::cout << "\ntrace (JSON lines):\n";
  process.drainTrace(std::cout);
  std::cout << "\n" << process.dump();
  return 0;
}

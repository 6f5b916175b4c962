#pragma once
// Objects put into the simulated Domo's hand, and the grasp trials of thesis §7.3 (GraspAperture's
// training data, Fig. 7-5): a cylinder laid across the right palm, held there by a fixture while the
// fingers close under PowerGrasp's force-controlled command, the arm held at a random posture around
// the hand-over posture. domo_train_grasp_aperture gathers its samples this way; the checks of the
// shipped model run the same trials on other diameters.
#include <string>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/joints.hpp"
#include "domo/core/random.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/sim_robot.hpp"

namespace domo::examples {

/// Simulation parameters for trials that need no camera: the eyes are not rendered.
sim::SimParams physicsOnlyParams();

/// A world with one cylinder named "cylinder" (a bottle 0.2 m long, 0.2 kg, of `diameter` m) at
/// (0.5, -0.3, 0.3) m in {W}, and nothing else: no table, no shelf, no clutter.
sim::Scenario cylinderScenario(double diameter, const std::string& name);

/// A random posture of the right arm around the hand-over posture, so that gravity acts on a held
/// object from other sides: six uniform draws from `rng`, in joint order; the other joints at 0.
actuation::JointArray<double> randomHandOverPosture(Rng& rng);

/// The pose that lays an object of `radius` m across the palm of `side` at its grasp point: the
/// object's axis (z) along the palm's width axis (x), turned by `tilt` (in the palm frame) and shifted
/// `shift` m along that axis.
Iso3 acrossPalm(const sim::SimRobot& robot, body::Side side, double radius, const Mat3& tilt = Mat3::Identity(),
                double shift = 0.0);

/// One trial: the arm at randomHandOverPosture(rng), held at Kps 0.8, and the right hand commanded
/// to PowerGrasp's force-controlled command.
struct CylinderGrasp {
  CylinderGrasp(double diameter, const std::string& scenario_name, Rng& rng);

  /// Lays the cylinder across the palm (acrossPalm with `tilt` and `shift`) and fixes it there, so
  /// that the fingers close on it.
  void hold(const Mat3& tilt = Mat3::Identity(), double shift = 0.0);
  /// Takes the fixture away: from now on the grasp alone holds the cylinder.
  void release();
  /// One 10 ms quantum with `command`.
  void step();
  /// `seconds` of quanta.
  void run(double seconds);

  double diameter;  // m
  sim::SimRobot robot;
  actuation::JointArray<actuation::JointCommand> command{};
};

}  // namespace domo::examples

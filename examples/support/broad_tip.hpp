#pragma once
// The broad-tipped objects of thesis §9.3 (Fig. 9-10: "a bottle with a wide mouth, a cup, and a
// brush"; here the scenario catalogue's paint roller, bottle and paper cup) held in the simulated
// right hand and wiggled before the right eye: how each is presented (a rule from the object's
// catalogue length, what a robot would know of the object kind, never from the simulator) and its
// true tip size (from the scenario spec, for scoring only). Shared by domo_tip_size_experiment and
// the TipEstimate tests.
#include <cstdint>
#include <string>
#include <vector>

#include "domo/sim/scenario.hpp"
#include "support/tool_wiggle.hpp"

namespace domo::examples {

struct BroadTipObject {
  std::string kind;            // scenario catalogue kind
  double length = 0.0;         // m, the catalogue length (the robot's prior)
  double nominal_shift = 0.0;  // m, the intended grasp: the object's middle this far from the palm, tip out
  double shift_range = 0.0;    // m, grasp variation: shift = nominal ± this
};

/// paint_roller, bottle, paper_cup; throws std::invalid_argument for another kind.
BroadTipObject broadTipObject(const std::string& kind);
const std::vector<std::string>& broadTipKinds();

/// The wiggle set-up of `object` held `shift` m along its axis from its middle and turned `tilt` rad
/// about the palm normal, with the generalised tip (§9.3) switched on in the perception front end.
/// The head fixates the middle of the expected palm-to-tip segment, (0, (L/2 + nominal shift)/2, 0) in
/// {H}, from the object's catalogue length alone (the same for the three objects otherwise: the tip up, the
/// wrist 0.48 m out and 0.38 m up).
ToolWiggleSetup broadTipSetup(const BroadTipObject& object, double shift, double tilt, bool perfect_calibration,
                              std::uint64_t calibration_seed);

/// The true diameter of the tip at the object's feature point (scoring only): the bottle's cap
/// (0.45 of the body's radius, src/sim/object_geometry.cpp), the cup's rim, the paint roller's roller
/// (radius 24 mm).
double trueTipDiameter(const sim::ObjectSpec& spec);

}  // namespace domo::examples

#include "support/broad_tip.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

namespace domo::examples {

const std::vector<std::string>& broadTipKinds() {
  static const std::vector<std::string> kinds{"paint_roller", "bottle", "paper_cup"};
  return kinds;
}

BroadTipObject broadTipObject(const std::string& kind) {
  const auto k = sim::objectKindFromString(kind);
  if (!k || std::find(broadTipKinds().begin(), broadTipKinds().end(), kind) == broadTipKinds().end())
    throw std::invalid_argument("broadTipObject: " + kind + ": not one of paint_roller, bottle, paper_cup");
  BroadTipObject o;
  o.kind = kind;
  o.length = sim::objectDefaults(*k).length;
  // Held a quarter of its length off its middle, the tip's side out (a cup by its lower half, the
  // roller by its handle); the grasp varies by ±50 mm, less for objects shorter than 28 cm (±18 % of
  // the length: ±32 mm for the bottle, ±17 mm for the 95 mm cup) so that the palm stays on the object.
  o.nominal_shift = 0.25 * o.length;
  o.shift_range = std::min(0.05, 0.18 * o.length);
  return o;
}

ToolWiggleSetup broadTipSetup(const BroadTipObject& object, double shift, double tilt, bool perfect_calibration,
                              std::uint64_t calibration_seed) {
  ToolWiggleSetup s;
  s.kind = object.kind;
  s.perfect_calibration = perfect_calibration;
  s.calibration_seed = calibration_seed;
  s.shift = shift;
  s.tilt = tilt;                                                          // about the palm normal
  const double palm_to_tip = 0.5 * object.length + object.nominal_shift;  // along y_H, expected
  s.gaze_H = Vec3(0.0, 0.5 * palm_to_tip, 0.0);
  // The tip up before the face (the spoon's presentation turned over), the wrist 8 cm farther out than
  // the spoon's so that the whole object stays in view as the wrist turns.
  s.wrist = Vec2(-1.5, 0.4);
  s.wrist_W = Vec3(0.48, -0.05, 0.38);
  s.perception.generalised.enabled = true;
  return s;
}

double trueTipDiameter(const sim::ObjectSpec& spec) {
  switch (spec.kind) {
    case sim::ObjectKind::bottle: return 0.45 * spec.diameter;
    case sim::ObjectKind::paper_cup: return spec.diameter;
    case sim::ObjectKind::paint_roller: return 2.0 * 0.024;
    default: throw std::invalid_argument("trueTipDiameter: not a broad-tipped object");
  }
}

}  // namespace domo::examples

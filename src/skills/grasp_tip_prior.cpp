// GraspTipPrior: grasp_tip_prior.hpp.
#include "domo/skills/grasp_tip_prior.hpp"

#include <cmath>
#include <stdexcept>

#include "domo/skills/arm_modules.hpp"

namespace domo::skills {

void GraspTipPriorParams::validate() const {
  if (!(object_length > 0.0) || !std::isfinite(object_length))
    throw std::invalid_argument("GraspTipPriorParams.object_length: must be > 0 m");
  if (!palm_point_H.allFinite()) throw std::invalid_argument("GraspTipPriorParams.palm_point_H: must be finite");
  if (period_ms <= 0) throw std::invalid_argument("GraspTipPriorParams.period_ms: must be > 0");
}

GraspTipPrior::GraspTipPrior(slate::Process& p, const ArmPrimitives& arm, SurfacePlace& place,
                             const GraspTipPriorParams& params)
    : Module(p, (params.validate(), "GraspTipPrior")),
      params_(params),
      bridge_(arm.bridge),
      side_(arm.side),
      arm_(arm.kit.arm()) {
  grasp_ = reads(arm.grasp.output());
  tip_ = writes(place.tipWire());
  addThread("tip", params_.period_ms, [this] { update(); });
}

void GraspTipPrior::update() noexcept {
  const GraspPercept& g = *grasp_;
  if (!g.grasped || !(g.aperture > 0.0) || !std::isfinite(g.aperture)) {
    sign_ = 0;
    tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::no_estimate, Vec3::Zero()}});
    return;
  }
  if (sign_ == 0) {
    // The grasp just formed: the end of the grasp axis y_H that points up now is the object's top
    // (the prior: handed over upright), from the measured joints' forward kinematics.
    const Mat3 R_W_H = arm_.handPose(measuredArm(bridge_, side_)).linear();
    sign_ = R_W_H.col(1).z() >= 0.0 ? 1 : -1;
  }
  // The object's axis g_a/2 out of the palm centre (§7.3's aperture), its tip L/2 along the grasp axis.
  tip_H_ = params_.palm_point_H + 0.5 * g.aperture * Vec3::UnitX() +
           0.5 * params_.object_length * static_cast<double>(sign_) * Vec3::UnitY();
  tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H_}});
}

}  // namespace domo::skills

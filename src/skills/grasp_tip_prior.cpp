// GraspTipPrior: grasp_tip_prior.hpp.
#include "domo/skills/grasp_tip_prior.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/skills/arm_modules.hpp"

namespace domo::skills {

void GraspTipPriorParams::validate() const {
  if (!(object_length > 0.0) || !std::isfinite(object_length))
    throw std::invalid_argument("GraspTipPriorParams.object_length: must be > 0 m");
  if (!palm_point_H.allFinite()) throw std::invalid_argument("GraspTipPriorParams.palm_point_H: must be finite");
  if (!(forget_time >= 0.0) || !std::isfinite(forget_time))
    throw std::invalid_argument("GraspTipPriorParams.forget_time: must be >= 0 s");
  if (period_ms <= 0) throw std::invalid_argument("GraspTipPriorParams.period_ms: must be > 0");
}

GraspTipPrior::GraspTipPrior(slate::Process& p, const ArmPrimitives& arm, SurfacePlace& place,
                             const GraspTipPriorParams& params)
    : GraspTipPrior(p, arm, &place.tipWire(), params) {}

GraspTipPrior::GraspTipPrior(slate::Process& p, const ArmPrimitives& arm, slate::Wire<ObjectTip>* out,
                             const GraspTipPriorParams& params, const GraspTipPrior* from)
    : Module(p, (params.validate(), "GraspTipPrior." + std::string(body::sideName(arm.side)))),
      params_(params),
      bridge_(arm.bridge),
      side_(arm.side),
      arm_(arm.kit.arm()),
      from_(from) {
  if (from_ && from_->side_ == side_) throw std::invalid_argument("GraspTipPrior: `from` must be on the other arm");
  out_ = out ? out : &p.wire<ObjectTip>(name() + ".Tip");
  grasp_ = reads(arm.grasp.output());
  if (from_) from_tip_ = reads(*from_->out_);
  tip_ = writes(*out_);
  addThread("tip", params_.period_ms, [this] { update(); });
}

int GraspTipPrior::topEnd() noexcept {
  const Iso3 T_W_H = arm_.handPose(measuredArm(bridge_, side_));
  if (from_ && from_tip_->tip_H.ok() && from_tip_->tip_H.value.allFinite()) {
    // Handed over by the other arm: the end of y_H nearer its x_t, through both arms' measured joints.
    const Iso3 T_W_O = from_->arm_.handPose(measuredArm(from_->bridge_, from_->side_));
    const Vec3 tip_here = T_W_H.inverse() * (T_W_O * from_tip_->tip_H.value);
    return tip_here.y() >= 0.0 ? 1 : -1;
  }
  // The grasp just formed: the end of the grasp axis y_H that points up now is the object's top (the
  // prior: handed over upright), from the measured joints' forward kinematics.
  return T_W_H.linear().col(1).z() >= 0.0 ? 1 : -1;
}

void GraspTipPrior::update() noexcept {
  const GraspPercept& g = *grasp_;
  if (!g.grasped || !(g.aperture > 0.0) || !std::isfinite(g.aperture)) {
    // The top end is kept through a drop-out of GraspDetect shorter than forget_time (ours: its knuckle-speed
    // rule drops while the fingers settle); a grasp off longer is a new grasp.
    if (off_since_ < 0.0) off_since_ = now();
    if (now() - off_since_ >= params_.forget_time) sign_ = 0;
    tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::no_estimate, Vec3::Zero()}});
    return;
  }
  off_since_ = -1.0;
  if (sign_ == 0) sign_ = topEnd();
  // The object's axis g_a/2 out of the palm centre (§7.3's aperture), its tip L/2 along the grasp axis.
  tip_H_ = params_.palm_point_H + 0.5 * g.aperture * Vec3::UnitX() +
           0.5 * params_.object_length * static_cast<double>(sign_) * Vec3::UnitY();
  tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H_}});
}

}  // namespace domo::skills

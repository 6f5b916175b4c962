// TipServo (thesis §9.2.2) and PalmServo (§9.6.1) as Slate modules: TipPose with y_t for x̂_t.
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/skills/tip_modules.hpp"
#include "domo/tip/ray_geometry.hpp"

namespace domo::skills {

void TipServoParams::validate() const {
  pose.validate();
  if (!(max_ray_distance > 0.0)) throw std::invalid_argument("TipServoParams.max_ray_distance: must be > 0");
  if (fixed_tip && !fixed_tip_H.allFinite()) throw std::invalid_argument("TipServoParams.fixed_tip_H: must be finite");
}

TipServoParams palmServoParams(const Vec3& palm_point_H) {
  TipServoParams p;
  p.pose.name = "PalmServo";
  p.fixed_tip = true;
  p.fixed_tip_H = palm_point_H;  // p_t: the palm's contact surface is the controlled feature (§9.6.1)
  // The axis oriented is the palm normal +x_H: the second spring sits 10 cm behind the palm (ours), so
  // TipTarget::direction_W toward the camera turns the open hand to face it (§9.6.1).
  p.pose.axis_point_H = palm_point_H - Vec3(0.10, 0.0, 0.0);
  // The facing is approximate ("increasing the likelihood that the feature is visible"): a softer
  // direction spring, so that the palm's position wins where Domo's 2-DOF wrist cannot do both (ours).
  p.pose.controller.palm_stiffness = Vec6::Constant(30.0);
  // Motion cues see the palm only while it moves; y_t is kept while the error changes slowly across the
  // workspace ("yt need only be updated intermittently", §9.2.2), here for 5 s (ours).
  p.online.max_age = 5.0;
  return p;
}

namespace {
Vec3 initialTip(const TipServoParams& p) { return p.fixed_tip ? p.fixed_tip_H : Vec3::Zero(); }
const TipServoParams& validated(const TipServoParams& p) {
  p.validate();
  return p;
}
}  // namespace

TipServo::TipServo(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<ObjectTip>* tip,
                   LatestValue<TipSighting>& sightings, const vision::CameraIntrinsics& camera,
                   const TipServoParams& params)
    : TipControlModule(p, body, side, validated(params).pose),
      sp_(params),
      sightings_(sightings),
      camera_(camera),
      online_(camera, initialTip(params), params.online) {
  if (tip == nullptr && !sp_.fixed_tip)
    throw std::invalid_argument("TipServo " + name() + ": needs an ObjectTip wire or TipServoParams::fixed_tip");
  if (tip != nullptr) {
    tip_ = reads(*tip);
    has_tip_wire_ = true;
  } else {
    have_estimate_ = true;
  }
}

void TipServo::beforeControl(double t) noexcept {
  // x̂_t: a new batch estimate restarts the online estimate (OnlineTip::resetEstimate).
  if (has_tip_wire_) {
    const ObjectTip& o = *tip_;
    if (o.tip_H.ok() && o.tip_H.value.allFinite() && (!have_estimate_ || o.sequence != estimate_sequence_)) {
      online_.resetEstimate(o.tip_H.value);
      estimate_sequence_ = o.sequence;
      have_estimate_ = true;
    } else if (!o.tip_H.ok()) {
      have_estimate_ = false;
    }
  }
  if (!sightings_.read(sighting_)) return;
  if (!have_estimate_) return;
  if (sighting_.status != Status::ok) return;
  if (!sighting_.pixel.allFinite() || !sighting_.T_C_H.matrix().allFinite() || !std::isfinite(sighting_.stamp)) {
    ++ts_.sightings_rejected;  // a NaN sighting updates nothing
    return;
  }
  if (!sighting_.tracked) {
    // Steps 2-3 (§9.2.2): p(d | x̂_t, c) > ε → (re)initialise the tracker at d; the front end is told.
    const bool reinit = online_.shouldReinitialiseTracker(sighting_.pixel, sighting_.T_C_H);
    TipServoFeedback f;
    f.x_hat_H = Stamped<Vec3>{t, Status::ok, online_.xHat()};
    f.frame = sighting_.frame;
    f.pixel = sighting_.pixel;
    f.reinitialise = reinit;
    feedback_.write(f);
    if (!reinit) {
      ++ts_.sightings_rejected;
      return;
    }
  } else {
    // A tracked pixel whose ray passes far from x̂_t is not the tip (ours: the tracker drifted).
    const tip::Ray ray = tip::handRay(camera_, sighting_.pixel, sighting_.T_C_H);
    if ((tip::closestPointOnRay(ray, online_.xHat()) - online_.xHat()).norm() > sp_.max_ray_distance) {
      ++ts_.sightings_rejected;
      return;
    }
  }
  // Step 4: y_t, the point of the ray through the feature closest to x̂_t; stamped when taken (process
  // time, the clock its age is judged by).
  const Stamped<Vec3> y = online_.updateTracked(sighting_.pixel, sighting_.T_C_H, t);
  if (y.ok()) ++ts_.sightings_used;
}

bool TipServo::tipForControl(double t, Vec3& tip_H, TipSource& source) noexcept {
  if (!have_estimate_) return false;
  // Step 5: y_t for x̂_t while it is fresh, else x̂_t.
  const Stamped<Vec3> y = online_.onlineEstimate(t);
  tip_H = online_.tipForControl(t);
  source = y.ok() ? TipSource::online : (sp_.fixed_tip ? TipSource::fixed : TipSource::estimate);
  return true;
}

}  // namespace domo::skills

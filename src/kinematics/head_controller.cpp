// Head and gaze control (thesis §4.5.2).
#include "domo/kinematics/head_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::kinematics {

namespace {

constexpr Eigen::Index kNeckPan = 0, kNeckPitch = 1, kNeckRoll = 2, kHeadRoll = 3, kHeadPitch = 4, kEyeTilt = 5,
                       kRightPan = 6, kLeftPan = 7, kEyelids = 8;
constexpr double kBehind = 1e6;  // px reported for a target behind a camera (saturates the loop)

void requirePositive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("HeadControllerParams: ") + name + " must be > 0");
}
void requireNonNegative(double v, const char* name) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("HeadControllerParams: ") + name + " must be >= 0");
}

}  // namespace

HeadController::HeadController(const body::RobotModel& model, const HeadControllerParams& params)
    : model_(&model), p_(params), data_(model), q29_(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))) {
  requirePositive(p_.eye_gain, "eye_gain");
  requirePositive(p_.max_pixel_error, "max_pixel_error");
  requirePositive(p_.reference_width, "reference_width");
  requirePositive(p_.focal_length, "focal_length");
  requirePositive(p_.image_width, "image_width");
  requirePositive(p_.min_depth, "min_depth");
  requireNonNegative(p_.neck_pan_gain, "neck_pan_gain");
  requireNonNegative(p_.neck_pitch_gain, "neck_pitch_gain");
  requireNonNegative(p_.head_pitch_gain, "head_pitch_gain");
  camera_link_[0] = model.chain(body::kHeadRightCameraChain).tip_link;
  camera_link_[1] = model.chain(body::kHeadLeftCameraChain).tip_link;
  const auto h = static_cast<Eigen::Index>(body::kHeadBegin);
  for (Eigen::Index i = 0; i < 9; ++i) {
    lower_[i] = model.lowerLimits()[h + i];
    upper_[i] = model.upperLimits()[h + i];
    vmax_[i] = model.velocityLimits()[h + i] > 0.0 ? model.velocityLimits()[h + i] : INFINITY;
  }
  // The loops' signs from the model: how each joint moves the image of a point straight ahead.
  const HeadVec q0 = HeadVec::Zero();
  const Iso3 Tr = cameraPose(q0, body::Side::right);
  const Vec3 ahead = Tr * Vec3(0.0, 0.0, 1.0);
  auto pixelShift = [&](Eigen::Index joint) {
    HeadVec q = q0;
    q[joint] = 1e-4;
    Vec2 r0, l0, r1, l1;
    project(q0, ahead, r0, l0);
    project(q, ahead, r1, l1);
    return Vec2(r1 - r0);
  };
  auto sgn = [](double v) { return v >= 0.0 ? 1.0 : -1.0; };
  const Vec2 d_pan = pixelShift(kRightPan), d_tilt = pixelShift(kEyeTilt);
  if (std::abs(d_pan.x()) < 1e-6 || std::abs(d_tilt.y()) < 1e-6) {
    throw std::invalid_argument(
        "HeadController: in '" + model.source() +
        "' the eye pan does not move the image sideways or the eye tilt does not move it vertically");
  }
  pan_sign_ = sgn(d_pan.x());
  tilt_sign_ = sgn(d_tilt.y());
  neck_pan_sign_ = sgn(pixelShift(kNeckPan).x()) * pan_sign_;
  neck_pitch_sign_ = sgn(pixelShift(kNeckPitch).y()) * tilt_sign_;
  head_pitch_sign_ = sgn(pixelShift(kHeadPitch).y()) * tilt_sign_;
}

void HeadController::forward(const HeadVec& q) noexcept {
  q29_.segment<9>(static_cast<Eigen::Index>(body::kHeadBegin)) = q;
  body::forwardKinematics(*model_, data_, q29_);  // q29_ has 29 entries: never throws
}

Iso3 HeadController::cameraPose(const HeadVec& q, body::Side side) noexcept {
  forward(q);
  return body::linkPose(data_, camera_link_[static_cast<std::size_t>(side)]);
}

Vec2 HeadController::pixelOf(const Iso3& T_W_C, const Vec3& p_W, bool& in_front) const noexcept {
  const Vec3 p = T_W_C.inverse() * p_W;
  in_front = p.z() > 1e-6;
  if (in_front) return Vec2(p_.focal_length * p.x() / p.z(), p_.focal_length * p.y() / p.z());
  // behind the camera: saturate toward the side the target is on
  return Vec2(p.x() >= 0.0 ? kBehind : -kBehind, p.y() > 0.0 ? kBehind : (p.y() < 0.0 ? -kBehind : 0.0));
}

bool HeadController::project(const HeadVec& q, const Vec3& p_W, Vec2& right_px, Vec2& left_px) noexcept {
  forward(q);
  bool fr = false, fl = false;
  right_px = pixelOf(body::linkPose(data_, camera_link_[0]), p_W, fr);
  left_px = pixelOf(body::linkPose(data_, camera_link_[1]), p_W, fl);
  return fr && fl;
}

GazeCommand HeadController::step(const HeadVec& q, const Vec3& target_W, double dt) noexcept {
  if (!q.allFinite() || !target_W.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) {
    GazeCommand c;
    c.angle = q.allFinite() ? q : HeadVec::Zero();
    return c;
  }
  forward(q);
  const Iso3& Tr = body::linkPose(data_, camera_link_[0]);
  const Iso3& Tl = body::linkPose(data_, camera_link_[1]);
  // vergence from the target depth, at least min_depth from the eyes (§4.5.2)
  const Vec3 mid = 0.5 * (Tr.translation() + Tl.translation());
  const Vec3 d = target_W - mid;
  const double r = d.norm();
  Vec3 fix = target_W;
  if (r < p_.min_depth) {
    const Vec3 dir = r > 1e-9 ? Vec3(d / r) : Vec3((Tr.linear().col(2) + Tl.linear().col(2)).normalized());
    fix = mid + p_.min_depth * dir;
  }
  bool fr = false, fl = false;
  const Vec2 er = pixelOf(Tr, fix, fr);
  const Vec2 el = pixelOf(Tl, fix, fl);
  GazeCommand c = stepPixels(q, er, el, dt);
  c.fixation = fix;
  return c;
}

GazeCommand HeadController::stepPixels(const HeadVec& q, const Vec2& right_px, const Vec2& left_px,
                                       double dt) noexcept {
  GazeCommand c;
  c.angle = q.allFinite() ? q : HeadVec::Zero();
  c.error_right = right_px;
  c.error_left = left_px;
  if (!q.allFinite() || !right_px.allFinite() || !left_px.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) return c;
  c.status = Status::ok;
  c.commanded.fill(true);
  c.commanded[kNeckRoll] = c.commanded[kHeadRoll] = c.commanded[kEyelids] = false;  // free for expression (§4.5.2)

  // error limited to 50 px at 320×240 (§4.5.2)
  const double lim = p_.max_pixel_error * p_.image_width / p_.reference_width;
  auto limit = [lim](double e) { return std::clamp(e, -lim, lim); };
  HeadVec v = HeadVec::Zero();
  // θ̇ = −Kp u for each eye pan, and the shared tilt on the mean v (§4.5.2)
  v[kRightPan] = -p_.eye_gain * pan_sign_ * limit(right_px.x());
  v[kLeftPan] = -p_.eye_gain * pan_sign_ * limit(left_px.x());
  v[kEyeTilt] = -p_.eye_gain * tilt_sign_ * 0.5 * (limit(right_px.y()) + limit(left_px.y()));
  // redundancy: θ_d = θ_n + Kc θ_e, Kc = gain·dt, keeps the eyes centred in their range (§4.5.2)
  auto centred = [&](Eigen::Index i) { return q[i] - 0.5 * (lower_[i] + upper_[i]); };
  const double eye_pan = 0.5 * (centred(kRightPan) + centred(kLeftPan));
  v[kNeckPan] = p_.neck_pan_gain * neck_pan_sign_ * eye_pan;
  v[kNeckPitch] = p_.neck_pitch_gain * neck_pitch_sign_ * centred(kEyeTilt);
  v[kHeadPitch] = p_.head_pitch_gain * head_pitch_sign_ * centred(kEyeTilt);
  for (Eigen::Index i = 0; i < 9; ++i) {
    if (!c.commanded[static_cast<std::size_t>(i)]) continue;
    v[i] = std::clamp(v[i], -vmax_[i], vmax_[i]);
    c.angle[i] = std::clamp(q[i] + v[i] * dt, lower_[i], upper_[i]);
    c.velocity[i] = (c.angle[i] - q[i]) / dt;
  }
  return c;
}

}  // namespace domo::kinematics

// GraspAperture and GraspDetect (thesis §7.3).
#include <cmath>
#include <stdexcept>

#include "domo/core/data_path.hpp"
#include "domo/learning/grasp_aperture.hpp"
#include "domo/learning/grasp_detect.hpp"

namespace domo::learning {

GraspAperture::GraspAperture(SupportVectorRegressor g_a) : g_a_(std::move(g_a)) {
  if (!g_a_.trained() || g_a_.inputDimension() != 4) {
    throw std::invalid_argument("GraspAperture: g_a must be a trained regressor of the four hand joints");
  }
}

GraspAperture GraspAperture::loadDefault() {
  return GraspAperture(SupportVectorRegressor::load(dataPath(defaultFile()), 4));
}

Status GraspAperture::estimate(const HandVec& hand, double& diameter) const noexcept {
  return g_a_.predict(hand, diameter);  // g_a(Θ), §7.3
}

void GraspDetectParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("GraspDetectParams.") + f + ": " + why);
  };
  if (!std::isfinite(min_net_torque)) bad("min_net_torque", "must be finite");
  if (!(max_net_speed > 0.0) || !std::isfinite(max_net_speed)) bad("max_net_speed", "must be finite and > 0");
  if (!std::isfinite(min_aperture)) bad("min_aperture", "must be finite");
  if (!(hold_time >= 0.0) || !std::isfinite(hold_time)) bad("hold_time", "must be finite and >= 0");
}

GraspDetect::GraspDetect(GraspAperture aperture, const GraspDetectParams& params)
    : aperture_(std::move(aperture)), params_(params) {
  params_.validate();
}

GraspDetect GraspDetect::loadDefault(const GraspDetectParams& params) {
  return GraspDetect(GraspAperture::loadDefault(), params);
}

Stamped<GraspState> GraspDetect::update(const HandVec& q, const HandVec& qd, const HandVec& tau, double t) noexcept {
  Stamped<GraspState> out;
  out.stamp = t;
  if (!q.allFinite() || !qd.allFinite() || !tau.allFinite() || !std::isfinite(t)) {
    state_.grasped = false;
    all_since_ = -1.0;
    out.status = Status::invalid_input;
    out.value = state_;
    last_ = out;
    return out;
  }
  GraspState s;
  s.net_torque = tau[0] + tau[1] + tau[2];  // the three knuckle SEAs; + closes
  s.net_speed = std::abs(qd[0] + qd[1] + qd[2]);
  double a = 0.0;
  s.wrapped = aperture_.estimate(q, a) == Status::ok && a > params_.min_aperture;  // g_a(Θ) > 20 mm
  s.aperture = a;
  s.closing = s.net_torque > params_.min_net_torque;  // closing and above a threshold
  s.still = s.net_speed < params_.max_net_speed;      // net finger velocity near zero
  if (s.closing && s.still && s.wrapped) {
    if (all_since_ < 0.0) all_since_ = t;
    s.since = all_since_;
    s.grasped = t - all_since_ >= params_.hold_time - 1e-9;
  } else {
    all_since_ = -1.0;
  }
  state_ = s;
  out.status = Status::ok;
  out.value = s;
  last_ = out;
  return out;
}

}  // namespace domo::learning

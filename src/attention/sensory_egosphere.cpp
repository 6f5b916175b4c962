#include "domo/attention/sensory_egosphere.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace domo::attention {

void EgoSphereParams::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("EgoSphereParams: " + what); };
  if (!origin_W.allFinite()) bad("origin_W must be finite");
  if (!(unknown_depth_radius > 0.0) || !std::isfinite(unknown_depth_radius)) bad("unknown_depth_radius must be > 0");
  if (!(feature_timeout > 0.0) || !std::isfinite(feature_timeout)) bad("feature_timeout must be > 0");
  if (!(filter_time_constant >= 0.0) || !std::isfinite(filter_time_constant)) bad("filter_time_constant must be >= 0");
  if (max_features < 1) bad("max_features must be >= 1");
}

SesPoint EgoSphereFrame::fromWorld(const Vec3& x_W) const noexcept {
  const Vec3 p = x_W - origin_W_;  // §6.3: [x, y, z] = x_W − t_SW_org
  SesPoint s;
  s.r = p.norm();
  if (!(s.r > 0.0)) return SesPoint{0.0, 0.0, 0.0};
  s.theta = std::atan2(p.y(), p.x());
  s.phi = std::asin(std::clamp(p.z() / s.r, -1.0, 1.0));
  return s;
}

Vec3 EgoSphereFrame::toWorld(const SesPoint& x) const noexcept {
  const double c = std::cos(x.phi);
  return origin_W_ + x.r * Vec3(c * std::cos(x.theta), c * std::sin(x.theta), std::sin(x.phi));
}

std::optional<SesPoint> EgoSphereFrame::fromPixel(const Vec2& pixel, const vision::PinholeCamera& camera,
                                                  const Iso3& T_W_C, double radius) const noexcept {
  if (!pixel.allFinite() || !(radius > 0.0)) return std::nullopt;
  // The ray o + t d (t > 0) meets |x − origin| = radius: t² + 2 t d·m + |m|² − radius² = 0, m = o − origin.
  const Vec3 o = T_W_C.translation();
  const Vec3 d = T_W_C.linear() * camera.ray(pixel);
  const Vec3 m = o - origin_W_;
  const double b = d.dot(m), c = m.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (!(disc >= 0.0)) return std::nullopt;
  const double t = -b + std::sqrt(disc);  // the far root: in front of the camera when it is inside
  if (!(t > 0.0)) return std::nullopt;
  return fromWorld(o + t * d);
}

std::optional<Vec2> EgoSphereFrame::toPixel(const SesPoint& x_S, const vision::PinholeCamera& camera,
                                            const Iso3& T_W_C) const noexcept {
  if (!x_S.finite()) return std::nullopt;
  return camera.project(T_W_C, toWorld(x_S));
}

SensoryEgoSphere::SensoryEgoSphere(const EgoSphereParams& params)
    : params_(params), frame_(params.origin_W), gaze_(params.gaze) {
  params_.validate();
  features_.reserve(std::size_t(params_.max_features));
}

FeatureId SensoryEgoSphere::addFeature(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("SensoryEgoSphere::addFeature: empty feature name");
  if (findFeature(name)) throw std::invalid_argument("SensoryEgoSphere::addFeature: feature '" + name + "' exists");
  if (int(features_.size()) >= params_.max_features) {
    throw std::invalid_argument("SensoryEgoSphere::addFeature: more than max_features = " +
                                std::to_string(params_.max_features) + " features ('" + name + "')");
  }
  Feature f;
  f.name = name;
  features_.push_back(f);
  return FeatureId(features_.size() - 1);
}

std::optional<FeatureId> SensoryEgoSphere::findFeature(const std::string& name) const {
  for (std::size_t i = 0; i < features_.size(); ++i) {
    if (features_[i].name == name) return FeatureId(i);
  }
  return std::nullopt;
}

const std::string& SensoryEgoSphere::featureName(FeatureId id) const {
  if (id < 0 || id >= int(features_.size())) throw std::out_of_range("SensoryEgoSphere::featureName: unknown feature");
  return features_[std::size_t(id)].name;
}

bool SensoryEgoSphere::update(FeatureId id, const SesPoint& x_S, double stamp) noexcept {
  if (id < 0 || id >= int(features_.size()) || !x_S.finite() || !std::isfinite(stamp) || x_S.r < 0.0) return false;
  Feature& f = features_[std::size_t(id)];
  // Cartesian {S} coordinates, so the filter has no angle wrap.
  const double c = std::cos(x_S.phi);
  const Vec3 p = x_S.r * Vec3(c * std::cos(x_S.theta), c * std::sin(x_S.theta), std::sin(x_S.phi));
  const bool expired = !f.seen || stamp - f.last > params_.feature_timeout;
  if (expired) {
    f.filtered = p;  // a new (or forgotten) feature starts at its detection
  } else {
    // §6.3.1: low-pass filter of the feature's location, first order with time constant τ.
    const double dt = std::max(0.0, stamp - f.last);
    const double tau = params_.filter_time_constant;
    const double alpha = tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0;
    f.filtered += alpha * (p - f.filtered);
  }
  f.last = expired ? stamp : std::max(f.last, stamp);  // the monostable is re-triggered
  f.seen = true;
  return true;
}

bool SensoryEgoSphere::updateWorld(FeatureId id, const Vec3& x_W, double stamp) noexcept {
  if (!x_W.allFinite()) return false;
  return update(id, frame_.fromWorld(x_W), stamp);
}

bool SensoryEgoSphere::updatePixel(FeatureId id, const Vec2& pixel, const vision::PinholeCamera& camera,
                                   const Iso3& T_W_C, double stamp) noexcept {
  const auto x = frame_.fromPixel(pixel, camera, T_W_C, params_.unknown_depth_radius);
  if (!x) return false;
  return update(id, *x, stamp);
}

Stamped<SesPoint> SensoryEgoSphere::feature(FeatureId id, double now) const noexcept {
  if (id < 0 || id >= int(features_.size()) || !features_[std::size_t(id)].seen) {
    return Stamped<SesPoint>::fail(now, Status::no_estimate);
  }
  const Feature& f = features_[std::size_t(id)];
  // §6.3.1: a monostable timeout of 1 s removes features that are not refreshed.
  if (!(now - f.last <= params_.feature_timeout)) return Stamped<SesPoint>{f.last, Status::stale, SesPoint{}};
  SesPoint s;
  s.r = f.filtered.norm();
  if (s.r > 0.0) {
    s.theta = std::atan2(f.filtered.y(), f.filtered.x());
    s.phi = std::asin(std::clamp(f.filtered.z() / s.r, -1.0, 1.0));
  }
  return Stamped<SesPoint>{f.last, Status::ok, s};
}

bool SensoryEgoSphere::requestGazeAt(GazeWriterId writer, FeatureId id, double now, double increment) noexcept {
  const Stamped<SesPoint> f = feature(id, now);
  if (!f.ok()) return false;
  return gaze_.write(writer, f.value, increment);
}

}  // namespace domo::attention

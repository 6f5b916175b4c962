// ContactDetect (thesis §7.2): the motion detector with the learned g_v(Kps) (§7.2.1) and the
// force detector with τ_dyn = M(Θ)Θ̈ + G(Θ) and per-joint error histograms (§7.2.2).
#include "domo/learning/contact_detect.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "domo/core/data_path.hpp"
#include "model_file.hpp"

namespace domo::learning {

namespace {
using json = nlohmann::json;

double lowPassGain(double dt, double tau) noexcept { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }
}  // namespace

double handSpeed(const body::ArmModel& arm, const ArmVec& q, const ArmVec& qd) noexcept {
  Iso3 T;
  Mat6 J;
  arm.handPoseAndJacobian(q, T, J);
  return (J.topRows<3>() * qd).norm();  // ‖JΘ̇‖, §7.2.1
}

// --- motion ---------------------------------------------------------------------------------------

ContactMotionDetector::ContactMotionDetector(SupportVectorRegressor g_v, const ContactMotionParams& params)
    : g_v_(std::move(g_v)), params_(params) {
  if (!g_v_.trained() || g_v_.inputDimension() != 1) {
    throw std::invalid_argument("ContactMotionDetector: g_v must be a trained regressor of one input (Kps)");
  }
  if (!(params_.threshold >= 0.0) || !std::isfinite(params_.threshold)) {
    throw std::invalid_argument("ContactMotionParams.threshold: must be finite and >= 0");
  }
  if (!(params_.max_stiffness >= 0.0 && params_.max_stiffness <= 1.0)) {
    throw std::invalid_argument("ContactMotionParams.max_stiffness: must be in [0, 1]");
  }
}

ContactMotionDetector ContactMotionDetector::loadDefault(const ContactMotionParams& params) {
  return ContactMotionDetector(SupportVectorRegressor::load(dataPath(defaultFile()), 1), params);
}

double ContactMotionDetector::expectedSpeed(double kps) const noexcept {
  Eigen::Matrix<double, 1, 1> x;
  x[0] = std::clamp(kps, 0.0, 1.0);
  double v = 0.0;
  if (g_v_.predict(x, v) != Status::ok) return 0.0;
  return std::max(0.0, v);
}

ContactMotionResult ContactMotionDetector::update(double hand_speed, double kps) const noexcept {
  ContactMotionResult r;
  if (!std::isfinite(hand_speed) || hand_speed < 0.0 || !(kps >= 0.0 && kps <= 1.0)) {
    r.status = Status::invalid_input;
    return r;
  }
  r.status = Status::ok;
  r.speed = hand_speed;
  r.expected = expectedSpeed(kps);
  r.excess = hand_speed - r.expected;       // ‖JΘ̇‖ − g_v(Kps), §7.2.1
  r.active = kps <= params_.max_stiffness;  // "ContactDetect ignores detections when Kps > 0.5"
  r.contact = r.active && r.excess > params_.threshold;
  return r;
}

// --- histograms -------------------------------------------------------------------------------------

int ErrorHistogram::binOf(double e) const noexcept {
  const int n = bins();
  if (n <= 0 || !std::isfinite(e)) return -1;
  const int b = static_cast<int>(std::floor((e - min) / (max - min) * n));
  return std::clamp(b, 0, n - 1);
}

void ErrorHistogram::add(double e) noexcept {
  const int b = binOf(e);
  if (b >= 0) counts[static_cast<std::size_t>(b)] += 1.0;
}

double ErrorHistogram::total() const noexcept {
  double s = 0.0;
  for (double c : counts) s += c;
  return s;
}

double ErrorHistogram::density(double e) const noexcept {
  const int b = binOf(e);
  if (b < 0) return 0.0;
  const double width = (max - min) / bins();
  return (counts[static_cast<std::size_t>(b)] + 1.0) / ((total() + bins()) * width);  // add-one smoothing
}

namespace {

json histogramJson(const ErrorHistogram& h) { return {{"min", h.min}, {"max", h.max}, {"counts", h.counts}}; }

ErrorHistogram histogramFrom(const json& j, const std::string& key, const std::string& file) {
  if (!j.is_object()) throw ModelError(file, key, "must be an object");
  for (const char* k : {"min", "max", "counts"}) {
    if (!j.contains(k)) throw ModelError(file, key + "." + k, "is missing");
  }
  if (!j["min"].is_number() || !j["max"].is_number()) throw ModelError(file, key, "min and max must be numbers");
  ErrorHistogram h;
  h.min = j["min"].get<double>();
  h.max = j["max"].get<double>();
  if (!std::isfinite(h.min) || !std::isfinite(h.max) || !(h.max > h.min))
    throw ModelError(file, key, "needs finite min < max");
  const json& c = j["counts"];
  if (!c.is_array() || c.empty()) throw ModelError(file, key + ".counts", "must be a non-empty array of numbers");
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c[i].is_number() || !(c[i].get<double>() >= 0.0)) {
      throw ModelError(file, key + ".counts[" + std::to_string(i) + "]", "must be a number >= 0");
    }
    h.counts.push_back(c[i].get<double>());
  }
  return h;
}

}  // namespace

void ContactForceModel::save(const std::string& path) const {
  json j;
  j["format"] = "domo-contact-histograms";
  j["version"] = 1;
  j["joints"] = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow_pitch", "wrist_roll", "wrist_pitch"};
  json jf = json::array(), jc = json::array();
  for (std::size_t i = 0; i < 6; ++i) {
    jf.push_back(histogramJson(free[i]));
    jc.push_back(histogramJson(contact[i]));
  }
  j["free"] = jf;
  j["contact"] = jc;
  j["signals"] = signals;
  j["threshold"] = threshold;
  j["provenance"] = {{"program", provenance.program},
                     {"seed", provenance.seed},
                     {"description", provenance.description},
                     {"samples", provenance.samples}};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("ContactForceModel::save: cannot open " + path);
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error("ContactForceModel::save: write failed for " + path);
}

ContactForceModel ContactForceModel::load(const std::string& path) {
  return detail::guardJson(path, [&]() -> ContactForceModel {
    const json j = detail::readModelFile(path, "domo-contact-histograms");
    ContactForceModel m;
    for (const char* key : {"free", "contact", "signals", "threshold"}) {
      if (!j.contains(key)) throw ModelError(path, key, "is missing");
      if (!j[key].is_array() || j[key].size() != 6)
        throw ModelError(path, key, "must be an array of 6 (one per arm joint)");
    }
    for (std::size_t i = 0; i < 6; ++i) {
      const std::string idx = "[" + std::to_string(i) + "]";
      m.free[i] = histogramFrom(j["free"][i], "free" + idx, path);
      m.contact[i] = histogramFrom(j["contact"][i], "contact" + idx, path);
      if (!j["signals"][i].is_boolean()) throw ModelError(path, "signals" + idx, "must be true or false");
      m.signals[i] = j["signals"][i].get<bool>();
      if (!j["threshold"][i].is_number() || !(j["threshold"][i].get<double>() >= 0.0) ||
          !std::isfinite(j["threshold"][i].get<double>())) {
        throw ModelError(path, "threshold" + idx, "must be a finite number >= 0");
      }
      m.threshold[i] = j["threshold"][i].get<double>();
    }
    if (j.contains("provenance") && j["provenance"].is_object()) {
      const json& p = j["provenance"];
      if (p.contains("program") && p["program"].is_string()) m.provenance.program = p["program"].get<std::string>();
      if (p.contains("seed") && p["seed"].is_number_unsigned()) m.provenance.seed = p["seed"].get<std::uint64_t>();
      if (p.contains("description") && p["description"].is_string())
        m.provenance.description = p["description"].get<std::string>();
      if (p.contains("samples") && p["samples"].is_number_unsigned())
        m.provenance.samples = p["samples"].get<std::size_t>();
    }
    return m;
  });
}

// --- force ------------------------------------------------------------------------------------------

ContactForceDetector::ContactForceDetector(const body::ArmModel& arm, ContactForceModel model,
                                           const ContactForceParams& params)
    : arm_(&arm), model_(std::move(model)), params_(params) {
  for (std::size_t i = 0; i < 6; ++i) {
    if (model_.free[i].bins() == 0 || model_.contact[i].bins() == 0) {
      throw std::invalid_argument("ContactForceDetector: joint " + std::to_string(i) + " has an empty histogram");
    }
  }
  if (!(params_.acceleration_time_constant >= 0.0) || !(params_.error_time_constant >= 0.0)) {
    throw std::invalid_argument("ContactForceParams: time constants must be >= 0");
  }
  if (!(params_.max_contact_posterior_free > 0.0 && params_.max_contact_posterior_free <= 1.0)) {
    throw std::invalid_argument("ContactForceParams.max_contact_posterior_free: must be in (0, 1]");
  }
}

void ContactForceDetector::reset() noexcept {
  have_previous_ = false;
  have_error_ = false;
  qdd_.setZero();
  filtered_error_.setZero();
}

ContactForceResult ContactForceDetector::update(const ArmVec& q, const ArmVec& qd, const ArmVec& tau_sensed,
                                                double t) noexcept {
  ContactForceResult r;
  if (!q.allFinite() || !qd.allFinite() || !tau_sensed.allFinite() || !std::isfinite(t)) {
    r.status = Status::invalid_input;
    return r;
  }
  if (!have_previous_ || !(t > t_prev_)) {
    have_previous_ = true;
    t_prev_ = t;
    qd_prev_ = qd;
    r.status = Status::no_estimate;
    return r;
  }
  const double dt = t - t_prev_;
  qdd_ += lowPassGain(dt, params_.acceleration_time_constant) * ((qd - qd_prev_) / dt - qdd_);
  qd_prev_ = qd;
  t_prev_ = t;
  r.tau_dyn = arm_->inverseDynamics(q, qdd_);  // τ_dyn = M(Θ)Θ̈ + G(Θ), V = 0 (§7.2.2)
  raw_error_ = r.tau_dyn - tau_sensed;         // τ_dyn − τ_sense
  if (!have_error_) {
    filtered_error_ = raw_error_;
    have_error_ = true;
  } else {
    filtered_error_ += lowPassGain(dt, params_.error_time_constant) * (raw_error_ - filtered_error_);
  }
  r.error = filtered_error_ - tare_;
  r.status = Status::ok;
  for (std::size_t i = 0; i < 6; ++i) {
    if (!model_.signals[i]) continue;
    const double e = r.error[static_cast<Eigen::Index>(i)];
    if (std::abs(e) <= model_.threshold[i]) continue;
    const double pf = model_.free[i].density(e), pc = model_.contact[i].density(e);
    // Equal priors: contact when the error is unlikely to come from reaching dynamics (Fig. 7-4).
    const double posterior_free = pf / (pf + pc);
    r.joint_contact[i] = posterior_free < params_.max_contact_posterior_free;
    r.contact = r.contact || r.joint_contact[i];
  }
  return r;
}

// --- ContactDetect ----------------------------------------------------------------------------------

ContactDetect::ContactDetect(const body::ArmModel& arm, ContactMotionDetector motion, ContactForceDetector force,
                             const ContactDetectParams& params)
    : arm_(&arm), motion_(std::move(motion)), force_(std::move(force)), params_(params) {
  if (!(params_.force_min_stiffness >= 0.0 && params_.force_min_stiffness <= 1.0)) {
    throw std::invalid_argument("ContactDetectParams.force_min_stiffness: must be in [0, 1]");
  }
}

ContactDetect ContactDetect::loadDefault(const body::ArmModel& arm, const ContactDetectParams& params) {
  return ContactDetect(arm, ContactMotionDetector::loadDefault(),
                       ContactForceDetector(arm, ContactForceModel::load(dataPath(ContactForceModel::defaultFile()))),
                       params);
}

ContactResult ContactDetect::update(const ArmVec& q, const ArmVec& qd, const ArmVec& tau_sensed, double kps,
                                    double t) noexcept {
  ContactResult r;
  r.motion = motion_.update(q.allFinite() && qd.allFinite() ? handSpeed(*arm_, q, qd) : NAN, kps);
  r.force = force_.update(q, qd, tau_sensed, t);
  if (r.motion.status == Status::invalid_input || r.force.status == Status::invalid_input) {
    r.status = Status::invalid_input;
    return r;
  }
  r.status = r.force.status == Status::ok ? Status::ok : Status::no_estimate;
  const bool force_allowed = kps >= params_.force_min_stiffness;
  if (r.motion.contact) {
    r.contact = true;
    r.source = ContactSource::motion;
  } else if (force_allowed && r.force.status == Status::ok && r.force.contact) {
    r.contact = true;
    r.source = ContactSource::force;
  }
  return r;
}

}  // namespace domo::learning

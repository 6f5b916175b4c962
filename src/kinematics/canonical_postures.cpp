// Canonical arm postures: k-means over recorded postures, FCL-checked look-up table, φ smoothing
// (thesis §4.3.3).
#include "domo/kinematics/canonical_postures.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "domo/body/joints.hpp"
#include "domo/body/self_collision.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"

namespace domo::kinematics {

namespace {

double squaredDistance(const ArmVec& a, const ArmVec& b, int dims) noexcept {
  double s = 0.0;
  for (Eigen::Index i = 0; i < dims; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

std::string headerRow(body::Side side) {
  std::string h;
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    if (i) h += ",";
    h += std::string(body::kJointNames[body::armBegin(side) + i]);
  }
  return h;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::vector<ArmVec> clusterPostures(const std::vector<ArmVec>& samples, const PostureClusteringParams& p) {
  if (p.k < 1) throw std::invalid_argument("PostureClusteringParams: k must be >= 1");
  if (p.dimensions < 1 || p.dimensions > 6)
    throw std::invalid_argument("PostureClusteringParams: dimensions must be in 1..6");
  if (p.max_iterations < 1) throw std::invalid_argument("PostureClusteringParams: max_iterations must be >= 1");
  if (samples.size() < static_cast<std::size_t>(p.k)) {
    throw std::invalid_argument("clusterPostures: " + std::to_string(samples.size()) +
                                " samples for k = " + std::to_string(p.k));
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].allFinite())
      throw std::invalid_argument("clusterPostures: sample " + std::to_string(i) + " is not finite");
  }
  const std::size_t n = samples.size();
  const std::size_t k = static_cast<std::size_t>(p.k);
  Rng rng(p.seed);
  // k-means++ seeding (Arthur & Vassilvitskii 2007)
  std::vector<ArmVec> centres;
  centres.reserve(k);
  centres.push_back(samples[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(n) - 1))]);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  while (centres.size() < k) {
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], squaredDistance(samples[i], centres.back(), p.dimensions));
      total += d2[i];
    }
    std::size_t pick = n - 1;
    if (total > 0.0) {
      double r = rng.uniform(0.0, total);
      for (std::size_t i = 0; i < n; ++i) {
        r -= d2[i];
        if (r <= 0.0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(n) - 1));
    }
    centres.push_back(samples[pick]);
  }
  // Lloyd iterations
  std::vector<std::size_t> label(n, k);
  std::vector<ArmVec> sum(k);
  std::vector<std::size_t> count(k);
  for (int it = 0; it < p.max_iterations; ++it) {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < k; ++c) {
        const double d = squaredDistance(samples[i], centres[c], p.dimensions);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      if (label[i] != best) {
        label[i] = best;
        changed = true;
      }
    }
    if (!changed) break;
    for (std::size_t c = 0; c < k; ++c) {
      sum[c].setZero();
      count[c] = 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      sum[label[i]] += samples[i];
      ++count[label[i]];
    }
    for (std::size_t c = 0; c < k; ++c) {
      if (count[c] > 0) {
        centres[c] = sum[c] / static_cast<double>(count[c]);
        continue;
      }
      // an empty cluster takes the sample farthest from its centre
      std::size_t far = 0;
      double fd = -1.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = squaredDistance(samples[i], centres[label[i]], p.dimensions);
        if (d > fd) {
          fd = d;
          far = i;
        }
      }
      centres[c] = samples[far];
      label[far] = c;
    }
  }
  return centres;
}

std::vector<ArmVec> readPostureFile(const std::string& path, body::Side side) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the posture file");
  const std::string expected = headerRow(side);
  std::vector<ArmVec> out;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!header) {
      if (t != expected) {
        throw std::runtime_error(where + "header row must be '" + expected + "' (the " +
                                 std::string(body::sideName(side)) + " arm's joints), got '" + t + "'");
      }
      header = true;
      continue;
    }
    std::stringstream ss(t);
    std::string field;
    ArmVec q;
    int col = 0;
    while (std::getline(ss, field, ',')) {
      if (col >= 6) throw std::runtime_error(where + "more than 6 values");
      const std::string v = trim(field);
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || end != v.c_str() + v.size()) {
        throw std::runtime_error(where + "value " + std::to_string(col + 1) + " ('" + v + "') is not a number");
      }
      if (!std::isfinite(x)) throw std::runtime_error(where + "value " + std::to_string(col + 1) + " is not finite");
      if (std::abs(x) > kMaxPostureAngle) {
        throw std::runtime_error(where + "value " + std::to_string(col + 1) + " is beyond ±2π rad");
      }
      q[col++] = x;
    }
    if (col != 6) throw std::runtime_error(where + "expected 6 values, got " + std::to_string(col));
    if (out.size() >= kMaxPostureRows) {
      throw std::runtime_error(where + "more than " + std::to_string(kMaxPostureRows) + " postures");
    }
    out.push_back(q);
  }
  if (!header) throw std::runtime_error(path + ": no header row (expected '" + expected + "')");
  if (out.empty()) throw std::runtime_error(path + ": no postures");
  return out;
}

void writePostureFile(const std::string& path, body::Side side, const std::vector<ArmVec>& postures,
                      const std::vector<std::string>& comment_lines, int decimals) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write the posture file");
  for (const std::string& c : comment_lines) f << "# " << c << "\n";
  f << headerRow(side) << "\n";
  char buf[64];
  for (const ArmVec& q : postures) {
    for (Eigen::Index i = 0; i < 6; ++i) {
      std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 17), q[i]);
      f << (i ? "," : "") << buf;
    }
    f << "\n";
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

CanonicalPostures::CanonicalPostures(const SwivelIK& ik, const body::RobotModel& model,
                                     const std::vector<ArmVec>& postures, const CanonicalPosturesParams& params)
    : side_(ik.arm().side()), params_(params) {
  if (!std::isfinite(params.collision_margin) || params.collision_margin < 0.0) {
    throw std::invalid_argument("CanonicalPosturesParams: collision_margin must be finite and >= 0");
  }
  if (postures.empty()) throw std::invalid_argument("CanonicalPostures: no postures");
  body::SelfCollisionParams cp;
  cp.arm_vs_body = true;
  cp.arm_vs_arm = false;  // the other arm's posture is not part of this one
  cp.compute_distance = true;
  body::SelfCollision collision(model, cp);
  VecX q29 = VecX::Zero(static_cast<Eigen::Index>(body::kJointCount));
  const auto begin = static_cast<Eigen::Index>(body::armBegin(side_));
  const ArmVec& lo = ik.arm().lowerLimits();
  const ArmVec& hi = ik.arm().upperLimits();
  postures_.reserve(postures.size());
  for (std::size_t i = 0; i < postures.size(); ++i) {
    const ArmVec& q = postures[i];
    if (!q.allFinite())
      throw std::invalid_argument("CanonicalPostures: posture " + std::to_string(i) + " is not finite");
    CanonicalPosture c;
    c.q = q;
    ik.elbowAndWrist(q, c.elbow, c.hand);
    c.phi = ik.swivelAngle(c.elbow, c.hand);
    c.within_limits = ((q.array() >= lo.array()) && (q.array() <= hi.array())).all();
    q29.segment<6>(begin) = q;
    const body::SelfCollisionResult r = collision.check(q29);
    c.clearance = r.inCollision() ? std::min(0.0, r.min_distance) : r.min_distance;
    c.collision_free = !r.inCollision() && r.min_distance > params.collision_margin;
    postures_.push_back(c);
    if (c.usable()) {
      usable_.push_back(static_cast<int>(i));
      usable_hands_.push_back(c.hand);
    }
  }
}

CanonicalPostures CanonicalPostures::learn(const SwivelIK& ik, const body::RobotModel& model,
                                           const std::vector<ArmVec>& samples,
                                           const PostureClusteringParams& clustering,
                                           const CanonicalPosturesParams& params) {
  return CanonicalPostures(ik, model, clusterPostures(samples, clustering), params);
}

CanonicalPostures CanonicalPostures::load(const SwivelIK& ik, const body::RobotModel& model, const std::string& path,
                                          const CanonicalPosturesParams& params) {
  return CanonicalPostures(ik, model, readPostureFile(path, ik.arm().side()), params);
}

CanonicalPostures CanonicalPostures::loadDefault(const SwivelIK& ik, const body::RobotModel& model,
                                                 const CanonicalPosturesParams& params) {
  return load(ik, model, dataPath(defaultFile(ik.arm().side())), params);
}

std::string CanonicalPostures::defaultFile(body::Side side) {
  return "postures/" + std::string(body::sideName(side)) + "_arm_canonical.csv";
}

std::string CanonicalPostures::samplesFile(body::Side side) {
  return "postures/" + std::string(body::sideName(side)) + "_arm_samples.csv";
}

CanonicalMatch CanonicalPostures::nearest(const Vec3& x) const noexcept {
  CanonicalMatch m;
  if (!x.allFinite()) {
    m.status = Status::invalid_input;
    return m;
  }
  if (usable_hands_.empty()) return m;  // no_estimate
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < usable_hands_.size(); ++i) {
    const double d = (usable_hands_[i] - x).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  m.status = Status::ok;
  m.index = usable_[best];
  m.phi = postures_[static_cast<std::size_t>(m.index)].phi;
  m.distance = std::sqrt(bd);
  return m;
}

double SwivelSmoother::update(double target, double dt) noexcept {
  if (!std::isfinite(target) || !std::isfinite(dt) || dt < 0.0) return value_;
  if (!initialized_) {
    value_ = target;
    initialized_ = true;
    return value_;
  }
  const double err = wrapAngle(target - value_);
  double step = p_.time_constant > 0.0 ? (1.0 - std::exp(-dt / p_.time_constant)) * err : err;
  if (p_.max_rate > 0.0) step = std::clamp(step, -p_.max_rate * dt, p_.max_rate * dt);
  value_ = wrapAngle(value_ + step);
  return value_;
}

IkSolution solveAtNearestPosture(const SwivelIK& ik, const CanonicalPostures& postures, const Vec3& x,
                                 const Vec2& wrist) noexcept {
  const CanonicalMatch m = postures.nearest(x);
  if (!m.ok()) {
    IkSolution none;
    none.status = IkStatus::invalid_input;
    none.target = x;
    return none;
  }
  return ik.solveWithinLimits(x, m.phi, wrist, postures.postures()[static_cast<std::size_t>(m.index)].q);
}

}  // namespace domo::kinematics

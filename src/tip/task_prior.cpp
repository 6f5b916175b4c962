// The task-specific prior p(x_t | q), thesis §9.4.1-9.4.2: the histogram binning of Eq. 9.11 and the
// density of Eq. 9.12, each cited where it is implemented.
#include "domo/tip/task_prior.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "domo/core/se3.hpp"
#include "domo/tip/ray_geometry.hpp"

namespace domo::tip {

namespace {

// What is wrong with p ("TaskPriorParams: ..."), empty when nothing is.
std::string problemOf(const TaskPriorParams& p) {
  const std::string what = [&]() -> std::string {
    if (!(p.k_ray > 0.0) || !std::isfinite(p.k_ray)) return "k_ray must be > 0";
    if (!(p.min_wrist_rotation >= 0.0) || !std::isfinite(p.min_wrist_rotation)) {
      return "min_wrist_rotation must be >= 0";
    }
    if (p.k_b < 1 || p.k_b > 1024) return "k_b must be in [1, 1024]";
    if (!(p.k_d > 0.0) || !std::isfinite(p.k_d)) return "k_d must be > 0";
    if (!(p.min_radius >= 0.0) || !(p.max_radius > p.min_radius) || !std::isfinite(p.max_radius)) {
      return "need 0 <= min_radius < max_radius";
    }
    if (p.kmeans_iterations < 1) return "kmeans_iterations must be >= 1";
    if (!(p.kmeans_separation >= 0.0) || !std::isfinite(p.kmeans_separation)) return "kmeans_separation must be >= 0";
    return {};
  }();
  return what.empty() ? what : "TaskPriorParams: " + what;
}

bool validCategory(const std::string& c) {
  if (c.empty()) return false;
  return std::all_of(c.begin(), c.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
  });
}

// What is wrong with a category name, empty when nothing is.
std::string categoryProblem(const std::string& c) {
  if (validCategory(c)) return {};
  return "TaskPrior: category '" + c + "' must be non-empty and use only letters, digits, '_' and '-'";
}

}  // namespace

void TaskPriorParams::validate() const {
  const std::string problem = problemOf(*this);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

std::vector<Vec3> collectRayPairCandidates(const vision::CameraIntrinsics& camera,
                                           const std::vector<TipObservation>& detections, const TaskPriorParams& p,
                                           RayPairStats* stats) {
  p.validate();
  const vision::PinholeCamera cam(camera);
  std::vector<Ray> rays;
  std::vector<Mat3> rot;
  rays.reserve(detections.size());
  rot.reserve(detections.size());
  for (const TipObservation& o : detections) {
    if (!o.finite()) continue;
    rays.push_back(handRay(cam, o.pixel, o.T_C_H));
    rot.push_back(o.T_C_H.linear());
  }
  RayPairStats s;
  std::vector<Vec3> out;
  const double cos_min = std::cos(p.min_wrist_rotation);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    for (std::size_t j = i + 1; j < rays.size(); ++j) {
      ++s.pairs;
      // §9.4.2: discard pairs seen from wrist postures less than 15° apart (near-parallel rays).
      const double c = 0.5 * ((rot[i].transpose() * rot[j]).trace() - 1.0);
      if (c > cos_min) {
        ++s.small_rotation;
        continue;
      }
      const auto cp = closestPointsBetweenRays(rays[i], rays[j]);
      if (!cp) {
        ++s.not_on_rays;
        continue;
      }
      if (cp->distance > p.k_ray) {
        ++s.too_far_apart;
        continue;
      }
      ++s.accepted;
      out.push_back(cp->midpoint);
    }
  }
  if (stats) *stats = s;
  return out;
}

namespace {

// Lloyd's 2-means from the given centres, each point weighted. Returns the label of every point.
std::vector<int> twoMeans(const std::vector<Vec3>& X, const std::vector<double>& weight, int iterations,
                          Vec3 centre[2]) {
  std::vector<int> label(X.size(), -1);
  for (int it = 0; it < iterations; ++it) {
    bool changed = false;
    for (std::size_t i = 0; i < X.size(); ++i) {
      const int l = (X[i] - centre[0]).squaredNorm() <= (X[i] - centre[1]).squaredNorm() ? 0 : 1;
      changed = changed || l != label[i];
      label[i] = l;
    }
    if (!changed) break;
    Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()};
    double mass[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < X.size(); ++i) {
      sum[label[i]] += weight[i] * X[i];
      mass[label[i]] += weight[i];
    }
    for (int k = 0; k < 2; ++k) {
      if (mass[k] > 0.0) centre[k] = sum[k] / mass[k];
    }
  }
  return label;
}

}  // namespace

TaskPrior::TaskPrior(std::string category, const TaskPriorParams& p) : category_(std::move(category)), p_(p) {
  const std::string problem = categoryProblem(category_);
  if (!problem.empty()) throw std::invalid_argument(problem);
  p_.validate();
}

double TaskPrior::weight(const Vec3& x) const noexcept {
  // Eq. 9.12 (§9.4.1)
  // w(x): 1 for 50 mm < ‖x‖ < 500 mm, 0 otherwise.
  const double r = x.norm();
  return r > p_.min_radius && r < p_.max_radius ? 1.0 : 0.0;
}

std::optional<TaskPrior::BinIndex> TaskPrior::binOf(const Vec3& x) const noexcept {
  // Eq. 9.11 (§9.4.1)
  // b_p: bins of side k_d / k_b over the cube [−k_d/2, k_d/2)³ centred on the hand.
  const double h = p_.k_d / p_.k_b;
  BinIndex b{};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(x[a])) return std::nullopt;
    const double v = std::floor((x[a] + 0.5 * p_.k_d) / h);
    if (v < 0.0 || v >= p_.k_b) return std::nullopt;
    b[a] = static_cast<int>(v);
  }
  return b;
}

Vec3 TaskPrior::binCentre(const BinIndex& b) const noexcept {
  const double h = p_.k_d / p_.k_b;
  return Vec3(-0.5 * p_.k_d + (b[0] + 0.5) * h, -0.5 * p_.k_d + (b[1] + 0.5) * h, -0.5 * p_.k_d + (b[2] + 0.5) * h);
}

std::uint32_t TaskPrior::linear(const BinIndex& b) const noexcept {
  const auto k = static_cast<std::uint32_t>(p_.k_b);
  return (static_cast<std::uint32_t>(b[0]) * k + static_cast<std::uint32_t>(b[1])) * k +
         static_cast<std::uint32_t>(b[2]);
}

TaskPrior::BinIndex TaskPrior::unlinear(std::uint32_t i) const noexcept {
  const auto k = static_cast<std::uint32_t>(p_.k_b);
  return BinIndex{static_cast<int>(i / (k * k)), static_cast<int>((i / k) % k), static_cast<int>(i % k)};
}

bool TaskPrior::add(const Vec3& x) {
  const double w = weight(x);
  const auto b = binOf(x);
  if (!(w > 0.0) || !b) return false;
  const std::uint32_t key = linear(*b);
  auto it = std::lower_bound(bins_.begin(), bins_.end(), key,
                             [](const std::pair<std::uint32_t, double>& e, std::uint32_t k) { return e.first < k; });
  if (it != bins_.end() && it->first == key) {
    it->second += w;
  } else {
    bins_.insert(it, {key, w});
  }
  total_ += w;
  updateArgmax();
  return true;
}

void TaskPrior::updateArgmax() {
  x_q_.reset();
  double best = 0.0;
  for (const auto& [key, w] : bins_) {
    if (w > best) {  // ties go to the lowest index: deterministic
      best = w;
      x_q_ = binCentre(unlinear(key));
    }
  }
}

double TaskPrior::probability(const Vec3& x) const noexcept {
  // Eq. 9.12 (§9.4.1)
  // p(x_t | q) ≈ Σ_x w(x) b_p(x, x_t) / Σ_x w(x): the weight of x_t's bin over the total.
  const auto b = binOf(x);
  if (!b || !(total_ > 0.0)) return 0.0;
  const std::uint32_t key = linear(*b);
  auto it = std::lower_bound(bins_.begin(), bins_.end(), key,
                             [](const std::pair<std::uint32_t, double>& e, std::uint32_t k) { return e.first < k; });
  return it != bins_.end() && it->first == key ? it->second / total_ : 0.0;
}

void TaskPrior::accumulate(const std::vector<Vec3>& points) {
  // Sorted bin keys, merged into the occupied bins: O(n log n).
  std::vector<std::uint32_t> keys;
  keys.reserve(points.size());
  for (const Vec3& x : points) {
    const auto b = binOf(x);
    if (b && weight(x) > 0.0) keys.push_back(linear(*b));
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::pair<std::uint32_t, double>> merged;
  merged.reserve(bins_.size() + keys.size());
  std::size_t a = 0;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    while (a < bins_.size() && bins_[a].first < keys[i]) merged.push_back(bins_[a++]);
    double w = static_cast<double>(j - i);
    if (a < bins_.size() && bins_[a].first == keys[i]) w += bins_[a++].second;
    merged.push_back({keys[i], w});
    total_ += static_cast<double>(j - i);
    i = j;
  }
  while (a < bins_.size()) merged.push_back(bins_[a++]);
  bins_ = std::move(merged);
  updateArgmax();
}

TaskPrior TaskPrior::fromCandidates(std::string category, const std::vector<Vec3>& X_q, const TaskPriorParams& p,
                                    TaskPriorClusters* clusters) {
  TaskPrior prior(std::move(category), p);
  TaskPriorClusters cl;
  std::vector<Vec3> valid;
  valid.reserve(X_q.size());
  for (const Vec3& x : X_q) {
    if (x.allFinite() && prior.weight(x) > 0.0 && prior.binOf(x)) {
      valid.push_back(x);
    } else {
      cl.outside.push_back(x);
    }
  }
  if (p.drop_hand_cluster && valid.size() >= 2) {
    // The 2-means starts from the two strongest histogram modes at least kmeans_separation apart
    // (ours: a deterministic start on the tip and the hand clusters, not on scattered false
    // intersections).
    TaskPrior all(prior.category_, p);
    all.accumulate(valid);
    std::vector<std::pair<double, std::uint32_t>> modes;
    for (const auto& [key, w] : all.bins_) modes.push_back({w, key});
    std::stable_sort(modes.begin(), modes.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    Vec3 centre[2];
    centre[0] = all.binCentre(all.unlinear(modes.front().second));
    centre[1] = centre[0];
    bool second = false;
    for (const auto& [w, key] : modes) {
      const Vec3 c = all.binCentre(all.unlinear(key));
      if ((c - centre[0]).norm() >= p.kmeans_separation) {
        centre[1] = c;
        second = true;
        break;
      }
    }
    if (second) {
      // Each candidate weighs as much as its bin (ours): scattered false intersections, alone in
      // their bins, then barely move the means off the modes.
      std::vector<double> density(valid.size());
      for (std::size_t i = 0; i < valid.size(); ++i) density[i] = all.probability(valid[i]) * all.totalWeight();
      const std::vector<int> label = twoMeans(valid, density, p.kmeans_iterations, centre);
      const int hand = centre[0].norm() <= centre[1].norm() ? 0 : 1;  // §9.4.2: the cluster nearest the hand
      cl.centres[0] = centre[1 - hand];
      cl.centres[1] = centre[hand];
      for (std::size_t i = 0; i < valid.size(); ++i) (label[i] == hand ? cl.dropped : cl.kept).push_back(valid[i]);
    } else {
      cl.kept = valid;  // a single mode: nothing to drop
      cl.centres[0] = centre[0];
    }
  } else {
    cl.kept = valid;
  }
  prior.accumulate(cl.kept);  // the sums of Eq. 9.12, w(x) = 1 on every kept candidate
  if (clusters) *clusters = std::move(cl);
  return prior;
}

TaskPrior TaskPrior::learn(std::string category, const vision::CameraIntrinsics& camera,
                           const std::vector<std::vector<TipObservation>>& objects, const TaskPriorParams& p,
                           TaskPriorClusters* clusters, RayPairStats* stats) {
  std::vector<Vec3> X;
  RayPairStats total;
  for (const auto& detections : objects) {
    RayPairStats s;
    const std::vector<Vec3> c = collectRayPairCandidates(camera, detections, p, &s);
    X.insert(X.end(), c.begin(), c.end());
    total.pairs += s.pairs;
    total.small_rotation += s.small_rotation;
    total.not_on_rays += s.not_on_rays;
    total.too_far_apart += s.too_far_apart;
    total.accepted += s.accepted;
  }
  if (stats) *stats = total;
  return fromCandidates(std::move(category), X, p, clusters);
}

void TaskPrior::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("TaskPrior::save: cannot open " + path);
  out.precision(17);
  out << "domo-task-prior 1\n";
  out << "category " << category_ << "\n";
  out << "k_ray " << p_.k_ray << "\n";
  out << "min_wrist_rotation " << p_.min_wrist_rotation << "\n";
  out << "k_b " << p_.k_b << "\n";
  out << "k_d " << p_.k_d << "\n";
  out << "min_radius " << p_.min_radius << "\n";
  out << "max_radius " << p_.max_radius << "\n";
  out << "drop_hand_cluster " << (p_.drop_hand_cluster ? 1 : 0) << "\n";
  out << "kmeans_iterations " << p_.kmeans_iterations << "\n";
  out << "kmeans_separation " << p_.kmeans_separation << "\n";
  if (x_q_) {
    out << "x_q " << x_q_->x() << ' ' << x_q_->y() << ' ' << x_q_->z() << "\n";
  } else {
    out << "x_q none\n";
  }
  out << "bins " << bins_.size() << "\n";
  for (const auto& [key, w] : bins_) {
    const BinIndex b = unlinear(key);
    out << b[0] << ' ' << b[1] << ' ' << b[2] << ' ' << w << "\n";
  }
  if (!out) throw std::runtime_error("TaskPrior::save: write failed for " + path);
}

TaskPrior TaskPrior::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("TaskPrior::load(" + path + "): cannot open file");
  int line_no = 0;
  std::string line;
  auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error("TaskPrior::load(" + path + "): line " + std::to_string(line_no) + ": " + what);
  };
  auto next = [&](const std::string& key) -> std::istringstream {
    if (!std::getline(in, line)) {
      ++line_no;
      fail("missing '" + key + "'");
    }
    ++line_no;
    std::istringstream ss(line);
    std::string k;
    ss >> k;
    if (k != key) fail("expected '" + key + "', found '" + k + "'");
    return ss;
  };
  auto expectEnd = [&](std::istringstream& ss, const std::string& key) {
    std::string rest;
    if (ss.fail() || (ss >> rest)) fail("malformed value of '" + key + "'");
  };
  {
    auto ss = next("domo-task-prior");
    int version = 0;
    ss >> version;
    if (ss.fail() || version != 1) fail("not a domo-task-prior version 1 file");
  }
  std::string category;
  {
    auto ss = next("category");
    ss >> category;
    expectEnd(ss, "category");
  }
  TaskPriorParams p;
  {
    auto ss = next("k_ray");
    ss >> p.k_ray;
    expectEnd(ss, "k_ray");
  }
  {
    auto ss = next("min_wrist_rotation");
    ss >> p.min_wrist_rotation;
    expectEnd(ss, "min_wrist_rotation");
  }
  {
    auto ss = next("k_b");
    ss >> p.k_b;
    expectEnd(ss, "k_b");
  }
  {
    auto ss = next("k_d");
    ss >> p.k_d;
    expectEnd(ss, "k_d");
  }
  {
    auto ss = next("min_radius");
    ss >> p.min_radius;
    expectEnd(ss, "min_radius");
  }
  {
    auto ss = next("max_radius");
    ss >> p.max_radius;
    expectEnd(ss, "max_radius");
  }
  {
    auto ss = next("drop_hand_cluster");
    int v = -1;
    ss >> v;
    expectEnd(ss, "drop_hand_cluster");
    if (v != 0 && v != 1) fail("drop_hand_cluster must be 0 or 1");
    p.drop_hand_cluster = v == 1;
  }
  {
    auto ss = next("kmeans_iterations");
    ss >> p.kmeans_iterations;
    expectEnd(ss, "kmeans_iterations");
  }
  {
    auto ss = next("kmeans_separation");
    ss >> p.kmeans_separation;
    expectEnd(ss, "kmeans_separation");
  }
  // Checked here so that the error names the file and the line.
  if (const std::string problem = categoryProblem(category); !problem.empty()) fail(problem);
  if (const std::string problem = problemOf(p); !problem.empty()) fail(problem);
  TaskPrior prior(category, p);
  {
    // x_q is recomputed from the bins; the stored value is only checked for form.
    auto ss = next("x_q");
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (!(tok.size() == 1 && tok[0] == "none")) {
      if (tok.size() != 3) fail("x_q must be 'none' or three numbers");
      for (const std::string& t : tok) {
        std::istringstream vs(t);
        double v = 0.0;
        std::string rest;
        vs >> v;
        if (vs.fail() || (vs >> rest) || !std::isfinite(v)) fail("malformed x_q value '" + t + "'");
      }
    }
  }
  long count = -1;
  {
    auto ss = next("bins");
    ss >> count;
    expectEnd(ss, "bins");
    if (count < 0) fail("bin count must be >= 0");
  }
  for (long r = 0; r < count; ++r) {
    if (!std::getline(in, line)) {
      ++line_no;
      fail("expected " + std::to_string(count) + " bin rows, found " + std::to_string(r));
    }
    ++line_no;
    std::istringstream ss(line);
    BinIndex b{};
    double w = 0.0;
    ss >> b[0] >> b[1] >> b[2] >> w;
    std::string rest;
    if (ss.fail() || (ss >> rest)) fail("malformed bin row");
    for (int a = 0; a < 3; ++a) {
      if (b[a] < 0 || b[a] >= p.k_b) fail("bin index out of range [0, " + std::to_string(p.k_b) + ")");
    }
    if (!(w > 0.0) || !std::isfinite(w)) fail("bin weight must be > 0");
    const std::uint32_t key = prior.linear(b);
    if (!prior.bins_.empty() && prior.bins_.back().first >= key) fail("bins not in increasing order");
    prior.bins_.push_back({key, w});
    prior.total_ += w;
  }
  prior.updateArgmax();
  return prior;
}

void TaskPriorLibrary::add(TaskPrior prior) {
  const std::string c = prior.category();
  priors_.insert_or_assign(c, std::move(prior));
}

const TaskPrior* TaskPriorLibrary::find(const std::string& category) const noexcept {
  const auto it = priors_.find(category);
  return it == priors_.end() ? nullptr : &it->second;
}

std::vector<std::string> TaskPriorLibrary::categories() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : priors_) out.push_back(k);
  return out;
}

void TaskPriorLibrary::save(const std::string& directory) const {
  namespace fs = std::filesystem;
  if (!fs::is_directory(directory))
    throw std::runtime_error("TaskPriorLibrary::save: " + directory + " is not a directory");
  for (const auto& [c, prior] : priors_) prior.save((fs::path(directory) / (c + ".tipprior")).string());
}

TaskPriorLibrary TaskPriorLibrary::load(const std::string& directory) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(directory))
    throw std::runtime_error("TaskPriorLibrary::load: " + directory + " is not a directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(directory)) {
    if (e.is_regular_file() && e.path().extension() == ".tipprior") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  TaskPriorLibrary lib;
  for (const fs::path& f : files) {
    TaskPrior prior = TaskPrior::load(f.string());
    if (prior.category() != f.stem().string()) {
      throw std::runtime_error("TaskPriorLibrary::load(" + f.string() + "): category '" + prior.category() +
                               "' does not match the file name");
    }
    lib.add(std::move(prior));
  }
  return lib;
}

}  // namespace domo::tip

#pragma once
// The task-specific prior p(x_t | q), thesis §9.4 (Fig. 9-12, Eq. 9.11 and Eq. 9.12):
//   - every pair of tip detections of an object gives two rays in {H}; their closest points
//     x_α1, x_α2 (least squares, valid only on the rays) give a candidate x_m = (x_α1 + x_α2)/2 when
//     the rays pass within k_ray = 10 mm and the wrist turned at least 15° between the two views;
//   - candidates of all the task's objects form X_q; those with w(x) = 0 (‖x‖ ≤ 50 mm or ≥ 500 mm)
//     are dropped, X_q is split in two by k-means and the cluster nearest the hand is discarded
//     (detections on the hand when it occludes the tip); the 2-means starts from the two strongest
//     separated histogram modes (ours: the start is then the tip and the hand clusters, not the
//     scattered false intersections);
//   - the rest fill a k_b³ = 64³ histogram over a k_d = 500 mm cube centred on the hand (Eq. 9.11);
//     p(x_t | q) is the normalised bin weight (Eq. 9.12) and x_q its maximal bin.
// Priors are saved and loaded per task category (TaskPriorLibrary).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "domo/core/types.hpp"
#include "domo/tip/tip_likelihood.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::tip {

struct TaskPriorParams {
  double k_ray = 0.010;                // m, max distance between the two rays of a pair (§9.4.2)
  double min_wrist_rotation = 0.2618;  // rad, min hand rotation between the two views of a pair (15°, §9.4.2)
  int k_b = 64;                        // bins per side of the histogram (§9.4.2)
  double k_d = 0.5;                    // m, side of the histogram cube centred on the hand (§9.4.2)
  double min_radius = 0.05;            // m, w(x) = 0 for ‖x‖ <= min_radius (§9.4.1)
  double max_radius = 0.5;             // m, w(x) = 0 for ‖x‖ >= max_radius (§9.4.1)
  bool drop_hand_cluster = true;       // 2-means on X_q, discard the cluster nearest the hand (§9.4.2)
  int kmeans_iterations = 100;         // max Lloyd iterations of the 2-means (ours)
  double kmeans_separation = 0.04;     // m, the 2-means starts at the two strongest histogram modes
                                       // at least this far apart (ours)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What the ray-pair collection saw.
struct RayPairStats {
  long pairs = 0;           // n(n−1)/2 pairs considered
  long small_rotation = 0;  // rejected: wrist turned less than min_wrist_rotation
  long not_on_rays = 0;     // rejected: parallel rays or a closest point behind a focal point
  long too_far_apart = 0;   // rejected: rays farther apart than k_ray
  long accepted = 0;        // candidates x_m
};

/// §9.4.1: the candidates x_m from all pairs of one object's detections (O(n²)). Non-finite
/// observations are skipped.
std::vector<Vec3> collectRayPairCandidates(const vision::CameraIntrinsics& camera,
                                           const std::vector<TipObservation>& detections, const TaskPriorParams& p = {},
                                           RayPairStats* stats = nullptr);

/// How X_q was split by the 2-means (for plots and reports).
struct TaskPriorClusters {
  std::vector<Vec3> kept;                          // the distal cluster, histogrammed
  std::vector<Vec3> dropped;                       // the cluster nearest the hand
  std::vector<Vec3> outside;                       // w(x) = 0 or outside the cube
  Vec3 centres[2] = {Vec3::Zero(), Vec3::Zero()};  // means of the kept and the dropped cluster
};

class TaskPrior {
 public:
  using BinIndex = std::array<int, 3>;

  /// An empty prior (no x_q). Throws std::invalid_argument for a category that is empty or has
  /// characters other than letters, digits, '_' and '-', or for bad parameters.
  explicit TaskPrior(std::string category, const TaskPriorParams& p = {});

  /// §9.4: the prior from the candidates X_q of a task's objects.
  static TaskPrior fromCandidates(std::string category, const std::vector<Vec3>& X_q, const TaskPriorParams& p = {},
                                  TaskPriorClusters* clusters = nullptr);
  /// §9.4: the prior from each object's tip detections (collectRayPairCandidates on each).
  static TaskPrior learn(std::string category, const vision::CameraIntrinsics& camera,
                         const std::vector<std::vector<TipObservation>>& objects, const TaskPriorParams& p = {},
                         TaskPriorClusters* clusters = nullptr, RayPairStats* stats = nullptr);

  const std::string& category() const noexcept { return category_; }
  const TaskPriorParams& params() const noexcept { return p_; }

  /// x_q = argmax p(x_t | q): the centre of the heaviest bin; nullopt for an empty prior.
  const std::optional<Vec3>& expectedTip() const noexcept { return x_q_; }

  /// p(x_t | q), Eq. 9.12: the weight of x's bin over the total weight (0 outside the cube or empty).
  double probability(const Vec3& x_H) const noexcept;
  double totalWeight() const noexcept { return total_; }
  std::size_t occupiedBins() const noexcept { return bins_.size(); }

  /// w(x) of §9.4.1: 1 for min_radius < ‖x‖ < max_radius, else 0.
  double weight(const Vec3& x_H) const noexcept;
  /// The bin of x (Eq. 9.11), nullopt outside the cube.
  std::optional<BinIndex> binOf(const Vec3& x_H) const noexcept;
  Vec3 binCentre(const BinIndex& b) const noexcept;

  /// Adds one candidate with weight w(x) (no clustering). Returns false if it falls outside the
  /// cube, has zero weight or is not finite.
  bool add(const Vec3& x_H);
  /// Adds many candidates with weight w(x) (no clustering); O(n log n).
  void accumulate(const std::vector<Vec3>& points);

  /// Writes the prior as text. Throws std::runtime_error naming the file on failure.
  void save(const std::string& path) const;
  /// Reads a prior written by save(). Throws std::runtime_error naming the file, the line and the
  /// problem.
  static TaskPrior load(const std::string& path);

 private:
  std::uint32_t linear(const BinIndex& b) const noexcept;
  BinIndex unlinear(std::uint32_t i) const noexcept;
  void updateArgmax();

  std::string category_;
  TaskPriorParams p_;
  std::vector<std::pair<std::uint32_t, double>> bins_;  // occupied bins sorted by linear index
  double total_ = 0.0;
  std::optional<Vec3> x_q_;
};

/// Priors by task category, saved as one file per category (<directory>/<category>.tipprior).
class TaskPriorLibrary {
 public:
  void add(TaskPrior prior);
  const TaskPrior* find(const std::string& category) const noexcept;
  std::vector<std::string> categories() const;
  std::size_t size() const noexcept { return priors_.size(); }

  /// Writes every prior into `directory` (which must exist). Throws std::runtime_error on failure.
  void save(const std::string& directory) const;
  /// Reads every *.tipprior file of `directory`. Throws std::runtime_error naming the bad file.
  static TaskPriorLibrary load(const std::string& directory);

 private:
  std::map<std::string, TaskPrior> priors_;
};

}  // namespace domo::tip

#pragma once
// Canonical arm postures (thesis §4.3.3): k-means (k = 100) over about 4000 recorded natural arm
// postures gives a table of canonical postures; for a target x the canonical posture whose hand is
// nearest to x gives the swivel angle φ for SwivelIK, and φ is temporally smoothed when tracking a
// moving target. Postures whose arm collides with the body (FCL, through body::SelfCollision) or
// that leave the joint limits are kept in the table but never chosen.
//
// The shipped posture sets (data/postures/) and the program that records and clusters them
// (examples/make_postures.cpp, reproducible from a seed) are described in docs/kinematics.md.
//
// nearest() and CanonicalSwivel::update() are noexcept and allocation-free (100 Hz); construction,
// learning and file I/O allocate and throw.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/swivel_ik.hpp"

namespace domo::kinematics {

/// One canonical posture and what the lookup needs of it.
struct CanonicalPosture {
  ArmVec q = ArmVec::Zero();    // joint angles (rad, arm order)
  Vec3 hand = Vec3::Zero();     // {H} origin = wrist centre ({W}, m)
  Vec3 elbow = Vec3::Zero();    // elbow point ({W}, m)
  double phi = 0.0;             // swivel angle of the posture (rad), SwivelIK's convention
  double clearance = 0.0;       // m: smallest distance between the arm and the body (≤ 0 in contact)
  bool collision_free = false;  // clearance above CanonicalPosturesParams::collision_margin
  bool within_limits = false;   // every joint inside its limits
  bool usable() const noexcept { return collision_free && within_limits; }
};

struct CanonicalPosturesParams {
  double collision_margin = 0.01;  // m; an arm closer than this to the torso, neck or head counts as colliding (ours)
};

/// k-means over arm postures (Duda et al. 2000; thesis §4.3.3 uses k = 100).
struct PostureClusteringParams {
  int k = 100;  // number of canonical postures (thesis §4.3.3)
  // joints that enter the distance: shoulder pitch, roll, yaw, elbow (the wrist does not move the elbow)
  int dimensions = 4;
  int max_iterations = 300;   // Lloyd iterations at most
  std::uint64_t seed = 2007;  // k-means++ seeding
};

/// The k cluster centres (means of all six joints; distances over the first `dimensions`).
/// Throws std::invalid_argument if there are fewer samples than k or a parameter is out of range.
std::vector<ArmVec> clusterPostures(const std::vector<ArmVec>& samples, const PostureClusteringParams& params);

/// Posture files (data/postures/*.csv): '#' comment lines, a header row naming the arm's six joints
/// (joints.hpp names, e.g. right_shoulder_pitch,...), then one posture per row in radians.
/// readPostureFile throws std::runtime_error naming the file, the line and the problem, including a
/// header for the other arm, a value that is not finite or beyond ±kMaxPostureAngle, and more than
/// kMaxPostureRows postures.
inline constexpr double kMaxPostureAngle = 2.0 * M_PI;  // rad; Domo's joints turn well within ±π
inline constexpr std::size_t kMaxPostureRows = 100000;  // the recorded samples are 4000 rows
std::vector<ArmVec> readPostureFile(const std::string& path, body::Side side);
void writePostureFile(const std::string& path, body::Side side, const std::vector<ArmVec>& postures,
                      const std::vector<std::string>& comment_lines, int decimals = 9);

/// The result of a lookup.
struct CanonicalMatch {
  Status status = Status::no_estimate;  // ok, no_estimate (no usable posture) or invalid_input (NaN target)
  int index = -1;                       // into CanonicalPostures::postures()
  double phi = 0.0;                     // that posture's swivel angle (rad)
  double distance = 0.0;                // m from x to that posture's hand
  bool ok() const noexcept { return status == Status::ok; }
};

class CanonicalPostures {
 public:
  /// A table from given postures (e.g. k-means centres); each is checked against the body with FCL.
  CanonicalPostures(const SwivelIK& ik, const body::RobotModel& model, const std::vector<ArmVec>& postures,
                    const CanonicalPosturesParams& params = {});
  /// k-means over recorded samples, then as above.
  static CanonicalPostures learn(const SwivelIK& ik, const body::RobotModel& model, const std::vector<ArmVec>& samples,
                                 const PostureClusteringParams& clustering = {},
                                 const CanonicalPosturesParams& params = {});
  /// From a posture file of canonical postures.
  static CanonicalPostures load(const SwivelIK& ik, const body::RobotModel& model, const std::string& path,
                                const CanonicalPosturesParams& params = {});
  /// The shipped set, data/postures/<side>_arm_canonical.csv.
  static CanonicalPostures loadDefault(const SwivelIK& ik, const body::RobotModel& model,
                                       const CanonicalPosturesParams& params = {});
  static std::string defaultFile(body::Side side);  ///< "postures/right_arm_canonical.csv", relative to data/
  static std::string samplesFile(body::Side side);  ///< "postures/right_arm_samples.csv"

  /// The usable canonical posture whose hand is nearest x (§4.3.3 look-up table; linear in k).
  CanonicalMatch nearest(const Vec3& x) const noexcept;

  const std::vector<CanonicalPosture>& postures() const noexcept { return postures_; }
  std::size_t size() const noexcept { return postures_.size(); }
  std::size_t usableCount() const noexcept { return usable_.size(); }
  body::Side side() const noexcept { return side_; }
  const CanonicalPosturesParams& params() const noexcept { return params_; }

 private:
  body::Side side_ = body::Side::right;
  CanonicalPosturesParams params_;
  std::vector<CanonicalPosture> postures_;
  std::vector<Vec3> usable_hands_;  // contiguous copies of the usable postures' hands
  std::vector<int> usable_;         // their indices
};

/// Temporal smoothing of φ for tracking moving targets (§4.3.3): a first-order low-pass on the
/// circle with a rate limit, so a change of nearest canonical posture does not flip the elbow.
struct SwivelSmoothingParams {
  double time_constant = 0.5;  // s, low-pass time constant (ours; the thesis gives none)
  double max_rate = 2.0;       // rad/s, largest change of the smoothed φ (ours)
};

class SwivelSmoother {
 public:
  explicit SwivelSmoother(const SwivelSmoothingParams& p = {}) noexcept : p_(p) {}
  /// Moves the smoothed φ toward target over dt (the first call, or after reset, jumps to it).
  /// Non-finite inputs or dt < 0 leave it unchanged.
  double update(double target, double dt) noexcept;
  void reset() noexcept { initialized_ = false; }
  void reset(double phi) noexcept {
    value_ = phi;
    initialized_ = true;
  }
  double value() const noexcept { return value_; }
  bool initialized() const noexcept { return initialized_; }
  const SwivelSmoothingParams& params() const noexcept { return p_; }

 private:
  SwivelSmoothingParams p_;
  double value_ = 0.0;
  bool initialized_ = false;
};

/// Canonical look-up plus smoothing: the φ to give SwivelIK for a (moving) target.
class CanonicalSwivel {
 public:
  struct Result {
    Status status = Status::no_estimate;  // of the look-up; on failure phi holds the last value
    double phi = 0.0;                     // smoothed swivel angle (rad)
    CanonicalMatch match;                 // the raw look-up
    bool ok() const noexcept { return status == Status::ok; }
  };

  /// `postures` must outlive this object.
  explicit CanonicalSwivel(const CanonicalPostures& postures, const SwivelSmoothingParams& p = {}) noexcept
      : postures_(&postures), smoother_(p) {}

  Result update(const Vec3& x, double dt) noexcept {
    Result r;
    r.match = postures_->nearest(x);
    r.status = r.match.status;
    r.phi = r.match.ok() ? smoother_.update(r.match.phi, dt) : smoother_.value();
    return r;
  }
  void reset() noexcept { smoother_.reset(); }
  const CanonicalPostures& postures() const noexcept { return *postures_; }
  const SwivelSmoother& smoother() const noexcept { return smoother_; }

 private:
  const CanonicalPostures* postures_;
  SwivelSmoother smoother_;
};

/// Solves the IK for the wrist at x at the swivel angle of the canonical posture nearest x, the first
/// solution within the joint limits near it, ties broken toward that posture (§4.3.4: the posture
/// chooses the redundancy). invalid_input when no canonical posture matches (e.g. a non-finite x).
IkSolution solveAtNearestPosture(const SwivelIK& ik, const CanonicalPostures& postures, const Vec3& x,
                                 const Vec2& wrist = Vec2::Zero()) noexcept;

}  // namespace domo::kinematics

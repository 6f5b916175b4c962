#pragma once
// The core of StiffnessAdapt (thesis §7.1): "Functionally, StiffnessAdapt simply provides
// arbitration among competing modules that require a particular arm stiffness. The request with the
// highest priority, as described in Section 5.2, is then transmitted to the DSP controller." Per
// joint group, modules post requests {priority, Kps ∈ [0, 1]} during a cycle; resolve() at the end of
// the cycle grants each group the highest-priority request (ties: the earliest posted) and clears
// the requests, so a module must keep requesting to keep its stiffness (like Slate's per-cycle
// priority increments, §5.2.1). A group nobody asked for returns to its default stiffness.
//
// StiffnessArbiter is self-contained (no Slate types); docs/control.md shows how a Slate module
// wraps it. Everything is noexcept and allocation-free.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "domo/body/joints.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::control {

/// Joint groups whose stiffness is set together. The wrist is separate from the arm because
/// SurfacePlace lowers only the wrist stiffness (§7.5).
enum class JointGroup : std::uint8_t { right_arm, right_wrist, left_arm, left_wrist, right_hand, left_hand, neck };
inline constexpr std::size_t kJointGroupCount = 7;

inline constexpr std::string_view toString(JointGroup g) noexcept {
  constexpr std::array<std::string_view, kJointGroupCount> names = {
      "right_arm", "right_wrist", "left_arm", "left_wrist", "right_hand", "left_hand", "neck"};
  return names[static_cast<std::size_t>(g)];
}

/// The joints of a group: [first, first + count) in joints.hpp order.
struct GroupJoints {
  std::size_t first = 0;
  std::size_t count = 0;
};
inline constexpr GroupJoints jointsOf(JointGroup g) noexcept {
  switch (g) {
    case JointGroup::right_arm: return {body::armBegin(body::Side::right), 4};  // shoulder pitch, roll, yaw, elbow
    case JointGroup::right_wrist: return {body::armBegin(body::Side::right) + 4, 2};  // wrist roll, pitch
    case JointGroup::left_arm: return {body::armBegin(body::Side::left), 4};
    case JointGroup::left_wrist: return {body::armBegin(body::Side::left) + 4, 2};
    case JointGroup::right_hand: return {body::handBegin(body::Side::right), 4};
    case JointGroup::left_hand: return {body::handBegin(body::Side::left), 4};
    case JointGroup::neck: return {body::index(body::Joint::neck_pitch), 2};  // the neck's SEA universal joint
  }
  return {0, 0};
}
inline constexpr JointGroup armGroup(body::Side s) noexcept {
  return s == body::Side::right ? JointGroup::right_arm : JointGroup::left_arm;
}
inline constexpr JointGroup wristGroup(body::Side s) noexcept {
  return s == body::Side::right ? JointGroup::right_wrist : JointGroup::left_wrist;
}
inline constexpr JointGroup handGroup(body::Side s) noexcept {
  return s == body::Side::right ? JointGroup::right_hand : JointGroup::left_hand;
}

struct StiffnessParams {
  std::array<double, kJointGroupCount> default_stiffness{
      1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};  // Kps of a group without requests (Eq. 4.4: 1 = full stiffness)
};

class StiffnessArbiter {
 public:
  static constexpr int kNoRequester = -1;

  /// Throws std::invalid_argument if a default is outside [0, 1].
  explicit StiffnessArbiter(const StiffnessParams& p = {}) : p_(p) {
    for (double d : p_.default_stiffness) {
      if (!(d >= 0.0 && d <= 1.0)) throw std::invalid_argument("StiffnessParams: default stiffness must be in [0, 1]");
    }
    for (std::size_t g = 0; g < kJointGroupCount; ++g)
      granted_[g] = {p_.default_stiffness[g], kNoRequester, -INFINITY, false};
  }

  /// Posts a request for this cycle. Rejects (Status::invalid_input) a stiffness outside [0, 1] or a
  /// non-finite priority; the rejection is counted.
  Status request(JointGroup g, double priority, double stiffness, int requester = kNoRequester) noexcept {
    if (!std::isfinite(priority) || !(stiffness >= 0.0 && stiffness <= 1.0) ||
        static_cast<std::size_t>(g) >= kJointGroupCount) {
      ++rejected_;
      return Status::invalid_input;
    }
    Pending& p = pending_[static_cast<std::size_t>(g)];
    if (!p.any || priority > p.priority) p = {stiffness, requester, priority, true};  // ties keep the earlier request
    return Status::ok;
  }
  /// The same request for a whole arm: its proximal joints and its wrist.
  Status requestArm(body::Side s, double priority, double stiffness, int requester = kNoRequester) noexcept {
    const Status a = request(armGroup(s), priority, stiffness, requester);
    const Status b = request(wristGroup(s), priority, stiffness, requester);
    return a == Status::ok ? b : a;
  }

  /// End of cycle: each group gets its highest-priority request, or its default; requests expire.
  void resolve() noexcept {
    for (std::size_t g = 0; g < kJointGroupCount; ++g) {
      const Pending& p = pending_[g];
      granted_[g] = p.any ? Granted{p.stiffness, p.requester, p.priority, true}
                          : Granted{p_.default_stiffness[g], kNoRequester, -INFINITY, false};
      pending_[g] = Pending{};
    }
  }

  /// What resolve() granted.
  double stiffness(JointGroup g) const noexcept { return granted_[static_cast<std::size_t>(g)].stiffness; }
  int winner(JointGroup g) const noexcept { return granted_[static_cast<std::size_t>(g)].requester; }
  double winningPriority(JointGroup g) const noexcept { return granted_[static_cast<std::size_t>(g)].priority; }
  bool requested(JointGroup g) const noexcept { return granted_[static_cast<std::size_t>(g)].requested; }
  std::uint64_t rejectedRequests() const noexcept { return rejected_; }

  /// Per-joint Kps (joints.hpp order) for the groups' joints; other entries are left unchanged.
  template <typename JointVector>
  void fill(JointVector& kps) const noexcept {
    for (std::size_t g = 0; g < kJointGroupCount; ++g) {
      const GroupJoints j = jointsOf(static_cast<JointGroup>(g));
      for (std::size_t i = j.first; i < j.first + j.count; ++i)
        kps[static_cast<Eigen::Index>(i)] = granted_[g].stiffness;
    }
  }

  const StiffnessParams& params() const noexcept { return p_; }

 private:
  struct Pending {
    double stiffness = 0.0;
    int requester = kNoRequester;
    double priority = -INFINITY;
    bool any = false;
  };
  struct Granted {
    double stiffness = 1.0;
    int requester = kNoRequester;
    double priority = -INFINITY;
    bool requested = false;
  };
  StiffnessParams p_;
  std::array<Pending, kJointGroupCount> pending_{};
  std::array<Granted, kJointGroupCount> granted_{};
  std::uint64_t rejected_ = 0;
};

}  // namespace domo::control

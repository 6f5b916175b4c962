#pragma once
// SimPerson: the scripted collaborator of the simulated world (docs/sim.md "The person"). A head
// with a procedurally drawn face that OpenCV's Haar cascades detect, two skin-coloured hands with
// tone variation, a body; behaviours run one after another from a script (PersonSpec::script) or
// from calls at run time: stand and move about, wave, speak a command, hand an object into the
// robot's open, extended, still hand with an orientation error (§8.3.1: people matched the hand's
// orientation to about 9°), take an object back when the robot offers it, push or grab the arm,
// pull a held box, take an object away mid-task. Every random choice is seeded.
//
// The person is stepped by the simulated robot at the physics rate; its behaviours are
// allocation-free there. Calls on this class (enqueue, clear) are for setup time or between steps.
#include <cstdint>
#include <string>
#include <vector>

#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::sim {

namespace detail {
class PersonModel;
}

/// Something the person said (the text channel, always available).
struct HeardSpeech {
  double time = 0.0;  // [s] simulated time at which the person started speaking
  std::string text;
};

class SimPerson {
 public:
  explicit SimPerson(detail::PersonModel* impl) noexcept : impl_(impl) {}

  /// Appends a behaviour to the queue (setup time: it may allocate; "say" synthesises audio here).
  void enqueue(const PersonAction& action);
  /// Drops every queued behaviour; the current one is abandoned (held objects stay held).
  void clear();
  /// True when no behaviour is running or queued.
  bool idle() const noexcept;
  /// Name of the running behaviour ("idle" when none).
  std::string currentAction() const;
  /// Index (in enqueue order, from 0) of the running behaviour; −1 when idle.
  int currentIndex() const noexcept;
  /// Number of behaviours finished so far, and how many of them failed (e.g. a hand-over timed out).
  int finishedCount() const noexcept;
  int failedCount() const noexcept;

  /// Head centre, face normal (unit, forward) and the face's width [m].
  Vec3 headPosition() const noexcept;
  Vec3 faceNormal() const noexcept;
  double headWidth() const noexcept;
  /// Palm centre of hand 0 (right) or 1 (left), in {W}.
  Vec3 handPosition(int hand) const noexcept;
  /// Feet position and heading (the person faces the robot at heading offset 0).
  Vec3 feetPosition() const noexcept;
  /// The object held in a hand ("" when empty).
  std::string holding(int hand) const;
  /// The orientation error [rad] of the last hand-over (the angle between the object's axis as
  /// presented and the hand's grasp axis); 0 before any.
  double lastHandOverError() const noexcept;
  /// The last press (hand_over: pressing the object into the palm) or pull (take_back): the peak
  /// force [N] drawn for it, and the largest force the person applied (hand_over: measured at the
  /// robot's hand through the object; take_back: the pull). For scoring.
  double lastPressPeak() const noexcept;
  double lastPressApplied() const noexcept;

 private:
  detail::PersonModel* impl_;
};

}  // namespace domo::sim

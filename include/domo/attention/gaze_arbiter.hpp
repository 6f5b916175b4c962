#pragma once
// Arbitration of the single gaze target x_S among the modules that want to direct the robot's gaze
// (thesis §6.3.1, with the arbitration rule of Slate's Arbitrator, §5.2.1): each writer has a fixed
// priority; during a cycle a writer writes its target and may raise its priority by an increment
// above the fixed one; at the end of the cycle arbitrate() grants the gaze to the writer with the
// highest priority, and every priority reverts to its fixed value. A hysteresis time keeps the
// gaze with its holder for a while after a switch (while the holder keeps writing), which prevents
// rapid switching. Ties go to the current holder, then to the writer registered first.
//
// This is the arbitration logic with plain stamped times; a Slate module owning the SES wires it to
// the scheduler's cycle. Writing and arbitrating never allocate.
#include <optional>
#include <string>
#include <vector>

#include "domo/attention/ses_point.hpp"
#include "domo/core/status.hpp"

namespace domo::attention {

using GazeWriterId = int;

struct GazeArbiterParams {
  double hysteresis = 0.0;  // after a switch the holder keeps the gaze for this long while writing, s
  int max_writers = 16;     // writers that can be registered
};

class GazeArbiter {
 public:
  explicit GazeArbiter(const GazeArbiterParams& params = {});

  /// Registers a writer (a module such as WatchHand) with its fixed priority, at set-up. Throws
  /// std::invalid_argument for an empty or duplicate name, a non-finite priority or too many writers.
  GazeWriterId addWriter(const std::string& name, double fixed_priority);
  int writerCount() const noexcept { return int(writers_.size()); }
  const std::string& writerName(GazeWriterId id) const;

  /// During a cycle: the writer wants to look at x_S, with its priority raised by `increment` (≥ 0)
  /// above its fixed priority for this cycle. Returns false for an unknown writer, a non-finite
  /// target or a negative or non-finite increment. A second write in the same cycle replaces the
  /// first.
  bool write(GazeWriterId id, const SesPoint& x_S, double increment = 0.0) noexcept;

  /// End of the cycle at time `stamp`: grants the gaze and returns x_S of the winner (ok), or
  /// no_estimate if nobody wrote. Clears the writes and increments for the next cycle.
  Stamped<SesPoint> arbitrate(double stamp) noexcept;

  /// The writer holding the gaze after the last arbitrate(), if any.
  std::optional<GazeWriterId> holder() const noexcept;
  const Stamped<SesPoint>& target() const noexcept { return target_; }

 private:
  struct Writer {
    std::string name;
    double fixed = 0.0;
    double increment = 0.0;
    SesPoint target{};
    bool wrote = false;
  };
  GazeArbiterParams params_;
  std::vector<Writer> writers_;
  int holder_ = -1;
  double held_since_ = 0.0;
  Stamped<SesPoint> target_;
};

}  // namespace domo::attention

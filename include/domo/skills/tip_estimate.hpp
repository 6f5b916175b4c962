#pragma once
// TipEstimate (thesis §9.1.2-9.1.3, §9.5; Appendix A: "Estimates the location of the tip of a grasped
// object") in two halves, as PersonDetect is (docs/tip.md "The tool-use modules"):
//
//   TipPerception   outside the Slate tick (it allocates inside OpenCV and Ceres): while TipEstimate
//                   asks it to collect, it runs the vision layer's motion model (§6.1) on consecutive
//                   eye frames, takes the fastest-moving point relative to the background motion
//                   (tip::detectFastestPoint, §9.1.2) as detection d_i, pairs it with c_i = T_C_H from
//                   the body model at the joint angles the frame was captured at (never the
//                   simulator's), and when it has enough detections runs tip::TipEstimator (Eq. 9.5,
//                   Ceres) started from the task prior x_q when there is one (§9.5.2). Indeterminate
//                   data and data holding no tip are reported as such, not as a guess.
//   TipEstimate     the Slate module: asks for detections while WristWiggle wiggles, passes on the prior
//                   x_q, and publishes the result on "TipEstimate.<side>.Tip" (ObjectTip).
//
// The two talk through LatestValue hand-offs (TipRequest in, ObjectTip out); in simulation
// runWithPerception-style loops poll the front end between cycles, on hardware a thread does.
#include <cstdint>
#include <memory>
#include <vector>

#include "domo/body/robot_model.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/robot.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/tip_percepts.hpp"
#include "domo/skills/tip_regions.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/module.hpp"
#include "domo/tip/tip_detection.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "domo/vision/affine_motion.hpp"

namespace domo::skills {

/// What the module asks of the front end (LatestValue<TipRequest>).
struct TipRequest {
  bool collect = false;        // gather detections now (the wrist is wiggling)
  std::uint32_t sequence = 0;  // a new sequence starts a new set of detections
  double since = 0.0;          // only frames captured after this time (s, robot clock) are used
  Stamped<Vec3> prior;         // x_q in {H} (ok: use it as the start point, §9.5.2)
};

/// How a frame pair's tip detection is chosen (§9.1.2; docs/tip.md "Which moving point").
enum class TipDetector : std::uint8_t {
  motion_weight,  // the motion model's most salient measured edge (Kemp's weighting, §6.1.1 step 6)
  raw_speed,      // tip::detectFastestPoint: the largest measured speed relative to A
};

struct TipPerceptionParams {
  robot::Eye eye = robot::Eye::right;
  TipDetector detector = TipDetector::motion_weight;
  vision::AffineMotionParams motion{};  // the motion model of §6.1
  tip::TipDetectionParams detection{};  // the fastest point's minimum speed
  tip::TipEstimatorParams estimator{};  // Eq. 9.1, Eq. 9.5 and the search protocol
  int detections = 300;                 // detections per estimate without x_q (ours; 10 s at 30 Hz, docs/tip.md)
  int detections_with_prior = 100;      // with x_q: "only 100 detections are used" (§9.5.2)
  int min_detections = 30;              // a wiggle that ends earlier is estimated only with at least these (ours)
  double settle_time = 0.1;             // s after `since` before frames count (ours: the first ramp starting)
  GeneralisedTipOptions generalised{};  // §9.3: also InterestRegions' tip and its size (off by default);
                                        // when on, ObjectTip carries the generalised x̂_t and its radius

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One detection and where it came from (for reports and pictures).
struct TipDetectionRecord {
  tip::TipObservation observation;  // d_i and c_i
  std::int64_t frame = -1;          // index of the second frame of the pair
  double stamp = 0.0;               // its capture time, s
};

class TipPerception {
 public:
  /// The model must outlive this object. `sightings` (optional) receives every detection as a TipSighting.
  TipPerception(robot::Robot& robot, const body::RobotModel& model, body::Side side, LatestValue<TipRequest>& requests,
                LatestValue<ObjectTip>& results, const TipPerceptionParams& params = {},
                LatestValue<TipSighting>* sightings = nullptr);
  ~TipPerception();
  TipPerception(const TipPerception&) = delete;
  TipPerception& operator=(const TipPerception&) = delete;

  /// Takes the newest request and the newest frame of the eye; if the frame is new, processes it.
  /// Returns true if a frame was processed. Allocates: not for a Slate tick.
  bool poll();

  /// The detections of the current (or last) collection, oldest first.
  const std::vector<TipDetectionRecord>& detections() const noexcept;
  /// The last estimate made (its status says whether it holds a tip).
  const Stamped<tip::TipEstimate>& lastEstimate() const noexcept;
  /// Seconds of the last estimate's TipEstimator call (wall clock).
  double lastEstimateSeconds() const noexcept;
  /// The last frame processed.
  const robot::CameraFrame& frame() const noexcept;
  std::int64_t framesProcessed() const noexcept;
  std::uint32_t estimatesPublished() const noexcept;
  const TipPerceptionParams& params() const noexcept;

  /// §9.3 (params().generalised.enabled): the interest-region detections of the current (or last)
  /// collection, oldest first; empty when the option is off.
  const std::vector<TipRegionRecord>& interestDetections() const noexcept;
  /// The last generalised x̂_t and its size (no_estimate when the option is off).
  const Stamped<tip::TipEstimate>& lastGeneralisedEstimate() const noexcept;
  const Stamped<tip::TipSize>& lastTipSize() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TipEstimateParams {
  int period_ms = 10;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class TipEstimate final : public slate::Module {
 public:
  /// `prior`: the wire x_q comes on (TipPriors' output); null: the module's own "<name>.Prior".
  TipEstimate(slate::Process& p, body::Side side, slate::Wire<WiggleStatus>& wiggle, LatestValue<TipRequest>& requests,
              LatestValue<ObjectTip>& results, const TipEstimateParams& params = {},
              slate::Wire<ObjectTip>* prior = nullptr);

  /// x̂_t ("TipEstimate.<side>.Tip"): status ok once a wiggle gave a tip.
  slate::Wire<ObjectTip>& output() noexcept { return *output_wire_; }
  /// x_q, the task prior ("TipEstimate.<side>.Prior", TipPriors' output); not ok: none.
  slate::Wire<ObjectTip>& priorWire() noexcept { return *prior_wire_; }
  const ObjectTip& latest() const noexcept { return latest_; }

 private:
  void update() noexcept;

  TipEstimateParams params_;
  LatestValue<TipRequest>& requests_;
  LatestValue<ObjectTip>& results_;
  slate::Reader<WiggleStatus> wiggle_;
  slate::Wire<ObjectTip>* prior_wire_ = nullptr;
  slate::Reader<ObjectTip> prior_;
  slate::Wire<ObjectTip>* output_wire_ = nullptr;
  slate::Writer<ObjectTip> output_;
  TipRequest request_;
  ObjectTip latest_;
};

}  // namespace domo::skills

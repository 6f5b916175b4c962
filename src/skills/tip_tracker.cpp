// TipServo's visual feature tracker outside the Slate tick (tip_tracker.hpp; thesis §9.2.2 steps 3-4).
#include "domo/skills/tip_tracker.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/skills/hand_eye.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

void TipTrackerParams::validate() const {
  block.validate();
  if (history < 1) throw std::invalid_argument("TipTrackerParams.history: must be >= 1");
  if (!(drift_px > 0.0)) throw std::invalid_argument("TipTrackerParams.drift_px: must be > 0");
  if (!(drift_fraction >= 0.0)) throw std::invalid_argument("TipTrackerParams.drift_fraction: must be >= 0");
}

namespace {
struct KeptFrame {
  std::int64_t index = -1;
  double stamp = 0.0;
  cv::Mat grey;
  robot::JointVector angles = robot::JointVector::Zero();
  Iso3 T_C_H = Iso3::Identity();  // the body model at `angles`
  vision::CameraIntrinsics intrinsics{};
};
}  // namespace

struct TipTracker::Impl {
  Impl(robot::Robot& r, const body::RobotModel& model, body::Side side, LatestValue<TipServoFeedback>& fb,
       LatestValue<TipSighting>* d, LatestValue<TipSighting>& o, const TipTrackerParams& p)
      : robot(r),
        hand_eye(model, side, p.eye),
        feedback(fb),
        detections(d),
        out(o),
        params(p),
        tracker(p.block),
        kept(static_cast<std::size_t>(p.history)) {}

  /// The kept frame with this index, or the nearest one kept; nullptr when none is kept.
  const KeptFrame* find(std::int64_t index, bool& exact) const;
  /// A tracked sighting of `f` at the tracker's pixel, held for the next write.
  void hold(const KeptFrame& f);
  /// Restarts the track at `fb` and follows it through the frames kept since.
  void restart(const TipServoFeedback& fb);
  /// The tracker's pixel in `f` against x̂_t's predicted motion since the start; false: drifted.
  bool movesWithTheHand(const KeptFrame& f) const;
  Vec2 predicted(const KeptFrame& f) const;

  robot::Robot& robot;
  HandEye hand_eye;
  LatestValue<TipServoFeedback>& feedback;
  LatestValue<TipSighting>* detections;
  LatestValue<TipSighting>& out;
  TipTrackerParams params;
  attention::BlockTracker tracker;
  std::vector<KeptFrame> kept;  // a ring, `next` the slot the next frame goes to
  std::size_t next = 0;
  std::size_t count = 0;
  robot::CameraFrame frame;
  std::int64_t last_index = -1;
  TipServoFeedback fb;
  TipSighting detection;
  bool has_pending = false;
  TipSighting pending;
  TipTrackerStats stats;
  Vec3 x_hat = Vec3::Zero();  // TipServo's x̂_t at the track's start
  Vec2 start_px = Vec2::Zero(), start_predicted = Vec2::Zero();
};

Vec2 TipTracker::Impl::predicted(const KeptFrame& f) const {
  const vision::PinholeCamera cam(f.intrinsics);
  return cam.project(f.T_C_H * x_hat).value_or(Vec2(std::nan(""), std::nan("")));
}

bool TipTracker::Impl::movesWithTheHand(const KeptFrame& f) const {
  const Vec2 moved = tracker.last().value.pixel - start_px;
  const Vec2 expected = predicted(f) - start_predicted;
  if (!expected.allFinite()) return true;  // x̂_t behind the camera: no prediction to check against
  return (moved - expected).norm() <= params.drift_px + params.drift_fraction * expected.norm();
}

const KeptFrame* TipTracker::Impl::find(std::int64_t index, bool& exact) const {
  const KeptFrame* best = nullptr;
  for (std::size_t i = 0; i < count; ++i) {
    const KeptFrame& f = kept[i];
    if (best == nullptr || std::llabs(f.index - index) < std::llabs(best->index - index)) best = &f;
  }
  exact = best != nullptr && best->index == index;
  return best;
}

void TipTracker::Impl::hold(const KeptFrame& f) {
  pending = TipSighting{};
  pending.stamp = f.stamp;
  pending.frame = f.index;
  pending.status = Status::ok;
  pending.pixel = tracker.last().value.pixel;
  pending.T_C_H = f.T_C_H;  // c: the body model at the joint angles the frame was captured at
  pending.tracked = true;
  has_pending = true;
  stats.pixel = pending.pixel;
  stats.pixel_frame = f.index;
}

void TipTracker::Impl::restart(const TipServoFeedback& f) {
  bool exact = false;
  const KeptFrame* start = find(f.frame, exact);
  if (start == nullptr || !tracker.start(start->grey, f.pixel, start->stamp)) {
    ++stats.start_failures;
    tracker.stop();
    has_pending = false;
    return;
  }
  ++stats.reinitialised;
  if (!exact) ++stats.frame_not_kept;
  x_hat = f.x_hat_H.value;
  start_px = tracker.last().value.pixel;
  start_predicted = predicted(*start);
  has_pending = false;
  // Follow the block through the frames kept after the one it started on, oldest first.
  std::int64_t at = start->index;
  for (;;) {
    const KeptFrame* following = nullptr;
    for (std::size_t i = 0; i < count; ++i)
      if (kept[i].index > at && (following == nullptr || kept[i].index < following->index)) following = &kept[i];
    if (following == nullptr) break;
    at = following->index;
    if (!tracker.update(following->grey, following->stamp).ok()) {
      if (!tracker.tracking()) ++stats.lost;
      tracker.stop();
      return;
    }
    if (!movesWithTheHand(*following)) {
      ++stats.drifted;
      tracker.stop();
      has_pending = false;
      return;
    }
    hold(*following);
  }
}

TipTracker::TipTracker(robot::Robot& robot, const body::RobotModel& model, body::Side side,
                       LatestValue<TipServoFeedback>& feedback, LatestValue<TipSighting>* detections,
                       LatestValue<TipSighting>& out, const TipTrackerParams& params) {
  params.validate();
  impl_ = std::make_unique<Impl>(robot, model, side, feedback, detections, out, params);
}

TipTracker::~TipTracker() = default;

bool TipTracker::poll() {
  Impl& s = *impl_;
  // A new eye frame goes into the history.
  const KeptFrame* fresh_frame = nullptr;
  if (s.robot.grabFrame(s.params.eye, s.frame) == Status::ok && s.frame.index != s.last_index &&
      !s.frame.image.empty()) {
    s.last_index = s.frame.index;
    KeptFrame& k = s.kept[s.next];
    if (s.frame.image.channels() == 3) {
      cv::cvtColor(s.frame.image, k.grey, cv::COLOR_BGR2GRAY);
    } else {
      s.frame.image.copyTo(k.grey);
    }
    k.index = s.frame.index;
    k.stamp = s.frame.stamp;
    k.angles = s.frame.joint_angles;
    k.intrinsics = s.frame.intrinsics;
    s.hand_eye.update(k.angles);
    k.T_C_H = s.hand_eye.T_C_H();
    s.next = (s.next + 1) % s.kept.size();
    s.count = std::min(s.count + 1, s.kept.size());
    ++s.stats.frames;
    fresh_frame = &k;
  }
  // Step 3 (§9.2.2): TipServo's gate passed a detection → (re)initialise the tracker there.
  if (s.feedback.read(s.fb) && s.fb.reinitialise && s.fb.pixel.allFinite()) {
    s.restart(s.fb);
  } else if (fresh_frame != nullptr && s.tracker.tracking()) {
    const Stamped<attention::TrackState> t = s.tracker.update(fresh_frame->grey, fresh_frame->stamp);
    if (t.ok() && !s.movesWithTheHand(*fresh_frame)) {
      ++s.stats.drifted;
      s.tracker.stop();
      s.has_pending = false;
    } else if (t.ok()) {
      s.hold(*fresh_frame);
    } else if (!s.tracker.tracking()) {
      ++s.stats.lost;
      s.has_pending = false;
    }
  }
  s.stats.tracking = s.tracker.tracking();
  // One write per call: a fresh detection first (TipServo's gate must see it), else the tracked pixel.
  if (s.detections != nullptr && s.detections->read(s.detection) && s.detection.status == Status::ok) {
    s.detection.tracked = false;
    s.out.write(s.detection);
    ++s.stats.detections;
    return true;
  }
  if (s.has_pending) {
    s.out.write(s.pending);
    s.has_pending = false;
    ++s.stats.tracked;
    return true;
  }
  return false;
}

const TipTrackerStats& TipTracker::stats() const noexcept { return impl_->stats; }
const TipTrackerParams& TipTracker::params() const noexcept { return impl_->params; }

}  // namespace domo::skills

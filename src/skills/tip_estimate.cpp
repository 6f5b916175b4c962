// TipEstimate and its perception front end (tip_estimate.hpp).
#include "domo/skills/tip_estimate.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "domo/skills/hand_eye.hpp"

namespace domo::skills {

void TipPerceptionParams::validate() const {
  motion.validate();
  estimator.validate();
  if (!(detection.min_speed >= 0.0))
    throw std::invalid_argument("TipPerceptionParams.detection.min_speed: must be >= 0");
  if (detections < 2) throw std::invalid_argument("TipPerceptionParams.detections: must be >= 2");
  if (detections_with_prior < 2) throw std::invalid_argument("TipPerceptionParams.detections_with_prior: must be >= 2");
  if (min_detections < 2) throw std::invalid_argument("TipPerceptionParams.min_detections: must be >= 2");
  if (!(settle_time >= 0.0)) throw std::invalid_argument("TipPerceptionParams.settle_time: must be >= 0");
  if (generalised.enabled) generalised.validate();
}

struct TipPerception::Impl {
  Impl(robot::Robot& r, const body::RobotModel& model, body::Side side, LatestValue<TipRequest>& rq,
       LatestValue<ObjectTip>& out, const TipPerceptionParams& p, LatestValue<TipSighting>* s)
      : robot(r),
        hand_eye(model, side, p.eye),
        requests(rq),
        results(out),
        sightings(s),
        params(p),
        motion(p.motion),
        estimator(vision::CameraIntrinsics{}, p.estimator) {
    if (p.generalised.enabled) regions.emplace(p.generalised, p.estimator, model, side);
  }

  void estimateNow(double stamp);
  void detect();
  void detectRegions(const vision::MotionEstimate& m);
  void publishGeneralised(ObjectTip& out, const std::optional<Vec3>& x_q, double stamp);

  robot::Robot& robot;
  HandEye hand_eye;
  LatestValue<TipRequest>& requests;
  LatestValue<ObjectTip>& results;
  LatestValue<TipSighting>* sightings;
  TipPerceptionParams params;
  vision::AffineMotionModel motion;
  tip::TipEstimator estimator;
  bool estimator_ready = false;
  vision::CameraIntrinsics estimator_camera{};
  TipRequest request;
  std::uint32_t collecting_sequence = 0;
  bool collecting = false;  // a collection is open (not yet estimated)
  robot::CameraFrame frame, prev;
  bool have_prev = false;
  std::int64_t last_index = -1;
  std::int64_t processed = 0;
  std::uint32_t published = 0;
  std::vector<TipDetectionRecord> records;
  std::vector<tip::TipObservation> observations;
  std::vector<tip::MotionEdge> edges;
  Stamped<tip::TipEstimate> last{0.0, Status::no_estimate, {}};
  double last_seconds = 0.0;
  std::optional<TipRegionCollector> regions;  // §9.3, when params.generalised.enabled
};

void TipPerception::Impl::estimateNow(double stamp) {
  collecting = false;
  if (!estimator_ready ||
      !(estimator_camera.f == frame.intrinsics.f && estimator_camera.width == frame.intrinsics.width)) {
    estimator_camera = frame.intrinsics;
    estimator = tip::TipEstimator(estimator_camera, params.estimator);
    estimator_ready = true;
  }
  observations.clear();
  for (const TipDetectionRecord& r : records) observations.push_back(r.observation);
  std::optional<Vec3> x_q;
  if (request.prior.ok() && request.prior.value.allFinite()) x_q = request.prior.value;
  const auto t0 = std::chrono::steady_clock::now();
  if (static_cast<int>(observations.size()) < params.min_detections) {
    last = Stamped<tip::TipEstimate>{stamp, Status::no_estimate, {}};
    last.value.detections = static_cast<int>(observations.size());
  } else {
    last = estimator.estimate(observations, x_q, stamp);
  }
  last_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ObjectTip out;
  out.tip_H = Stamped<Vec3>{stamp, last.status, last.value.x_H};
  out.covariance = last.value.covariance;
  out.detections = last.value.detections;
  out.inliers = last.value.inliers;
  if (regions) publishGeneralised(out, x_q, stamp);
  out.sequence = ++published;
  results.write(out);
}

void TipPerception::Impl::detect() {
  const vision::MotionEstimate& m = motion.estimate(prev.image, frame.image);
  if (m.status != Status::ok) return;
  if (regions) detectRegions(m);
  Stamped<Vec2> d{frame.stamp, Status::no_estimate, Vec2::Zero()};
  if (params.detector == TipDetector::motion_weight) {
    // §9.1.2: "the fastest moving point in the image using the method of Kemp described in Section
    // 6.1": the most salient edge of the motion model (its Mahalanobis distance from the background
    // motion A) among those whose translation was measured (a lost edge has no position in next).
    for (const vision::SalientPoint& sp : m.salient) {
      if (sp.pixel == sp.prev_pixel) continue;
      d = Stamped<Vec2>::make(frame.stamp, sp.pixel);
      break;
    }
  } else {
    edges.clear();
    for (std::size_t i = 0; i < m.edges.size(); ++i) {
      const vision::EdgeMotion& e = m.motion[i];
      if (e.matched) edges.push_back(tip::MotionEdge{Vec2(m.edges[i].u, m.edges[i].v), Vec2(e.du, e.dv), 1.0});
    }
    d = tip::detectFastestPoint(edges, m.A, params.detection, frame.stamp);  // §9.1.2, raw speed
  }
  if (!d.ok()) return;
  // c_i: the hand-to-eye transform at the joint angles of the second frame (§9.1.3).
  hand_eye.update(frame.joint_angles);
  TipDetectionRecord r;
  r.observation.pixel = d.value;
  r.observation.T_C_H = hand_eye.T_C_H();
  r.frame = frame.index;
  r.stamp = frame.stamp;
  records.push_back(r);
  if (sightings) {
    TipSighting s;
    s.stamp = frame.stamp;
    s.frame = frame.index;
    s.status = Status::ok;
    s.pixel = r.observation.pixel;
    s.T_C_H = r.observation.T_C_H;
    s.tracked = false;
    sightings->write(s);
  }
}

TipPerception::TipPerception(robot::Robot& robot, const body::RobotModel& model, body::Side side,
                             LatestValue<TipRequest>& requests, LatestValue<ObjectTip>& results,
                             const TipPerceptionParams& params, LatestValue<TipSighting>* sightings) {
  params.validate();
  impl_ = std::make_unique<Impl>(robot, model, side, requests, results, params, sightings);
}

TipPerception::~TipPerception() = default;

bool TipPerception::poll() {
  Impl& s = *impl_;
  s.requests.read(s.request);
  const TipRequest& rq = s.request;
  if (rq.collect && rq.sequence != s.collecting_sequence) {  // a new wiggle: a new set of detections
    s.collecting_sequence = rq.sequence;
    s.collecting = true;
    s.records.clear();
    if (s.regions) s.regions->clear();
    s.have_prev = false;
  }
  if (s.robot.grabFrame(s.params.eye, s.frame) != Status::ok) return false;
  if (s.frame.index == s.last_index || s.frame.image.empty()) return false;
  s.last_index = s.frame.index;
  ++s.processed;
  const bool usable = s.collecting && rq.collect && s.frame.stamp >= rq.since + s.params.settle_time;
  if (usable && s.have_prev && s.frame.index == s.prev.index + 1) s.detect();
  if (s.collecting) {
    const int wanted = rq.prior.ok() ? s.params.detections_with_prior : s.params.detections;
    const bool regions_done =
        s.regions && static_cast<int>(s.regions->records().size()) >= s.params.generalised.detections;
    if (static_cast<int>(s.records.size()) >= wanted || regions_done || !rq.collect) s.estimateNow(s.frame.stamp);
  }
  if (usable) {
    std::swap(s.prev, s.frame);  // keeps both buffers
    s.have_prev = true;
  } else {
    s.have_prev = false;
  }
  return true;
}

const std::vector<TipDetectionRecord>& TipPerception::detections() const noexcept { return impl_->records; }
const Stamped<tip::TipEstimate>& TipPerception::lastEstimate() const noexcept { return impl_->last; }
double TipPerception::lastEstimateSeconds() const noexcept { return impl_->last_seconds; }
const robot::CameraFrame& TipPerception::frame() const noexcept {
  return impl_->have_prev ? impl_->prev : impl_->frame;
}
std::int64_t TipPerception::framesProcessed() const noexcept { return impl_->processed; }
std::uint32_t TipPerception::estimatesPublished() const noexcept { return impl_->published; }
const TipPerceptionParams& TipPerception::params() const noexcept { return impl_->params; }

// --- §9.3: the generalised tip (TipPerceptionParams::generalised) --------------------------------------

void TipPerception::Impl::detectRegions(const vision::MotionEstimate& m) {
  // The weighted edges are the first frame's (prev), so c_i is at prev's joint angles.
  hand_eye.update(prev.joint_angles);
  regions->add(m, prev.image.size(), hand_eye.T_C_H(), prev.index, prev.stamp);
}

void TipPerception::Impl::publishGeneralised(ObjectTip& out, const std::optional<Vec3>& x_q, double stamp) {
  regions->estimate(estimator_camera, x_q, params.min_detections, frame.joint_angles, stamp);
  const Stamped<tip::TipEstimate>& g = regions->lastEstimate();
  out.tip_H = Stamped<Vec3>{stamp, g.status, g.value.x_H};
  out.covariance = g.value.covariance;
  out.detections = g.value.detections;
  out.inliers = g.value.inliers;
  out.radius = regions->lastSize().ok() ? 0.5 * regions->lastSize().value.diameter : 0.0;
}

namespace {
const std::vector<TipRegionRecord> kNoRegions;
const Stamped<tip::TipEstimate> kNoEstimate{0.0, Status::no_estimate, {}};
const Stamped<tip::TipSize> kNoSize{0.0, Status::no_estimate, {}};
}  // namespace

const std::vector<TipRegionRecord>& TipPerception::interestDetections() const noexcept {
  return impl_->regions ? impl_->regions->records() : kNoRegions;
}
const Stamped<tip::TipEstimate>& TipPerception::lastGeneralisedEstimate() const noexcept {
  return impl_->regions ? impl_->regions->lastEstimate() : kNoEstimate;
}
const Stamped<tip::TipSize>& TipPerception::lastTipSize() const noexcept {
  return impl_->regions ? impl_->regions->lastSize() : kNoSize;
}

// --- the module ----------------------------------------------------------------------------------------

void TipEstimateParams::validate() const {
  if (period_ms <= 0) throw std::invalid_argument("TipEstimateParams.period_ms: must be > 0");
}

TipEstimate::TipEstimate(slate::Process& p, body::Side side, slate::Wire<WiggleStatus>& wiggle,
                         LatestValue<TipRequest>& requests, LatestValue<ObjectTip>& results,
                         const TipEstimateParams& params, slate::Wire<ObjectTip>* prior)
    : Module(p, "TipEstimate." + std::string(body::sideName(side))),
      params_(params),
      requests_(requests),
      results_(results) {
  params_.validate();
  wiggle_ = reads(wiggle);
  prior_wire_ = prior ? prior : &p.wire<ObjectTip>(name() + ".Prior");
  prior_ = reads(*prior_wire_);
  output_wire_ = &p.wire<ObjectTip>(name() + ".Tip");
  output_ = writes(*output_wire_);
  latest_.tip_H = Stamped<Vec3>{0.0, Status::no_estimate, Vec3::Zero()};
  addThread("estimate", params_.period_ms, [this] { update(); });
}

void TipEstimate::update() noexcept {
  const WiggleStatus& w = *wiggle_;
  TipRequest r;
  r.collect = w.wiggling;
  r.sequence = w.wiggles;
  r.since = w.since;
  r.prior = (*prior_).tip_H;
  requests_.write(r);
  ObjectTip result;
  if (results_.read(result)) latest_ = result;
  output_.write(latest_);
}

}  // namespace domo::skills

// PersonDetector: faces, the face tracker, the spatial distribution of faces, the skin model, hands
// and waving (thesis §8.1.2, Fig. 8-4).
#include "domo/skills/person_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "domo/vision/motion_prediction.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

namespace {

/// Sum of the histogram's weights over the (2k+1)² bins around a bin (θ, φ wrap is not needed: the
/// hemisphere's edges are out of view).
double windowWeight(const attention::SpatialDistribution::Histogram& h, const std::array<int, 2>& c, int k) noexcept {
  double s = 0.0;
  const int nx = h.params().axes[0].bins, ny = h.params().axes[1].bins;
  for (int i = std::max(0, c[0] - k); i <= std::min(nx - 1, c[0] + k); ++i) {
    for (int j = std::max(0, c[1] - k); j <= std::min(ny - 1, c[1] + k); ++j) s += h.binWeight({i, j});
  }
  return s;
}

/// The frame's intrinsics as vision::CameraIntrinsics (field for field).
template <typename I>
vision::CameraIntrinsics visionIntrinsics(const I& i) {
  vision::CameraIntrinsics k;
  k.f = i.f;
  k.uc = i.uc;
  k.vc = i.vc;
  k.width = i.width;
  k.height = i.height;
  k.distortion = i.distortion;
  return k;
}

std::optional<std::array<int, 2>> binOf(const attention::SpatialDistribution::Histogram& h,
                                        const attention::SesPoint& x) {
  return h.binOf(Vec2(x.theta, x.phi));
}

}  // namespace

void PersonDetectorParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("PersonDetectorParams.") + f + ": " + why);
  };
  if (width < 32 || height < 24) bad("width/height", "must be at least 32 x 24");
  if (detect_every < 1) bad("detect_every", "must be >= 1");
  if (!(face_width > 0.0)) bad("face_width", "must be > 0");
  if (!(min_face_prior >= 0.0 && min_face_prior <= 1.0)) bad("min_face_prior", "must be in [0, 1]");
  if (prior_window < 0 || waving_window < 0) bad("prior_window/waving_window", "must be >= 0");
  if (!(min_face_weight >= 0.0) || !(min_hand_weight >= 0.0)) bad("min_face_weight/min_hand_weight", "must be >= 0");
  if (hand_candidates < 0 || hand_candidates > PersonPercept::kMaxHands) bad("hand_candidates", "must be in [0, 4]");
  if (!(min_skin >= 0.0 && min_skin <= 1.0)) bad("min_skin", "must be in [0, 1]");
  if (!(waving_threshold > 0.0 && waving_threshold <= 1.0)) bad("waving_threshold", "must be in (0, 1]");
  if (!ses_origin_W.allFinite()) bad("ses_origin_W", "must be finite");
  tracker.validate();
  skin.validate();
}

PersonDetector::PersonDetector(const PersonDetectorParams& params)
    : params_((params.validate(), params)),
      detector_(params.face),
      tracker_(params.tracker),
      ses_(params.ses_origin_W),
      faces_(params.face_distribution),
      hands_(params.hand_distribution),
      skin_(params.skin),
      motion_(params.motion),
      regions_(params.regions),
      rng_(params.seed) {}

PersonDetector::~PersonDetector() = default;

double PersonDetector::facePrior(const attention::SesPoint& x_S) const noexcept {
  const auto& h = faces_.histogram();
  if (faces_.totalWeight() < params_.min_face_weight) return 1.0;  // no data yet: every face is plausible
  const auto peak = h.argmax();
  const auto bin = binOf(h, x_S);
  if (!peak || !bin) return 0.0;
  const double p = windowWeight(h, *peak, params_.prior_window);
  return p > 0.0 ? windowWeight(h, *bin, params_.prior_window) / p : 0.0;
}

double PersonDetector::wavingProbability(attention::SesPoint* x_Sh) const noexcept {
  const auto& h = hands_.histogram();
  const double total = hands_.totalWeight();
  if (total <= 0.0) return 0.0;
  // x_Sh = argmax p(x_S | hand), with p over the (2k+1)² window around each bin (ours: bins are 1.8°).
  const int k = params_.waving_window;
  double best = 0.0;
  std::array<int, 2> peak{0, 0};
  h.forEachBin([&](const std::array<int, 2>& idx, double) {
    const double w = windowWeight(h, idx, k);
    if (w > best) {
      best = w;
      peak = idx;
    }
  });
  if (!(best > 0.0)) return 0.0;
  if (x_Sh) {
    const Vec2 c = h.binCentre(peak);
    *x_Sh = attention::SesPoint{c[0], c[1], hand_depth_};
  }
  if (total < params_.min_hand_weight) return 0.0;
  return best / total;  // p(x_Sh | hand), Eq. 6.5
}

bool PersonDetector::faceFromPixel(const Vec2& pixel, double width_px, const robot::CameraFrame& frame,
                                   FaceObservation& out) const {
  vision::CameraIntrinsics k = visionIntrinsics(frame.intrinsics);
  k = k.scaled(double(params_.width) / k.width);
  const vision::PinholeCamera camera(k);
  if (!(width_px > 0.0)) return false;
  const double z = k.f * params_.face_width / width_px;  // depth from the box width (ours)
  out.pixel = pixel;
  out.width_px = width_px;
  out.depth = z;
  out.x_W = frame.T_W_C * camera.backproject(pixel, z);
  out.x_S = ses_.fromWorld(out.x_W);
  return out.x_S.finite();
}

const PersonPercept& PersonDetector::process(const robot::CameraFrame& frame) {
  PersonPercept p;
  p.stamp = frame.stamp;
  p.frame = frame.index;
  if (frame.image.empty() || frame.image.type() != CV_8UC3) {
    percept_ = p;
    return percept_;
  }
  if (frame.image.cols != params_.width || frame.image.rows != params_.height) {
    cv::resize(frame.image, small_, cv::Size(params_.width, params_.height), 0, 0, cv::INTER_AREA);
  } else {
    frame.image.copyTo(small_);
  }
  cv::cvtColor(small_, grey_, cv::COLOR_BGR2GRAY);
  skin_.setImage(small_);
  faces_.advance(frame.stamp);
  hands_.advance(frame.stamp);

  // Faces: the detector every detect_every images, the tracker in between (§8.1.2).
  bool detected = false;
  if (images_ % params_.detect_every == 0) {
    ++detector_runs_;
    const std::vector<FaceBox>& boxes = detector_.detect(grey_);
    for (const FaceBox& b : boxes) {
      FaceObservation f;
      if (!faceFromPixel(b.centre, b.width, frame, f)) continue;
      f.prior = facePrior(f.x_S);
      if (f.prior < params_.min_face_prior) {  // "ignore a face detection if p(x_S|face) < 0.35"
        ++p.faces_rejected;
        continue;
      }
      f.present = f.detected = true;
      p.face = f;
      detected = true;
      faces_.add(f.x_S, frame.stamp);
      tracker_.start(grey_, b.centre, frame.stamp);  // a 4×4 block centred on the face
      tracked_width_ = b.width;
      const int w = int(std::lround(b.width));
      skin_.learn(cv::Rect(int(std::lround(b.centre.x() - 0.5 * w)), int(std::lround(b.centre.y() - 0.5 * w)), w, w));
      break;  // the largest accepted face
    }
  }
  if (!detected && tracker_.tracking()) {
    const Stamped<attention::TrackState> t = tracker_.update(grey_, frame.stamp);
    if (t.ok()) {
      FaceObservation f;
      if (faceFromPixel(t.value.pixel, tracked_width_, frame, f)) {
        f.present = true;
        f.detected = false;
        f.prior = facePrior(f.x_S);
        p.face = f;
      }
    }
  }
  skin_.step();
  p.skin_trained = skin_.trained();
  percept_ = p;

  // Hands and waving need a face in view and a skin model (§8.1.2).
  if (have_prev_ && percept_.face.present && skin_.trained()) findHands(frame);
  percept_.waving_probability = wavingProbability(&percept_.waving_at);
  percept_.waving = percept_.waving_probability > params_.waving_threshold;

  // A location to look for a person, drawn from p(x_S | face) (§8.1.3).
  if (const auto s = faces_.sample(rng_)) {
    percept_.search_target = attention::SesPoint{s->theta, s->phi, percept_.face.present ? percept_.face.x_S.r : 1.5};
    percept_.search_target_valid = true;
  }

  std::swap(prev_grey_, grey_);
  prev_T_W_C_ = frame.T_W_C;
  have_prev_ = true;
  ++images_;
  return percept_;
}

void PersonDetector::findHands(const robot::CameraFrame& frame) {
  vision::CameraIntrinsics k = visionIntrinsics(frame.intrinsics);
  k = k.scaled(double(params_.width) / k.width);
  const vision::PinholeCamera camera(k);
  // grey_ still holds this image here (swapped with prev_grey_ after).
  const vision::MotionPrediction prediction =
      vision::MotionPrediction::ego(vision::egoMotionPrediction(prev_T_W_C_, frame.T_W_C, k));
  const vision::MotionEstimate& m = motion_.estimate(prev_grey_, grey_, prediction);
  if (m.status != Status::ok) return;
  const std::vector<vision::InterestRegion>& regions =
      regions_.detect(m.edges, cv::Size(params_.width, params_.height));
  const FaceObservation& face = percept_.face;
  int examined = 0;
  for (const vision::InterestRegion& r : regions) {
    if (examined >= params_.hand_candidates || percept_.hand_count >= PersonPercept::kMaxHands) break;
    if (r.response < params_.min_region_response) break;  // sorted: the rest are weaker still
    ++examined;
    // Not the face: outside its box (ours) ...
    if ((r.centre - face.pixel).norm() < 0.5 * face.width_px + r.radius) continue;
    const int rad = std::max(1, int(std::lround(r.radius)));
    const cv::Rect box(int(std::lround(r.centre.x())) - rad, int(std::lround(r.centre.y())) - rad, 2 * rad + 1,
                       2 * rad + 1);
    const double skin = skin_.probability(box);
    if (skin <= params_.min_skin) continue;  // p(K|skin) > ε_s
    // The hand's depth: the face's (ours; a hand of the person is about as far as their face — the
    // 500 mm sphere of §6.3 would shift it by the eye's parallax).
    const Vec3 p_W = frame.T_W_C * camera.backproject(r.centre, face.depth);
    const attention::SesPoint x_S = ses_.fromWorld(p_W);
    if (!x_S.finite()) continue;
    if (faces_.totalWeight() >= params_.min_face_weight && facePrior(x_S) >= params_.max_hand_face_prior)
      continue;  // p(x_S|face) < ε_f
    HandObservation& h = percept_.hands[std::size_t(percept_.hand_count++)];
    h.pixel = r.centre;
    h.radius_px = r.radius;
    h.x_S = x_S;
    h.skin = skin;
    hand_depth_ = x_S.r;
    hands_.add(x_S, frame.stamp);  // p(x_S | hand), Δw_hand = 0.1 (§8.1.2)
  }
}

}  // namespace domo::skills

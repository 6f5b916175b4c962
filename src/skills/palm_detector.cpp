// PalmDetector and PalmPerceptionRunner: PalmServo's perception outside the tick (thesis §9.6.1).
#include "domo/skills/palm_detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/vision/motion_prediction.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

void PalmDetectorParams::validate() const {
  auto bad = [](const char* f, const char* why) {
    throw std::invalid_argument(std::string("PalmDetectorParams.") + f + ": " + why);
  };
  if (!palm_point_H.allFinite()) bad("palm_point_H", "must be finite");
  if (!(palm_radius > 0.0)) bad("palm_radius", "must be > 0");
  if (!(min_scale > 0.0) || !(max_scale > min_scale)) bad("min_scale/max_scale", "need 0 < min_scale < max_scale");
  if (!(max_offset > 0.0)) bad("max_offset", "must be > 0");
  if (!(min_hand_motion >= 0.0)) bad("min_hand_motion", "must be >= 0");
  if (!std::isfinite(min_response)) bad("min_response", "must be finite");
  motion.validate();
  regions.validate();
}

PalmDetector::PalmDetector(const body::RobotModel& model, const PalmDetectorParams& params)
    : params_((params.validate(), params)),
      arm_(model, params.side),
      motion_(params.motion),
      regions_(params.regions) {}

const PalmDetection& PalmDetector::process(const robot::CameraFrame& frame, const body::ArmModel::ArmVec& q) {
  result_ = PalmDetection{};
  if (frame.image.empty() || !q.allFinite() || !frame.T_W_C.matrix().allFinite()) return result_;
  const Iso3 T_C_H = frame.T_W_C.inverse() * arm_.handPose(q);
  const bool primed = !prev_.empty() && prev_.size() == frame.image.size() && prev_.type() == frame.image.type();
  if (primed) {
    const vision::PinholeCamera camera(frame.intrinsics);
    // The kinematic prediction of the palm in the previous image: p_t's pixel and the palm's image radius.
    const Vec3 p1 = prev_T_C_H_ * params_.palm_point_H;
    const Vec3 p2 = T_C_H * params_.palm_point_H;
    const auto pred = camera.project(p1);
    // A_hand (§6.1.2): the projected motion of p_t between the images.
    const auto A = vision::handMotionPrediction(p1, p2, frame.intrinsics);
    if (pred && A) {
      result_.predicted = *pred;
      result_.predicted_radius = frame.intrinsics.f * params_.palm_radius / p1.z();
      result_.predicted_motion = A->col(2).norm();
      if (result_.predicted_motion >= params_.min_hand_motion) {
        const vision::MotionEstimate& m = motion_.estimate(prev_, frame.image, vision::MotionPrediction::hand(*A));
        if (m.status == Status::ok) {
          // InterestRegions (§6.2) on the edges weighted by their agreement with the hand's motion.
          const auto& regions = regions_.detect(m.edges, prev_.size());
          result_.regions = static_cast<int>(regions.size());
          const vision::InterestRegion* best = nullptr;
          for (const vision::InterestRegion& r : regions) {
            if (!(r.response > params_.min_response)) continue;
            const double scale = r.radius / result_.predicted_radius;
            if (scale < params_.min_scale || scale > params_.max_scale) continue;  // the fingertips are smaller
            if ((r.centre - result_.predicted).norm() > params_.max_offset * result_.predicted_radius) continue;
            ++result_.candidates;
            if (best == nullptr || r.response > best->response) best = &r;
          }
          if (best != nullptr) {
            result_.region = *best;
            TipSighting& s = result_.sighting;
            s.stamp = prev_stamp_;
            s.frame = prev_index_;
            s.status = Status::ok;
            s.pixel = best->centre;
            s.T_C_H = prev_T_C_H_;
            s.tracked = false;
          }
        }
      }
    }
  }
  frame.image.copyTo(prev_);
  prev_T_C_H_ = T_C_H;
  prev_stamp_ = frame.stamp;
  prev_index_ = frame.index;
  return result_;
}

PalmPerceptionRunner::PalmPerceptionRunner(robot::Robot& robot, PalmDetector& detector, LatestValue<TipSighting>& out)
    : robot_(robot), detector_(detector), out_(out) {}

bool PalmPerceptionRunner::poll() {
  if (robot_.readState(state_) == Status::ok) {
    const std::size_t i = count_ % kHistory;
    stamps_[i] = state_.stamp;
    angles_[i] = state_.angle.segment<6>(static_cast<Eigen::Index>(body::armBegin(detector_.params().side)));
    ++count_;
  }
  if (count_ == 0) return false;
  if (robot_.grabFrame(detector_.params().eye, frame_) != Status::ok) return false;
  if (frame_.index == last_index_ || frame_.image.empty()) return false;
  last_index_ = frame_.index;
  // The arm as measured nearest the capture.
  std::size_t best = 0;
  double best_dt = INFINITY;
  for (std::size_t k = 0; k < std::min(count_, kHistory); ++k) {
    const double dt = std::abs(stamps_[k] - frame_.stamp);
    if (dt < best_dt) {
      best_dt = dt;
      best = k;
    }
  }
  const PalmDetection& d = detector_.process(frame_, angles_[best]);
  ++processed_;
  if (d.sighting.status == Status::ok) {
    out_.write(d.sighting);
    ++published_;
  }
  return true;
}

}  // namespace domo::skills

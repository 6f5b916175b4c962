#include "domo/robot/kinematic_robot.hpp"

#include <algorithm>
#include <cmath>

namespace domo::robot {

KinematicRobot::KinematicRobot(const KinematicRobotParams& params) : Robot(params.limits), params_(params) {
  if (!params_.initial_angle.allFinite()) throw std::invalid_argument("KinematicRobot: initial_angle is not finite");
  if (!(params_.camera_rate > 0.0)) throw std::invalid_argument("KinematicRobot: camera_rate must be > 0");
  if (params_.audio_sample_rate <= 0) throw std::invalid_argument("KinematicRobot: audio_sample_rate must be > 0");
  if (params_.camera.width <= 0 || params_.camera.height <= 0 || !(params_.camera.f > 0.0)) {
    throw std::invalid_argument("KinematicRobot: camera intrinsics need f > 0 and a positive image size");
  }
  state_.angle = params_.initial_angle;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    commands_[i].angle = params_.initial_angle[static_cast<Eigen::Index>(i)];
    commands_[i].mode = JointMode::zero_force;
  }
  spoken_.reserve(params_.spoken_capacity);
}

void KinematicRobot::advance(std::int64_t, std::int64_t dt_ns) noexcept {
  if (dt_ns <= 0) return;
  const double dt = nsToSeconds(dt_ns);
  now_ns_ += dt_ns;
  // Perfect tracking: an angle-mode joint is at its commanded angle; a zero-force joint stays.
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const JointCommand& c = commands_[i];
    const double before = state_.angle[k];
    if (c.mode == JointMode::angle) {
      state_.angle[k] = std::clamp(c.angle, limits().angle_min[k], limits().angle_max[k]);
    }
    state_.velocity[k] = (state_.angle[k] - before) / dt;
  }
  state_.stamp = time();
  state_.torque.setZero();
  if (torque_script_) torque_script_(state_.stamp, state_, state_.torque);
  state_.head_gyro = gyro_script_ ? gyro_script_(state_.stamp, state_) : Vec3::Zero();
  ++state_.sequence;
}

Status KinematicRobot::doReadState(RobotState& out) noexcept {
  out = state_;
  const bool fresh = !read_once_ || state_.sequence != last_read_sequence_;
  read_once_ = true;
  last_read_sequence_ = state_.sequence;
  return fresh ? Status::ok : Status::stale;
}

Status KinematicRobot::doCommand(const RobotCommand& cmd) noexcept {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!((cmd.mask >> i) & 1u)) continue;
    commands_[i] = cmd.joints[i];
    ++command_counts_[i];
  }
  return Status::ok;
}

Iso3 KinematicRobot::defaultCameraPose(Eye eye) const noexcept {
  // {C} axes in {W}: x_C = -y_W (image right), y_C = -z_W (image down), z_C = +x_W (forward).
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  Iso3 T = Iso3::Identity();
  T.linear() = R;
  const double side = eye == Eye::right ? -0.5 : 0.5;  // the right eye is at -y
  T.translation() = params_.head_position + Vec3(0.0, side * params_.eye_baseline, 0.0);
  return T;
}

Status KinematicRobot::doGrabFrame(Eye eye, CameraFrame& out) {
  // The latest frame of a 30 Hz camera: captured at the last multiple of the frame period.
  const double period = 1.0 / params_.camera_rate;
  const auto index = static_cast<std::int64_t>(std::floor(time() / period + 1e-9));
  out.stamp = static_cast<double>(index) * period;
  out.index = index;
  out.eye = eye;
  out.intrinsics = params_.camera;
  out.T_W_C = defaultCameraPose(eye);
  out.joint_angles = state_.angle;
  out.image.create(params_.camera.height, params_.camera.width, CV_8UC3);  // reuses the buffer when the size matches
  if (camera_script_) {
    camera_script_(out.stamp, eye, state_, out);
  } else {
    out.image.setTo(cv::Scalar(128, 128, 128));
  }
  ++frames_;
  return Status::ok;
}

Status KinematicRobot::doReadAudio(AudioChunk& out) noexcept {
  out.sample_rate = params_.audio_sample_rate;
  out.stamp = nsToSeconds(audio_read_ns_);
  const std::int64_t elapsed = now_ns_ - audio_read_ns_;
  auto n = static_cast<std::size_t>(elapsed * params_.audio_sample_rate / kNanosecondsPerSecond);
  n = std::min(n, AudioChunk::kCapacity);
  if (audio_script_) {
    audio_script_(out.stamp, out.samples.data(), n);
  } else {
    std::fill(out.samples.begin(), out.samples.begin() + static_cast<std::ptrdiff_t>(n), std::int16_t{0});
  }
  out.count = n;
  audio_read_ns_ += static_cast<std::int64_t>(n) * kNanosecondsPerSecond / params_.audio_sample_rate;
  return Status::ok;
}

Status KinematicRobot::doSay(std::string_view utterance) noexcept {
  Utterance u;
  if (!u.say(utterance)) return Status::invalid_input;
  if (spoken_.size() < spoken_.capacity()) spoken_.push_back(u);  // within the reserved capacity
  // Speech "plays" at about 12 characters per second (ours, for speaking()).
  speaking_until_ns_ = now_ns_ + static_cast<std::int64_t>(utterance.size()) * kNanosecondsPerSecond / 12;
  return Status::ok;
}

bool KinematicRobot::doSpeaking() const noexcept { return now_ns_ < speaking_until_ns_; }

std::vector<std::string> KinematicRobot::spoken() const {
  std::vector<std::string> out;
  for (const Utterance& u : spoken_) out.emplace_back(u.view());
  return out;
}

}  // namespace domo::robot

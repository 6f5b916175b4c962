// FaultInjector: fault_injection.hpp.
#include "domo/robot/fault_injection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace domo::robot {

const char* toString(ReadingFault f) noexcept {
  switch (f) {
    case ReadingFault::none: return "none";
    case ReadingFault::nan: return "nan";
    case ReadingFault::frozen: return "frozen";
    case ReadingFault::noise: return "noise";
    case ReadingFault::bias: return "bias";
  }
  return "?";
}

const char* toString(FrameFault f) noexcept {
  switch (f) {
    case FrameFault::none: return "none";
    case FrameFault::drop: return "drop";
    case FrameFault::late: return "late";
    case FrameFault::duplicate: return "duplicate";
    case FrameFault::frozen: return "frozen";
    case FrameFault::black: return "black";
    case FrameFault::stopped: return "stopped";
  }
  return "?";
}

const char* toString(AudioFault f) noexcept {
  switch (f) {
    case AudioFault::none: return "none";
    case AudioFault::stopped: return "stopped";
    case AudioFault::clipped: return "clipped";
  }
  return "?";
}

FaultInjector::FaultInjector(Robot& inner, std::uint64_t seed) : Robot(inner.limits()), inner_(inner), rng_(seed) {}

void FaultInjector::setDeadJoint(Joint j, bool dead) noexcept {
  const std::uint32_t bit = 1u << body::index(j);
  dead_mask_ = dead ? (dead_mask_ | bit) : (dead_mask_ & ~bit);
}

void FaultInjector::setReadingFault(Joint j, ReadingFault f, double value) noexcept {
  JointFault& jf = joints_[body::index(j)];
  jf = JointFault{};
  jf.kind = f;
  jf.value = std::isfinite(value) ? value : 0.0;
}

void FaultInjector::setFrameFault(Eye eye, FrameFault f, double drop_probability, int late_frames) {
  EyeFault& e = eyes_[static_cast<std::size_t>(eye)];
  e.kind = f;
  e.drop_probability = std::clamp(std::isfinite(drop_probability) ? drop_probability : 0.0, 0.0, 1.0);
  e.late_frames = std::max(1, late_frames);
  e.queue.clear();
  e.frozen_image.release();
  e.duplicate_pending = false;
}

void FaultInjector::setAudioFault(AudioFault f, double clip_level) noexcept {
  audio_ = f;
  clip_level_ = std::clamp(std::isfinite(clip_level) ? clip_level : 1.0, 0.0, 1.0);
}

void FaultInjector::clearAll() noexcept {
  commands_lost_ = false;
  dead_mask_ = 0;
  for (JointFault& j : joints_) j = JointFault{};
  for (std::size_t k = 0; k < eyes_.size(); ++k) setFrameFault(static_cast<Eye>(k), FrameFault::none);
  audio_ = AudioFault::none;
}

Status FaultInjector::doReadState(RobotState& out) noexcept {
  const Status s = inner_.readState(out);
  bool faulted = false;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    JointFault& f = joints_[j];
    if (f.kind == ReadingFault::none) continue;
    faulted = true;
    const auto k = static_cast<Eigen::Index>(j);
    switch (f.kind) {
      case ReadingFault::nan:
        out.angle[k] = std::numeric_limits<double>::quiet_NaN();
        out.velocity[k] = std::numeric_limits<double>::quiet_NaN();
        out.torque[k] = std::numeric_limits<double>::quiet_NaN();
        break;
      case ReadingFault::frozen:
        if (!f.captured) {
          f.captured = true;
          f.angle = out.angle[k];
          f.velocity = out.velocity[k];
          f.torque = out.torque[k];
        }
        out.angle[k] = f.angle;
        out.velocity[k] = f.velocity;
        out.torque[k] = f.torque;
        break;
      case ReadingFault::noise: {
        std::normal_distribution<double> n(0.0, f.value);
        out.angle[k] += n(rng_);
        out.velocity[k] += n(rng_);
        out.torque[k] += n(rng_);
        break;
      }
      case ReadingFault::bias:
        out.angle[k] += f.value;
        out.velocity[k] += f.value;
        out.torque[k] += f.value;
        break;
      case ReadingFault::none: break;
    }
  }
  if (faulted) ++counts_.readings_faulted;
  return s;  // Robot::readState flags non-finite values (invalid_input)
}

Status FaultInjector::doCommand(const RobotCommand& cmd) noexcept {
  if (commands_lost_) {
    ++counts_.commands_lost;
    return Status::ok;  // sent, never arrives
  }
  relay_ = cmd;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (((dead_mask_ >> j) & 1u) && ((cmd.mask >> j) & 1u)) {
      JointCommand& c = relay_.joints[j];
      c.mode = JointMode::zero_force;  // the dead actuator gives no torque beyond gravity compensation
      c.stiffness = 0.0;
      c.bias_torque = 0.0;
      ++counts_.dead_commands;
    }
  }
  const CommandCheck c = inner_.command(relay_);
  return c.ok() ? Status::ok : Status::invalid_input;
}

Status FaultInjector::doGrabFrame(Eye eye, CameraFrame& out) {
  EyeFault& e = eyes_[static_cast<std::size_t>(eye)];
  CameraFrame fresh;
  const Status s = inner_.grabFrame(eye, fresh);
  if (s != Status::ok && s != Status::stale) return s;
  const bool is_new = fresh.index != e.inner_index;
  e.inner_index = fresh.index;
  auto deliver = [&](const CameraFrame& f, bool renumber) {
    e.last = f;
    if (renumber) e.last.index = ++e.out_index;
    e.out_index = e.last.index;
    e.has_last = true;
    out = e.last;
    return Status::ok;
  };
  auto repeat = [&]() {
    if (!e.has_last) return Status::no_estimate;
    out = e.last;
    return Status::stale;
  };
  switch (e.kind) {
    case FrameFault::none:
      if (is_new) return deliver(fresh, false);
      return repeat();
    case FrameFault::drop:
      if (is_new && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < e.drop_probability) {
        ++counts_.frames_withheld;
        return repeat();
      }
      if (is_new) return deliver(fresh, false);
      return repeat();
    case FrameFault::late:
      if (is_new) {
        e.queue.push_back(fresh);
        if (static_cast<int>(e.queue.size()) > e.late_frames) {
          CameraFrame f = e.queue.front();
          e.queue.pop_front();
          ++counts_.frames_altered;
          return deliver(f, false);
        }
        ++counts_.frames_withheld;
      }
      return repeat();
    case FrameFault::duplicate:
      if (is_new) {
        e.duplicate_pending = true;
        return deliver(fresh, true);
      }
      if (e.duplicate_pending) {
        e.duplicate_pending = false;
        ++counts_.frames_altered;
        return deliver(e.last, true);  // the same image once more, as if it were a new frame
      }
      return repeat();
    case FrameFault::frozen:
      if (is_new) {
        if (e.frozen_image.empty()) e.frozen_image = fresh.image.clone();
        fresh.image = e.frozen_image.clone();
        ++counts_.frames_altered;
        return deliver(fresh, false);
      }
      return repeat();
    case FrameFault::black:
      if (is_new) {
        fresh.image = cv::Mat::zeros(fresh.image.size(), fresh.image.type());
        ++counts_.frames_altered;
        return deliver(fresh, false);
      }
      return repeat();
    case FrameFault::stopped:
      if (is_new) ++counts_.frames_withheld;
      return repeat();
  }
  return repeat();
}

Status FaultInjector::doGrabStereo(StereoFrame& out) {
  const Status r = doGrabFrame(Eye::right, out.right);
  const Status l = doGrabFrame(Eye::left, out.left);
  if (r == Status::ok && l == Status::ok) return Status::ok;
  return r != Status::ok ? r : l;
}

Status FaultInjector::doReadAudio(AudioChunk& out) noexcept {
  const Status s = inner_.readAudio(out);
  if (audio_ == AudioFault::none || s != Status::ok) return s;
  ++counts_.audio_faulted;
  if (audio_ == AudioFault::stopped) {
    out.count = 0;
    return Status::ok;
  }
  const auto level = static_cast<std::int16_t>(clip_level_ * 32767.0);
  for (std::size_t i = 0; i < out.count; ++i) {
    out.samples[i] = std::clamp<std::int16_t>(out.samples[i], static_cast<std::int16_t>(-level), level);
  }
  return Status::ok;
}

Status FaultInjector::doSay(std::string_view utterance) noexcept { return inner_.say(utterance); }

bool FaultInjector::doSpeaking() const noexcept { return inner_.speaking(); }

}  // namespace domo::robot

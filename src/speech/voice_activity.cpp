#include "domo/speech/voice_activity.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::speech {

void VadParams::validate() const {
  auto bad = [](const char* field, const std::string& why) {
    throw std::invalid_argument(std::string("VadParams.") + field + " " + why);
  };
  if (sample_rate <= 0) bad("sample_rate", "must be > 0");
  if (frame_ms <= 0 || (sample_rate * frame_ms) % 1000 != 0)
    bad("frame_ms", "must be > 0 and a whole number of samples");
  if (!std::isfinite(threshold_db) || threshold_db <= 0.0) bad("threshold_db", "must be finite and > 0");
  if (!std::isfinite(min_rms) || min_rms < 0.0) bad("min_rms", "must be finite and >= 0");
  if (onset_ms < frame_ms) bad("onset_ms", "must be at least one frame");
  if (hangover_ms < frame_ms) bad("hangover_ms", "must be at least one frame");
  if (min_speech_ms < 0) bad("min_speech_ms", "must be >= 0");
  if (max_utterance_ms <= onset_ms) bad("max_utterance_ms", "must exceed onset_ms");
  if (!std::isfinite(floor_time_constant_s) || floor_time_constant_s <= 0.0)
    bad("floor_time_constant_s", "must be > 0");
  if (!std::isfinite(floor_rise_db_per_s) || floor_rise_db_per_s < 0.0) bad("floor_rise_db_per_s", "must be >= 0");
}

VoiceActivityDetector::VoiceActivityDetector(const VadParams& params) : params_(params) {
  params_.validate();
  frame_len_ = static_cast<std::size_t>(params_.sample_rate * params_.frame_ms / 1000);
  onset_frames_ = params_.onset_ms / params_.frame_ms;
  hangover_frames_ = params_.hangover_ms / params_.frame_ms;
  min_frames_ = params_.min_speech_ms / params_.frame_ms;
  max_frames_ = params_.max_utterance_ms / params_.frame_ms;
  threshold_ratio_ = std::pow(10.0, params_.threshold_db / 10.0);
  min_energy_ = params_.min_rms * params_.min_rms;
  const double dt = params_.frame_ms * 1e-3;
  alpha_ = 1.0 - std::exp(-dt / params_.floor_time_constant_s);
  rise_per_frame_ = std::pow(10.0, params_.floor_rise_db_per_s * dt / 10.0);
}

void VoiceActivityDetector::reset() noexcept {
  samples_ = frames_ = 0;
  acc_ = 0.0;
  acc_n_ = 0;
  floor_ = -1.0;
  in_speech_ = false;
  run_ = silence_ = 0;
  seg_start_frame_ = last_speech_frame_ = 0;
}

void VoiceActivityDetector::interrupt() noexcept {
  in_speech_ = false;
  run_ = silence_ = 0;
}

double VoiceActivityDetector::noiseFloorRms() const noexcept { return floor_ < 0.0 ? 0.0 : std::sqrt(floor_); }

std::size_t VoiceActivityDetector::process(const std::int16_t* samples, std::size_t n, SpeechSegment* out,
                                           std::size_t max_out) noexcept {
  std::size_t written = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = samples[i];
    acc_ += s * s;
    ++samples_;
    if (++acc_n_ == frame_len_) {
      frame(acc_ / static_cast<double>(frame_len_), out, max_out, written);
      acc_ = 0.0;
      acc_n_ = 0;
    }
  }
  return written;
}

void VoiceActivityDetector::frame(double e, SpeechSegment* out, std::size_t max_out, std::size_t& written) noexcept {
  const std::uint64_t f = frames_++;
  if (floor_ < 0.0) floor_ = e;  // the first frame is taken as noise
  const double reference = floor_ > min_energy_ ? floor_ : min_energy_;
  const bool speech = e > reference * threshold_ratio_;
  auto emit = [&](std::uint64_t first, std::uint64_t last, bool cut) {
    if (static_cast<int>(last - first + 1) < min_frames_) return;
    if (written < max_out) {
      out[written++] = SpeechSegment{first * frame_len_, (last + 1) * frame_len_, cut};
    } else {
      ++dropped_;
    }
  };
  if (!in_speech_) {
    if (speech) {
      if (++run_ >= onset_frames_) {
        in_speech_ = true;
        seg_start_frame_ = f + 1 - static_cast<std::uint64_t>(run_);
        last_speech_frame_ = f;
        silence_ = 0;
      }
    } else {
      run_ = 0;
      floor_ = e < floor_ ? e : floor_ + alpha_ * (e - floor_);  // down at once, up slowly (ours)
    }
    return;
  }
  // In an utterance.
  floor_ *= rise_per_frame_;
  if (speech) {
    last_speech_frame_ = f;
    silence_ = 0;
  } else {
    if (e < floor_) floor_ = e;
    ++silence_;
  }
  const bool too_long = static_cast<int>(f - seg_start_frame_ + 1) >= max_frames_;
  if (silence_ >= hangover_frames_ || too_long) {
    emit(seg_start_frame_, last_speech_frame_, too_long && silence_ < hangover_frames_);
    in_speech_ = false;
    run_ = 0;
    silence_ = 0;
  }
}

bool VoiceActivityDetector::flush(SpeechSegment& out) noexcept {
  if (!in_speech_) return false;
  in_speech_ = false;
  run_ = silence_ = 0;
  if (static_cast<int>(last_speech_frame_ - seg_start_frame_ + 1) < min_frames_) return false;
  out = SpeechSegment{seg_start_frame_ * frame_len_, (last_speech_frame_ + 1) * frame_len_, false};
  return true;
}

}  // namespace domo::speech

#include "sim_microphone.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "speech_synth.hpp"

namespace domo::sim::detail {
namespace {

std::vector<std::int16_t> synthCallback(const std::string& text, void*) { return synthesiseSpeech(text, 16000, 140); }

}  // namespace

Microphone::Microphone(PersonModel& person, const Scenario& s, const SimParams& p)
    : person_(person), params_(p), noise_(s.seed * 0x85EBu + 13u) {
  speech_audio_ = p.speech_audio && speechSynthesisAvailable();
  // Microphone noise floor: a nominal speech level (RMS 3000) over the person's SNR.
  sigma_ = 3000.0 / std::pow(10.0, s.person.speech_noise_db / 20.0);
  ring_.assign(static_cast<std::size_t>(p.microphone_rate_hz * 30.0), 0);  // 30 s ring
  pending_utterances_.reserve(64);
  if (speech_audio_) {
    person.synthesise = synthCallback;
    // Texts enqueued by the person's constructor (the scenario's script) need audio too.
    for (int i = 0; static_cast<std::size_t>(i) < person.audio().size(); ++i) {
      person.audio()[static_cast<std::size_t>(i)] = synthesiseSpeech(person.text(i));
    }
  }
}

void Microphone::record(double t, double dt) noexcept {
  // Start playing newly spoken utterances.
  const std::size_t total = person_.spokenTotal();
  if (total > audio_read_ + 64) audio_read_ = total - 64;
  if (audio_read_ < total) {
    const SpokenEvent& ev = person_.spoken(audio_read_);
    if (t >= ev.time) {
      playing_ = person_.audioFor(ev.text_index);
      play_pos_ = 0;
      ++audio_read_;
    }
  }
  accum_ += params_.microphone_rate_hz * dt;
  while (accum_ >= 1.0) {
    accum_ -= 1.0;
    double v = sigma_ * noise_.gaussian();
    if (playing_ && play_pos_ < playing_->size()) {
      v += (*playing_)[play_pos_++];
    } else {
      playing_ = nullptr;
    }
    ring_[write_ % ring_.size()] = static_cast<std::int16_t>(std::clamp(v, -32768.0, 32767.0));
    ++write_;
  }
}

std::size_t Microphone::read(std::int16_t* out, std::size_t max_samples) noexcept {
  if (write_ - read_ > ring_.size()) read_ = write_ - ring_.size();  // overrun: drop oldest
  std::size_t n = 0;
  while (n < max_samples && read_ < write_) out[n++] = ring_[read_++ % ring_.size()];
  return n;
}

Status Microphone::readChunk(robot::AudioChunk& out, double now) noexcept {
  out.sample_rate = static_cast<int>(params_.microphone_rate_hz);
  out.count = 0;
  if (!speech_audio_) return Status::no_estimate;
  if (write_ - chunk_read_ > ring_.size()) chunk_read_ = write_ - ring_.size();
  out.stamp = now - static_cast<double>(write_ - chunk_read_) / params_.microphone_rate_hz;
  while (out.count < robot::AudioChunk::kCapacity && chunk_read_ < write_) {
    out.samples[out.count++] = ring_[chunk_read_++ % ring_.size()];
  }
  return Status::ok;
}

std::vector<HeardSpeech> Microphone::takeUtterances() {
  const std::size_t total = person_.spokenTotal();
  if (total > utterance_read_ + 64) utterance_read_ = total - 64;
  for (; utterance_read_ < total; ++utterance_read_) {
    const SpokenEvent& ev = person_.spoken(utterance_read_);
    pending_utterances_.push_back(HeardSpeech{ev.time, person_.text(ev.text_index)});
  }
  std::vector<HeardSpeech> out;
  out.swap(pending_utterances_);
  pending_utterances_.reserve(64);
  return out;
}

}  // namespace domo::sim::detail

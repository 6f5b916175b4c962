#pragma once
// The microphone, a sensor stage of SimRobot's tick (internal to domo::sim; pipeline in
// docs/sim.md): what the person says reaches the robot on two channels. The text channel (a
// speech recogniser's output) reports every utterance; the audio channel, when
// SimParams::speech_audio is on and espeak-ng is built in, mixes the person's synthesised voice
// into a 16 kHz microphone over a seeded noise floor at the person's SNR, kept in a 30 s ring.
// record() does not allocate.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "domo/core/status.hpp"
#include "domo/robot/types.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"
#include "domo/sim/sim_person.hpp"
#include "fast_noise.hpp"
#include "person_model.hpp"

namespace domo::sim::detail {

class Microphone {
 public:
  /// Listens to `person`; with speech audio on, gives the person a voice (texts already in the
  /// script are synthesised now, later ones when enqueued). Keeps references to `person` and `params`.
  Microphone(PersonModel& person, const Scenario& scenario, const SimParams& params);
  Microphone(const Microphone&) = delete;
  Microphone& operator=(const Microphone&) = delete;

  /// True when spoken audio is synthesised into the microphone.
  bool audioEnabled() const noexcept { return speech_audio_; }
  /// The tick's microphone, for the tick starting at t [s] of length dt [s]: starts playing an
  /// utterance whose time has come and records the tick's samples (noise floor plus the voice).
  void record(double t, double dt) noexcept;

  /// Reads up to max_samples samples recorded since the last call (dropping the oldest on an overrun).
  std::size_t read(std::int16_t* out, std::size_t max_samples) noexcept;
  /// The robot interface's read (its own read position): samples since its last call, stamped
  /// with the time of the first one given the time `now` [s]; no_estimate without audio.
  Status readChunk(robot::AudioChunk& out, double now) noexcept;
  /// The text channel: what the person said since the last call.
  std::vector<HeardSpeech> takeUtterances();

 private:
  const PersonModel& person_;
  const SimParams& params_;
  bool speech_audio_ = false;
  std::vector<std::int16_t> ring_;  // the recorded samples
  std::size_t write_ = 0;           // samples recorded so far
  std::size_t read_ = 0;            // read position of read()
  std::size_t chunk_read_ = 0;      // read position of readChunk()
  FastNoise noise_;
  double sigma_ = 95.0;  // noise floor (standard deviation, sample units)
  const std::vector<std::int16_t>* playing_ = nullptr;
  std::size_t play_pos_ = 0;
  double accum_ = 0.0;              // fractional samples due
  std::size_t audio_read_ = 0;      // next spoken event to play
  std::size_t utterance_read_ = 0;  // next spoken event to report
  std::vector<HeardSpeech> pending_utterances_;
};

}  // namespace domo::sim::detail

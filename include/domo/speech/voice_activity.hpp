#pragma once
// VoiceActivityDetector: finds utterances in a stream of 16-bit samples by frame energy against a
// tracked noise floor. It is the endpointer of VocalRequest (what is cut out and handed to the
// recogniser) and decides "no speech" for a buffer. Allocation-free and cheap (one pass over the
// samples), so it runs inside the Slate tick; deterministic (same samples, same segments, whatever
// the chunking).
//
// A 10 ms frame is speech when its mean-square energy is threshold_db above the noise floor (and
// above an absolute minimum, so dither and digital silence are never speech). onset_ms of speech
// frames start an utterance; hangover_ms of non-speech frames end it at its last speech frame.
// The floor follows non-speech frames (down at once, up with time constant floor_time_constant_s)
// and creeps up during long speech (floor_rise_db_per_s) so a step up in noise is absorbed.
// (ours: the thesis used Sphinx2's endpointing with a lavalier microphone.)
#include <cstddef>
#include <cstdint>

namespace domo::speech {

struct VadParams {
  int sample_rate = 16000;             // Hz
  int frame_ms = 10;                   // analysis frame, ms
  double threshold_db = 9.0;           // a frame is speech when its energy is this far above the noise floor, dB
  double min_rms = 60.0;               // frames quieter than this RMS (16-bit units) are never speech
  int onset_ms = 40;                   // consecutive speech that starts an utterance, ms
  int hangover_ms = 400;               // non-speech that ends an utterance, ms (espeak pauses at commas ~250 ms)
  int min_speech_ms = 150;             // utterances shorter than this (clicks) are dropped, ms
  int max_utterance_ms = 8000;         // an utterance is cut at this length, ms
  double floor_time_constant_s = 0.1;  // noise floor tracking of non-speech frames, s
  double floor_rise_db_per_s = 3.0;    // floor creep while in speech, dB/s

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// One utterance: samples [start, end) of the stream (counted from the first sample processed).
struct SpeechSegment {
  std::uint64_t start = 0;  // first sample of the first speech frame
  std::uint64_t end = 0;    // one past the last sample of the last speech frame
  bool cut = false;         // ended by max_utterance_ms rather than by silence
};

class VoiceActivityDetector {
 public:
  explicit VoiceActivityDetector(const VadParams& params = {});

  /// Process n samples. Completed utterances are written to out (at most max_out; more are counted
  /// in droppedSegments()). Returns how many were written. Never allocates.
  std::size_t process(const std::int16_t* samples, std::size_t n, SpeechSegment* out, std::size_t max_out) noexcept;
  /// End of stream: close an utterance in progress (if long enough). Returns true and sets `out` if
  /// one was closed.
  bool flush(SpeechSegment& out) noexcept;
  /// Forget everything (the next sample is sample 0 again).
  void reset() noexcept;
  /// Drop an utterance in progress; keep the noise floor and the sample count
  /// (e.g. while the robot itself speaks).
  void interrupt() noexcept;

  bool inSpeech() const noexcept { return in_speech_; }
  /// Samples processed so far.
  std::uint64_t samplesProcessed() const noexcept { return samples_; }
  /// The noise floor as an RMS (16-bit units).
  double noiseFloorRms() const noexcept;
  std::uint64_t droppedSegments() const noexcept { return dropped_; }
  const VadParams& params() const noexcept { return params_; }

 private:
  void frame(double energy, SpeechSegment* out, std::size_t max_out, std::size_t& written) noexcept;

  VadParams params_;
  std::size_t frame_len_;
  int onset_frames_, hangover_frames_, min_frames_, max_frames_;
  double threshold_ratio_, min_energy_, alpha_, rise_per_frame_;
  // state
  std::uint64_t samples_ = 0;  // samples seen
  std::uint64_t frames_ = 0;   // whole frames processed
  double acc_ = 0.0;           // energy accumulator of the partial frame
  std::size_t acc_n_ = 0;
  double floor_ = -1.0;  // mean-square noise floor (-1: not initialised)
  bool in_speech_ = false;
  int run_ = 0;      // consecutive speech frames before onset
  int silence_ = 0;  // consecutive non-speech frames in speech
  std::uint64_t seg_start_frame_ = 0, last_speech_frame_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace domo::speech

#pragma once
// SpeechSynthesizer: text → 16 kHz mono 16-bit samples with espeak-ng (thesis §8.1.4: "Domo repeats
// the phrase using the Digital DecTalk voice synthesizer"; libdomo uses espeak-ng). Used for the
// robot's own speech output and for the simulated person's voice into the robot's microphone.
// Deterministic: the same text and parameters give the same samples.
//
// espeak-ng is one library-wide engine; every SpeechSynthesizer of the program shares it under a
// mutex, so synthesize() is thread-safe but calls are serialised. Not for a Slate tick (it
// allocates and takes 10-40 ms per phrase): synthesise at setup or on a worker thread.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "domo/core/status.hpp"

namespace domo::speech {

struct SynthesizerParams {
  std::string voice = "en-us";  // espeak-ng voice name, optionally with a variant ("en-us+m3", "en-us+f3")
  int rate_wpm = 140;           // speaking rate, words per minute (espeak-ng 80-450; 140: docs/speech.md)
  int pitch = 50;               // base pitch, 0-100 (espeak-ng's scale, 50 normal)
  int pitch_range = 50;         // pitch range, 0-100 (0 monotone, 50 normal)
  int volume = 100;             // amplitude, 0-200 (espeak-ng's scale, 100 normal)
  int word_gap_ms = 0;          // extra pause between words, ms (espeak-ng's unit of 10 ms at normal rate)
  int sample_rate = 16000;      // output sample rate, Hz (espeak-ng synthesises at 22050 and is resampled)
};

class SpeechSynthesizer {
 public:
  /// Initialises espeak-ng and selects the voice; throws std::invalid_argument naming the field
  /// (rate, pitch, volume, sample rate out of range) or std::runtime_error (espeak-ng data missing,
  /// unknown voice).
  explicit SpeechSynthesizer(const SynthesizerParams& params = {});
  ~SpeechSynthesizer();
  SpeechSynthesizer(SpeechSynthesizer&&) noexcept;
  SpeechSynthesizer& operator=(SpeechSynthesizer&&) noexcept;

  /// Synthesise `text` into `out` (replaced). Status::invalid_input for empty text (only spaces)
  /// or text containing NUL; Status::indeterminate if espeak-ng fails.
  Status synthesize(std::string_view text, std::vector<std::int16_t>& out) const;
  /// The same, throwing std::invalid_argument / std::runtime_error instead of a status.
  std::vector<std::int16_t> synthesize(std::string_view text) const;

  const SynthesizerParams& params() const noexcept;
  /// espeak-ng's native sample rate (22050 Hz).
  int nativeSampleRate() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::speech

#pragma once
// Speech synthesis for the simulated person (internal): espeak-ng → 22.05 kHz → 16 kHz, the
// recipe of ../shared/notes/face-speech.md §C.2. Available when libdomo is built with
// DOMO_WITH_SPEECH; otherwise synthesise() returns no samples and available() is false.
#include <cstdint>
#include <string>
#include <vector>

namespace domo::sim::detail {

/// True when espeak-ng is compiled in.
bool speechSynthesisAvailable() noexcept;

/// Synthesises text with the en-us voice at `rate_wpm`, resampled to `sample_rate` Hz (16000).
/// Thread-safe (espeak-ng is global state; calls are serialised). Empty on failure.
std::vector<std::int16_t> synthesiseSpeech(const std::string& text, int sample_rate = 16000, int rate_wpm = 140);

/// Windowed-sinc (Blackman, 64 taps) resampler used by synthesiseSpeech.
std::vector<std::int16_t> resample(const std::vector<std::int16_t>& in, double in_rate, double out_rate);

}  // namespace domo::sim::detail

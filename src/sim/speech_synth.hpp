#pragma once
// Speech synthesis for the simulated person (internal): the speech layer's SpeechSynthesizer
// (espeak-ng, resampled to the microphone's rate). Available when libdomo is built with
// DOMO_WITH_SPEECH; otherwise synthesiseSpeech() returns no samples and
// speechSynthesisAvailable() is false.
#include <cstdint>
#include <string>
#include <vector>

namespace domo::sim::detail {

/// True when the speech layer is compiled in.
bool speechSynthesisAvailable() noexcept;

/// Synthesises text with the en-us voice at `rate_wpm`, at `sample_rate` Hz (16000).
/// Thread-safe (espeak-ng is one engine; calls are serialised). Empty on failure.
std::vector<std::int16_t> synthesiseSpeech(const std::string& text, int sample_rate = 16000, int rate_wpm = 140);

}  // namespace domo::sim::detail

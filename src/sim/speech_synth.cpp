#include "speech_synth.hpp"

#if defined(DOMO_SIM_HAVE_SPEECH)
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "domo/speech/speech_synthesizer.hpp"
#endif

namespace domo::sim::detail {

#if defined(DOMO_SIM_HAVE_SPEECH)
bool speechSynthesisAvailable() noexcept { return true; }

std::vector<std::int16_t> synthesiseSpeech(const std::string& text, int sample_rate, int rate_wpm) {
  // One synthesizer per (rate, wpm), made on first use: the person's lines are synthesised at
  // scenario set-up, never in the 1 kHz step.
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::unique_ptr<speech::SpeechSynthesizer>> synthesizers;
  std::lock_guard<std::mutex> lock(mutex);
  try {
    auto& s = synthesizers[{sample_rate, rate_wpm}];
    if (!s) {
      speech::SynthesizerParams p;
      p.sample_rate = sample_rate;
      p.rate_wpm = rate_wpm;
      s = std::make_unique<speech::SpeechSynthesizer>(p);
    }
    std::vector<std::int16_t> out;
    if (s->synthesize(text, out) != Status::ok) return {};
    return out;
  } catch (const std::exception&) {
    return {};
  }
}
#else
bool speechSynthesisAvailable() noexcept { return false; }
std::vector<std::int16_t> synthesiseSpeech(const std::string&, int, int) { return {}; }
#endif

}  // namespace domo::sim::detail

#include "domo/speech/speech_synthesizer.hpp"

#include <espeak-ng/speak_lib.h>

#include <mutex>
#include <optional>
#include <stdexcept>

#include "resampler.hpp"

namespace domo::speech {

namespace {

// espeak-ng has one global engine: initialise it once and serialise every use.
std::mutex& engineMutex() {
  static std::mutex m;
  return m;
}
int g_native_rate = 0;  // guarded by engineMutex()

int collect(short* wav, int n, espeak_EVENT* events) {
  if (wav == nullptr || n <= 0 || events == nullptr) return 0;
  auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
  if (out != nullptr) out->insert(out->end(), wav, wav + n);
  return 0;  // continue
}

int initialiseEngine() {
  if (g_native_rate > 0) return g_native_rate;
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 200, nullptr, espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) throw std::runtime_error("SpeechSynthesizer: espeak-ng failed to initialise (is espeak-ng-data installed?)");
  g_native_rate = rate;
  return rate;
}

void checkRange(const char* field, int v, int lo, int hi) {
  if (v < lo || v > hi) {
    throw std::invalid_argument(std::string("SynthesizerParams.") + field + " = " + std::to_string(v) +
                                " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

struct SpeechSynthesizer::Impl {
  SynthesizerParams params;
  int native_rate = 0;
  std::optional<detail::Resampler> resampler;

  // Select the voice and parameters (called under the engine mutex before every synthesis, since
  // other synthesizers may have changed the global engine's settings).
  espeak_ERROR apply() const {
    espeak_ERROR e = espeak_SetVoiceByName(params.voice.c_str());
    if (e != EE_OK) return e;
    if ((e = espeak_SetParameter(espeakRATE, params.rate_wpm, 0)) != EE_OK) return e;
    if ((e = espeak_SetParameter(espeakPITCH, params.pitch, 0)) != EE_OK) return e;
    if ((e = espeak_SetParameter(espeakRANGE, params.pitch_range, 0)) != EE_OK) return e;
    if ((e = espeak_SetParameter(espeakVOLUME, params.volume, 0)) != EE_OK) return e;
    // espeak-ng's word gap is in units of 10 ms at the normal speed.
    return espeak_SetParameter(espeakWORDGAP, params.word_gap_ms / 10, 0);
  }
};

SpeechSynthesizer::SpeechSynthesizer(const SynthesizerParams& params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  checkRange("rate_wpm", params.rate_wpm, espeakRATE_MINIMUM, espeakRATE_MAXIMUM);
  checkRange("pitch", params.pitch, 0, 100);
  checkRange("pitch_range", params.pitch_range, 0, 100);
  checkRange("volume", params.volume, 0, 200);
  checkRange("word_gap_ms", params.word_gap_ms, 0, 2000);
  checkRange("sample_rate", params.sample_rate, 8000, 48000);
  if (params.voice.empty()) throw std::invalid_argument("SynthesizerParams.voice is empty");
  std::lock_guard<std::mutex> lock(engineMutex());
  impl_->native_rate = initialiseEngine();
  if (impl_->apply() != EE_OK) {
    throw std::runtime_error("SpeechSynthesizer: espeak-ng has no voice '" + params.voice + "'");
  }
  if (params.sample_rate != impl_->native_rate) impl_->resampler.emplace(impl_->native_rate, params.sample_rate);
}

SpeechSynthesizer::~SpeechSynthesizer() = default;
SpeechSynthesizer::SpeechSynthesizer(SpeechSynthesizer&&) noexcept = default;
SpeechSynthesizer& SpeechSynthesizer::operator=(SpeechSynthesizer&&) noexcept = default;

const SynthesizerParams& SpeechSynthesizer::params() const noexcept { return impl_->params; }
int SpeechSynthesizer::nativeSampleRate() const noexcept { return impl_->native_rate; }

Status SpeechSynthesizer::synthesize(std::string_view text, std::vector<std::int16_t>& out) const {
  out.clear();
  bool has_text = false;
  for (char c : text) {
    if (c == '\0') return Status::invalid_input;
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') has_text = true;
  }
  if (!has_text) return Status::invalid_input;
  const std::string z(text);  // NUL-terminated copy for espeak-ng
  std::vector<std::int16_t> native;
  native.reserve(z.size() * 2500);
  {
    std::lock_guard<std::mutex> lock(engineMutex());
    if (impl_->apply() != EE_OK) return Status::indeterminate;
    espeak_SetSynthCallback(&collect);
    const espeak_ERROR e =
        espeak_Synth(z.c_str(), z.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_AUTO, nullptr, &native);
    if (e != EE_OK) return Status::indeterminate;
    espeak_Synchronize();  // a no-op in synchronous mode; kept for clarity
    // The callback stays installed: it ignores calls without a destination (user_data == nullptr).
  }
  if (native.empty()) return Status::indeterminate;
  out = impl_->resampler ? impl_->resampler->process(native.data(), native.size()) : std::move(native);
  return Status::ok;
}

std::vector<std::int16_t> SpeechSynthesizer::synthesize(std::string_view text) const {
  std::vector<std::int16_t> out;
  const Status s = synthesize(text, out);
  if (s == Status::invalid_input) throw std::invalid_argument("SpeechSynthesizer: empty text or text with NUL");
  if (s != Status::ok) throw std::runtime_error("SpeechSynthesizer: espeak-ng failed on '" + std::string(text) + "'");
  return out;
}

}  // namespace domo::speech

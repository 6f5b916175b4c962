#include "domo/speech/speech_synthesizer.hpp"

#include <espeak-ng/speak_lib.h>

#include <atomic>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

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
  if (rate <= 0)
    throw std::runtime_error("SpeechSynthesizer: espeak-ng failed to initialise (is espeak-ng-data installed?)");
  g_native_rate = rate;
  return rate;
}

#ifndef DOMO_ESPEAKNG_DATADIR
#define DOMO_ESPEAKNG_DATADIR "/usr/lib/x86_64-linux-gnu/espeak-ng-data"
#endif

std::string lowerCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// espeak-ng keeps state from one utterance to the next (the pitch "flutter" phase, and more), so the
// same text gives different samples each time. Determinism (ours): a private copy of the voice with
// flutter 0, and a fixed primer utterance synthesised (and discarded) before every synthesis, which
// puts the engine into the same state whatever was said before (tests/speech/synthesizer_test.cpp).
// Returns the text of that voice file. Call under the engine mutex.
std::string deterministicVoice(const std::string& voice) {
  const std::size_t plus = voice.find('+');
  const std::string base = lowerCase(voice.substr(0, plus));
  const std::string variant = plus == std::string::npos ? "" : voice.substr(plus + 1);
  const char* env = std::getenv("ESPEAK_DATA_PATH");
  const std::filesystem::path data =
      env && *env ? std::filesystem::path(env) / "espeak-ng-data" : std::filesystem::path(DOMO_ESPEAKNG_DATADIR);
  std::string identifier;
  const espeak_VOICE** voices = espeak_ListVoices(nullptr);
  for (int i = 0; voices && voices[i] && identifier.empty(); ++i) {
    const espeak_VOICE* v = voices[i];
    const std::string id = v->identifier ? v->identifier : "";
    const std::string lid = lowerCase(id);
    bool match =
        (v->name && lowerCase(v->name) == base) || lid == base ||
        (lid.size() > base.size() && lid.compare(lid.size() - base.size() - 1, std::string::npos, "/" + base) == 0);
    // languages: pairs of a priority byte and a NUL-terminated name, ended by a 0 priority
    for (const char* l = v->languages; l && *l && !match; l += std::char_traits<char>::length(l + 1) + 2) {
      match = lowerCase(l + 1) == base;
    }
    if (match) identifier = id;
  }
  if (identifier.empty()) return {};
  std::string text = readFile(data / "lang" / identifier);
  if (text.empty()) text = readFile(data / "voices" / identifier);
  if (text.empty()) return {};
  if (!variant.empty()) {
    const std::string v = readFile(data / "voices" / "!v" / variant);
    if (v.empty()) return {};
    std::istringstream lines(v);
    std::string line;
    text += "\n";
    while (std::getline(lines, line)) {
      const std::string key = line.substr(0, line.find_first_of(" \t"));
      if (key == "name" || key == "language") continue;
      text += line + "\n";
    }
  }
  text += "\nflutter 0\n";
  return text;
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
  std::filesystem::path voice_file;  // the deterministic copy of the voice (deleted with the synthesizer)

  ~Impl() {
    std::error_code ec;
    if (!voice_file.empty()) std::filesystem::remove(voice_file, ec);
  }

  // Select the voice and parameters (called under the engine mutex before every synthesis, since
  // other synthesizers may have changed the global engine's settings).
  espeak_ERROR apply() const {
    espeak_ERROR e = espeak_SetVoiceByFile(voice_file.c_str());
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
  const std::string voice = deterministicVoice(params.voice);
  if (voice.empty()) throw std::runtime_error("SpeechSynthesizer: espeak-ng has no voice '" + params.voice + "'");
  static std::atomic<unsigned> counter{0};
  impl_->voice_file = std::filesystem::temp_directory_path() /
                      ("domo-voice-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  {
    std::ofstream out(impl_->voice_file);
    out << voice;
    if (!out) throw std::runtime_error("SpeechSynthesizer: cannot write " + impl_->voice_file.string());
  }
  if (impl_->apply() != EE_OK) {
    throw std::runtime_error("SpeechSynthesizer: espeak-ng rejected the voice '" + params.voice + "'");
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
    static const char kPrimer[] = "a";  // resets the engine's state (see deterministicVoice)
    espeak_Synth(kPrimer, sizeof kPrimer, 0, POS_CHARACTER, 0, espeakCHARS_AUTO, nullptr, nullptr);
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

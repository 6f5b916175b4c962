#include "speech_synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#if defined(DOMO_SIM_HAVE_ESPEAK)
#include <espeak-ng/speak_lib.h>
#endif

namespace domo::sim::detail {

std::vector<std::int16_t> resample(const std::vector<std::int16_t>& in, double in_rate, double out_rate) {
  std::vector<std::int16_t> out;
  if (in.empty() || in_rate <= 0 || out_rate <= 0) return out;
  const double ratio = in_rate / out_rate;
  const std::size_t n_out = static_cast<std::size_t>(std::floor((in.size() - 1) / ratio)) + 1;
  out.resize(n_out);
  const double cutoff = std::min(0.5, 0.5 * out_rate / in_rate) * 0.9;  // cycles per input sample
  const int half = 32;
  for (std::size_t n = 0; n < n_out; ++n) {
    const double x = n * ratio;
    const long k0 = static_cast<long>(std::floor(x)) - half + 1;
    double acc = 0.0;
    for (long k = k0; k < k0 + 2 * half; ++k) {
      if (k < 0 || k >= static_cast<long>(in.size())) continue;
      const double tau = x - static_cast<double>(k);
      const double arg = 2.0 * cutoff * tau;
      const double sinc = std::abs(arg) < 1e-12 ? 1.0 : std::sin(M_PI * arg) / (M_PI * arg);
      const double u = (tau + half) / (2.0 * half);  // window position in [0, 1]
      const double w = (u < 0 || u > 1) ? 0.0 : 0.42 - 0.5 * std::cos(2 * M_PI * u) + 0.08 * std::cos(4 * M_PI * u);
      acc += in[static_cast<std::size_t>(k)] * 2.0 * cutoff * sinc * w;
    }
    out[n] = static_cast<std::int16_t>(std::clamp(acc, -32768.0, 32767.0));
  }
  return out;
}

#if defined(DOMO_SIM_HAVE_ESPEAK)
namespace {
std::mutex g_espeak_mutex;
int g_espeak_rate = 0;
std::vector<std::int16_t>* g_sink = nullptr;

int onSynth(short* wav, int n, espeak_EVENT*) {
  if (wav && n > 0 && g_sink) g_sink->insert(g_sink->end(), wav, wav + n);
  return 0;
}
}  // namespace

bool speechSynthesisAvailable() noexcept { return true; }

std::vector<std::int16_t> synthesiseSpeech(const std::string& text, int sample_rate, int rate_wpm) {
  std::lock_guard<std::mutex> lock(g_espeak_mutex);
  if (g_espeak_rate == 0) {
    g_espeak_rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 200, nullptr, 0);
    if (g_espeak_rate <= 0) {
      g_espeak_rate = 0;
      return {};
    }
    espeak_SetSynthCallback(onSynth);
    espeak_SetVoiceByName("en-us");
  }
  espeak_SetParameter(espeakRATE, rate_wpm, 0);
  std::vector<std::int16_t> raw;
  g_sink = &raw;
  const espeak_ERROR e = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_AUTO, nullptr,
                                      nullptr);
  g_sink = nullptr;
  if (e != EE_OK) return {};
  return resample(raw, g_espeak_rate, sample_rate);
}
#else
bool speechSynthesisAvailable() noexcept { return false; }
std::vector<std::int16_t> synthesiseSpeech(const std::string&, int, int) { return {}; }
#endif

}  // namespace domo::sim::detail

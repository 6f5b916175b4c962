#pragma once
// Shared helpers of the speech tests: synthesised utterances (cached per voice), padding and
// seeded white noise at a given SNR.
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "domo/speech/speech_synthesizer.hpp"

namespace domo::speech::testutil {

/// RMS of the voiced part of a signal (samples with |x| > 200), as docs/speech.md "Set-up" measures SNR.
inline double voicedRms(const std::vector<std::int16_t>& a) {
  double e = 0.0;
  std::size_t k = 0;
  for (std::int16_t s : a) {
    if (std::abs(static_cast<int>(s)) > 200) {
      e += static_cast<double>(s) * s;
      ++k;
    }
  }
  return k ? std::sqrt(e / static_cast<double>(k)) : 0.0;
}

/// Pad with `pad_s` of zeros each side, then add white Gaussian noise at snr_db below the voiced
/// RMS (snr_db < 0: no noise).
inline std::vector<std::int16_t> withNoise(const std::vector<std::int16_t>& speech, double snr_db, std::uint64_t seed,
                                           double pad_s = 0.3) {
  const auto pad = static_cast<std::size_t>(pad_s * 16000);
  std::vector<std::int16_t> out(pad, 0);
  out.insert(out.end(), speech.begin(), speech.end());
  out.insert(out.end(), pad, 0);
  if (snr_db >= 0.0) {
    const double sigma = voicedRms(speech) / std::pow(10.0, snr_db / 20.0);
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    for (auto& s : out) {
      const double x = std::round(s + noise(gen));
      s = static_cast<std::int16_t>(x > 32767 ? 32767 : (x < -32768 ? -32768 : x));
    }
  }
  return out;
}

/// White Gaussian noise of a given RMS.
inline std::vector<std::int16_t> whiteNoise(std::size_t n, double rms, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0.0, rms);
  std::vector<std::int16_t> out(n);
  for (auto& s : out) {
    const double x = std::round(noise(gen));
    s = static_cast<std::int16_t>(x > 32767 ? 32767 : (x < -32768 ? -32768 : x));
  }
  return out;
}

}  // namespace domo::speech::testutil

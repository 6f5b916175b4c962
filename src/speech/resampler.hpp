#pragma once
// Rational-ratio resampling with a polyphase windowed-sinc filter (Blackman window), e.g. espeak-ng's
// 22050 Hz output to the recogniser's 16 kHz (L/M = 320/441). Deterministic; the filter bank is
// computed once per ratio.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace domo::speech::detail {

inline constexpr double kPi = 3.14159265358979323846;

class Resampler {
 public:
  /// half_taps: filter half-length in input samples; cutoff: -6 dB point as a fraction of the lower
  /// Nyquist frequency.
  Resampler(int in_rate, int out_rate, int half_taps = 32, double cutoff = 0.9)
      : in_rate_(in_rate), out_rate_(out_rate), half_taps_(half_taps) {
    if (in_rate <= 0 || out_rate <= 0) throw std::invalid_argument("Resampler: sample rates must be > 0");
    const int g = std::gcd(in_rate, out_rate);
    up_ = out_rate / g;
    down_ = in_rate / g;
    if (up_ > 4096) throw std::invalid_argument("Resampler: the rate ratio needs more than 4096 phases");
    const double fc = cutoff * 0.5 * std::min(1.0, static_cast<double>(out_rate) / in_rate);  // cycles per input sample
    const int taps = 2 * half_taps_;
    bank_.assign(static_cast<std::size_t>(up_) * static_cast<std::size_t>(taps), 0.0f);
    for (int phase = 0; phase < up_; ++phase) {
      // Output at input position i + phase/up; tap k multiplies x[i - half_taps + 1 + k].
      const double frac = static_cast<double>(phase) / up_;
      double sum = 0.0;
      float* h = &bank_[static_cast<std::size_t>(phase) * static_cast<std::size_t>(taps)];
      for (int k = 0; k < taps; ++k) {
        const double tau = static_cast<double>(k - half_taps_ + 1) - frac;  // input offset from the output instant
        const double x = 2.0 * fc * tau;
        const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(kPi * x) / (kPi * x);
        const double u = (tau + half_taps_) / (2.0 * half_taps_);  // 0..1 across the window
        const double w =
            (u <= 0.0 || u >= 1.0) ? 0.0 : 0.42 - 0.5 * std::cos(2.0 * kPi * u) + 0.08 * std::cos(4.0 * kPi * u);
        const double v = 2.0 * fc * sinc * w;
        h[k] = static_cast<float>(v);
        sum += v;
      }
      for (int k = 0; k < taps; ++k) h[k] = static_cast<float>(h[k] / sum);  // unit DC gain per phase
    }
  }

  int inRate() const noexcept { return in_rate_; }
  int outRate() const noexcept { return out_rate_; }

  /// Resample a whole signal (zeros outside it); output length round(n * out / in).
  std::vector<std::int16_t> process(const std::int16_t* in, std::size_t n) const {
    if (up_ == down_) return std::vector<std::int16_t>(in, in + n);
    const std::size_t n_out = static_cast<std::size_t>(
        (static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(up_) + static_cast<std::uint64_t>(down_ / 2)) /
        static_cast<std::uint64_t>(down_));
    std::vector<std::int16_t> out(n_out);
    const int taps = 2 * half_taps_;
    for (std::size_t j = 0; j < n_out; ++j) {
      const std::uint64_t pos = static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(down_);
      const auto i = static_cast<std::int64_t>(pos / static_cast<std::uint64_t>(up_));
      const auto phase = static_cast<std::size_t>(pos % static_cast<std::uint64_t>(up_));
      const float* h = &bank_[phase * static_cast<std::size_t>(taps)];
      const std::int64_t first = i - half_taps_ + 1;
      double acc = 0.0;
      for (int k = 0; k < taps; ++k) {
        const std::int64_t idx = first + k;
        if (idx < 0 || idx >= static_cast<std::int64_t>(n)) continue;
        acc += static_cast<double>(h[k]) * in[idx];
      }
      const double r = std::round(acc);
      out[j] = static_cast<std::int16_t>(r > 32767.0 ? 32767.0 : (r < -32768.0 ? -32768.0 : r));
    }
    return out;
  }

 private:
  int in_rate_;
  int out_rate_;
  int half_taps_;
  int up_ = 1;
  int down_ = 1;
  std::vector<float> bank_;  // up_ phases x 2*half_taps_ taps
};

}  // namespace domo::speech::detail

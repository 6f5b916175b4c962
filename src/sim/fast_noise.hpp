#pragma once
// Sensor noise inside the physics loop (internal to domo::sim): a small, fast, deterministic noise
// source, seeded, that does not allocate. Used by the eyes (image noise) and the microphone.
#include <cstdint>

namespace domo::sim::detail {

/// xorshift64*, approximately Gaussian by summing four uniforms.
struct FastNoise {
  std::uint64_t s;
  explicit FastNoise(std::uint64_t seed) : s(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  std::uint64_t next() noexcept {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Dull;
  }
  /// Zero mean, unit variance (sum of 4 uniforms, scaled).
  double gaussian() noexcept {
    double acc = 0.0;
    for (int i = 0; i < 4; ++i) acc += static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
    return (acc - 2.0) * 1.7320508075688772;  // var of the sum is 4/12
  }
};

}  // namespace domo::sim::detail

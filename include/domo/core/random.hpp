#pragma once
// Seeded random numbers. Every random choice in libdomo takes an Rng constructed from a seed, so
// the same seed gives the same run (docs/architecture.md "Conventions").
#include <cstdint>
#include <random>

#include "domo/core/types.hpp"

namespace domo {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed), seed_(seed) {}

  std::uint64_t seed() const noexcept { return seed_; }

  /// Uniform in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  /// Uniform integer in [lo, hi] (inclusive).
  int uniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  /// Normal with the given mean and standard deviation.
  double normal(double mean = 0.0, double stddev = 1.0) {
    return std::normal_distribution<double>(mean, stddev)(engine_);
  }
  bool bernoulli(double p) { return uniform() < p; }

  Vec3 uniformInBox(const Vec3& lo, const Vec3& hi) {
    return Vec3(uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y()), uniform(lo.z(), hi.z()));
  }
  Vec3 normal3(double stddev) { return Vec3(normal(0, stddev), normal(0, stddev), normal(0, stddev)); }
  /// A uniformly distributed unit vector.
  Vec3 unitVector() {
    Vec3 v;
    do {
      v = normal3(1.0);
    } while (v.norm() < 1e-9);
    return v.normalized();
  }

  /// A derived seed for a sub-component, so components draw independent but reproducible streams.
  std::uint64_t fork() { return std::uniform_int_distribution<std::uint64_t>()(engine_); }

  std::mt19937_64& engine() noexcept { return engine_; }

 private:
  std::mt19937_64 engine_;
  std::uint64_t seed_;
};

}  // namespace domo

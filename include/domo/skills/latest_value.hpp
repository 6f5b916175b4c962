#pragma once
// LatestValue<T>: a lock-free single-producer single-consumer hand-off of the newest value (a triple
// buffer). The perception front end (face detection, which allocates inside OpenCV) runs outside the
// Slate tick — on its own thread on hardware, or between cycles in simulation — and publishes its
// results here; the Slate module that reads them in the tick never allocates, locks or blocks.
// T must be a fixed-size value whose copy does not allocate (a percept of numbers and Eigen
// fixed-size vectors).
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace domo::skills {

template <typename T>
class LatestValue {
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "LatestValue<T> needs a fixed-size value type");

 public:
  /// Producer: publish a new value (overwrites one the consumer has not taken).
  void write(const T& v) noexcept {
    slots_[back_] = v;
    // Swap the back buffer with the middle one and mark the middle as fresh.
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
    ++written_;
  }
  /// Consumer: take the newest value if one arrived since the last call (true), else leave `out`.
  bool read(T& out) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    out = slots_[front_];
    return true;
  }
  /// Values written so far (producer side).
  std::uint64_t written() const noexcept { return written_; }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndex = 0x3;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                // producer's slot
  std::uint8_t front_ = 1;               // consumer's slot
  std::atomic<std::uint8_t> middle_{2};  // the exchanged slot, with the fresh bit
  std::uint64_t written_ = 0;
};

}  // namespace domo::skills

#pragma once
// A bounded lock-free single-producer single-consumer queue of copyable values: the hand-off
// between the Slate tick and the recognition worker (docs/speech.md, "Threading"). Storage is
// allocated at construction; push, pop and front never allocate, lock or block.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace domo::speech::detail {

template <typename T>
class SpscQueue {
 public:
  /// capacity is rounded up to a power of two.
  explicit SpscQueue(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity must be > 0");
    std::size_t c = 1;
    while (c < capacity) c <<= 1;
    slots_.resize(c);
    mask_ = c - 1;
  }

  std::size_t capacity() const noexcept { return slots_.size(); }

  /// Producer: false if full (the value is not queued).
  bool push(const T& v) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) return false;
    slots_[tail & mask_] = v;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: the oldest value, or nullptr if empty (valid until pop).
  const T* front() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head & mask_];
  }
  /// Consumer: remove the oldest value into out; false if empty.
  bool pop(T& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: drop the oldest value (after front()).
  void drop() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  bool empty() const noexcept { return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire); }

 private:
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::uint64_t> head_{0};  // consumer position
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // producer position
};

}  // namespace domo::speech::detail

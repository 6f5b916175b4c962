#pragma once
// Counts heap allocations made by the current thread, to prove real-time paths allocate nothing.
// The global operator new/delete of every test binary is replaced (allocation_counter.cpp).
//
//   domo::test::AllocationCounter count;   // starts counting
//   controller.step(...);
//   EXPECT_EQ(count.allocations(), 0u);
#include <cstddef>

namespace domo::test {

std::size_t threadAllocations() noexcept;

class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(threadAllocations()) {}
  std::size_t allocations() const noexcept { return threadAllocations() - start_; }

 private:
  std::size_t start_;
};

}  // namespace domo::test

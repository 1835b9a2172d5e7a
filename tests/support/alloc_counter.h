// Counts heap allocations made by the current thread, for tests that prove a hot call
// (a warm QP solve, a controller step) does not allocate.
//
//   quadmpc::testing::AllocationCounter counter;   // starts counting
//   solver.Solve(...);
//   EXPECT_EQ(counter.count(), 0);
//
// Linking tests/support replaces the global operator new/delete of the test binary;
// counting is per thread, so DDS or gtest threads do not disturb it.
#pragma once

#include <cstdint>

namespace quadmpc::testing {

/// Number of operator-new calls made by this thread since the program started.
std::int64_t ThreadAllocationCount();

/// RAII window: count() is the number of allocations made by this thread since
/// construction.
class AllocationCounter {
 public:
  AllocationCounter() : start_(ThreadAllocationCount()) {}
  std::int64_t count() const { return ThreadAllocationCount() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace quadmpc::testing

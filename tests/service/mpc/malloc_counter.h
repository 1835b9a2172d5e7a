// Counts malloc-family calls of the current thread. tests/support/alloc_counter.h counts
// operator new only, but Eigen's dynamic matrices allocate with std::malloc, so the MPC's
// allocation-free proofs use this counter (which sees both: operator new calls malloc).
#pragma once

#include <cstdint>

namespace quadmpc::mpc::testing {

std::int64_t ThreadMallocCount();

class MallocCounter {
 public:
  MallocCounter() : start_(ThreadMallocCount()) {}
  std::int64_t count() const { return ThreadMallocCount() - start_; }

 private:
  std::int64_t start_;
};

}  // namespace quadmpc::mpc::testing

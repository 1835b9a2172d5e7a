#include "tests/support/alloc_counter.h"

#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace quadmpc::testing {
namespace {

// The counter must see what the "does not allocate" claims are about: Eigen's dynamic
// matrices (malloc), operator new (std::vector, std::make_unique), and not other threads.
TEST(AllocationCounter, SeesEigenAndNewAllocations) {
  const AllocationCounter eigen;
  Eigen::MatrixXd m(20, 20);
  m.setZero();
  EXPECT_GE(eigen.count(), 1);

  const AllocationCounter vector;
  std::vector<double> v(100);
  EXPECT_GE(vector.count(), 1);

  const AllocationCounter unique;
  auto p = std::make_unique<int>(3);
  EXPECT_GE(unique.count(), 1);

  const AllocationCounter none;
  Eigen::Matrix<double, 18, 18> fixed = Eigen::Matrix<double, 18, 18>::Identity();
  fixed *= 2.0;
  EXPECT_EQ(none.count(), 0);

  const AllocationCounter this_thread;
  std::thread other([] {
    std::vector<double> w(1000);
    (void)w;
  });
  other.join();
  EXPECT_LE(this_thread.count(), 2) << "the other thread's vector is not ours (the thread "
                                       "object itself may allocate once here)";
  EXPECT_GT(m.sum() + v.size() + *p + fixed.sum(), 0.0);
}

}  // namespace
}  // namespace quadmpc::testing

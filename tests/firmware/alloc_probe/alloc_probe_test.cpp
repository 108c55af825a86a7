// The allocation probe must itself be trustworthy: it sees every kind of allocation, counts only
// the arming thread, and honours pauses.
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

namespace bimanual::rt {
namespace {

TEST(AllocProbe, IsActive) { EXPECT_TRUE(allocationProbeActive()); }

TEST(AllocProbe, CountsMallocNewAndEigenDynamicMatrices) {
  AllocationScope scope;
  void* volatile p = std::malloc(16);
  std::free(p);
  auto q = std::make_unique<int>(3);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(8, 8);
  std::vector<double> v(100);
  EXPECT_GE(scope.count(), 4u);
  (void)m;
}

TEST(AllocProbe, FixedSizeEigenDoesNotAllocate) {
  Eigen::Matrix<double, 26, 26> a = Eigen::Matrix<double, 26, 26>::Random();
  AllocationScope scope;
  Eigen::Matrix<double, 26, 26> b = a * a.transpose();
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(b.trace(), 0.0);
}

TEST(AllocProbe, CountsOnlyTheArmingThread) {
  AllocationScope scope;
  std::thread other([] {
    for (int i = 0; i < 100; ++i) {
      void* volatile p = std::malloc(32);
      std::free(p);
    }
  });
  const std::uint64_t after_spawn = scope.count();  // std::thread itself may allocate here
  other.join();
  EXPECT_LE(scope.count(), after_spawn + 1) << "the other thread's 100 mallocs were counted";
}

TEST(AllocProbe, PausedSectionsAreNotCounted) {
  AllocationScope scope;
  pauseAllocationCounter();
  void* volatile p = std::malloc(64);
  std::free(p);
  resumeAllocationCounter();
  EXPECT_EQ(scope.count(), 0u);
  p = std::malloc(64);
  std::free(p);
  EXPECT_EQ(scope.count(), 1u);
}

}  // namespace
}  // namespace bimanual::rt

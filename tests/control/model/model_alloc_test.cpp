// Every model algorithm runs >= 10^4 times with zero heap allocations (process-wide probe), and
// under EIGEN_RUNTIME_NO_MALLOC (Debug builds) with Eigen's own malloc guard armed.
#include <gtest/gtest.h>

#include <functional>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "test_paths.hpp"

namespace bimanual {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr int kCalls = 10000;

class ModelAlloc : public ::testing::Test {
 protected:
  void SetUp() override {
    urdf::ChainSpec spec;
    spec.urdf_path = test::pandaUrdf();
    model_ = urdf::loadArm(spec);
    frame_ = model_.frameIndex("panda_pad_contact");
    q_ << 0.1, -0.6, 0.2, -2.1, 0.3, 1.7, 0.5;
    dq_ << 0.5, -0.4, 0.3, 0.2, -0.6, 0.7, 1.0;
    ddq_ << 1.0, 2.0, -1.0, 0.5, -0.3, 2.0, 1.5;
    lambda_ << 0.5, -0.2, 0.1, 3.0, -4.0, 20.0;
  }

  // Runs `body` kCalls times, varying q so the work is not hoisted, and returns allocations.
  std::uint64_t countAllocations(const std::function<void(const Vector7&)>& body) {
    const std::function<void(const Vector7&)>& f = body;  // constructed before arming
    Vector7 q = q_;
    std::uint64_t count = 0;
    {
#ifdef EIGEN_RUNTIME_NO_MALLOC
      Eigen::internal::set_is_malloc_allowed(false);
#endif
      rt::AllocationScope scope;
      for (int n = 0; n < kCalls; ++n) {
        q[n % 7] += 1e-5;
        f(q);
      }
      count = scope.count();
#ifdef EIGEN_RUNTIME_NO_MALLOC
      Eigen::internal::set_is_malloc_allowed(true);
#endif
    }
    return count;
  }

  model::ArmModel model_;
  model::ArmData data_;
  int frame_ = -1;
  Vector7 q_, dq_, ddq_;
  Vector6 lambda_;
};

TEST_F(ModelAlloc, ProbeIsActive) { EXPECT_TRUE(rt::allocationProbeActive()); }

TEST_F(ModelAlloc, ForwardKinematicsAndFramePose) {
  SE3 X;
  EXPECT_EQ(countAllocations([&](const Vector7& q) {
              model::forwardKinematics(model_, data_, q);
              X = model::framePose(model_, data_, frame_);
            }),
            0u);
  EXPECT_TRUE(X.p.allFinite());
}

TEST_F(ModelAlloc, Jacobians) {
  model::Matrix6N<7> Jw, Jl;
  model::forwardKinematics(model_, data_, q_);
  EXPECT_EQ(countAllocations([&](const Vector7&) {
              model::frameJacobianWorld(model_, data_, frame_, Jw);
              model::frameJacobianLocal(model_, data_, frame_, Jl);
            }),
            0u);
}

TEST_F(ModelAlloc, Rnea) {
  Vector7 tau;
  EXPECT_EQ(
      countAllocations([&](const Vector7& q) { model::rnea(model_, data_, q, dq_, ddq_, tau); }),
      0u);
}

TEST_F(ModelAlloc, GravityAndCoriolis) {
  Vector7 G, C;
  EXPECT_EQ(countAllocations([&](const Vector7& q) {
              model::gravity(model_, data_, q, G);
              model::coriolis(model_, data_, q, dq_, C);
            }),
            0u);
}

TEST_F(ModelAlloc, MassMatrix) {
  model::MatrixNN<7> M;
  EXPECT_EQ(countAllocations([&](const Vector7& q) { model::massMatrix(model_, data_, q, M); }),
            0u);
}

TEST_F(ModelAlloc, StaticTorqueAndDerivatives) {
  Vector7 tau_s;
  model::MatrixNN<7> D;
  model::Matrix3N<7> Dr;
  const Vector3 v(0.0, 0.0, -9.81);
  EXPECT_EQ(countAllocations([&](const Vector7& q) {
              model::staticTorque(model_, data_, q, frame_, lambda_, tau_s);
              model::staticTorqueDerivative(model_, data_, q, frame_, lambda_, D);
              model::rotatedVectorDerivative(model_, data_, frame_, v, Dr);
            }),
            0u);
}

TEST_F(ModelAlloc, ProbeSeesAnAllocation) {
  // Guards against a vacuous pass: the same harness counts a deliberate allocation.
#ifndef EIGEN_RUNTIME_NO_MALLOC
  EXPECT_GT(countAllocations([&](const Vector7&) {
              Eigen::VectorXd heap(16);
              heap.setZero();
              EXPECT_EQ(heap.size(), 16);
            }),
            0u);
#else
  rt::AllocationScope scope;
  Eigen::VectorXd heap(16);
  heap.setZero();
  EXPECT_GT(scope.count(), 0u);
#endif
}

}  // namespace
}  // namespace bimanual

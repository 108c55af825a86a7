// Two-arm placement: the right arm's world FK equals X_W_base_R * (FK in its own base frame), the
// left arm's base is the world frame, and world-frame Jacobians/gravity follow the base.
#include <gtest/gtest.h>

#include <random>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/model/bimanual_system.hpp"
#include "panda.hpp"

namespace bimanual {
namespace {

using test::pandaSpec;

using Vector7 = Eigen::Matrix<double, 7, 1>;

TEST(BimanualSystem, DefaultLayoutPutsWorldAtLeftBase) {
  const model::BimanualLayout layout;
  EXPECT_TRUE(layout.X_W_base_left.isApprox(SE3::Identity()));
  EXPECT_NEAR(layout.X_W_base_right.p.y(), -0.6, 1e-15);
  const auto offset = model::BimanualLayout::rightOffsetY(0.9);
  EXPECT_TRUE(offset.X_W_base_right.R.isApprox(Matrix3::Identity()));
  EXPECT_NEAR(offset.X_W_base_right.p.y(), 0.9, 1e-15);
}

TEST(BimanualSystem, RightArmWorldFkIsBaseTimesLocalFk) {
  model::BimanualLayout layout = model::BimanualLayout::rightOffsetY(-0.75);
  layout.X_W_base_right.R = rotationFromRpy(0.0, 0.0, 0.4);  // a yawed right base
  const model::BimanualSystem sys = urdf::loadBimanual(pandaSpec(), pandaSpec(), layout);
  const model::ArmModel local = test::loadPanda();  // same arm, base at the world origin
  model::BimanualData data;
  model::ArmData local_data;
  const int pad = sys.right.frameIndex("panda_pad_contact");
  ASSERT_GE(pad, 0);
  std::mt19937 rng(5);
  for (int n = 0; n < 100; ++n) {
    Vector7 q;
    for (int i = 0; i < 7; ++i) {
      q[i] = std::uniform_real_distribution<double>(local.q_min[i], local.q_max[i])(rng);
    }
    model::forwardKinematics(sys.right, data.right, q);
    model::forwardKinematics(sys.left, data.left, q);
    model::forwardKinematics(local, local_data, q);
    const SE3 X_base_pad = model::framePose(local, local_data, pad);
    const SE3 X_W_pad_R = model::framePose(sys.right, data.right, pad);
    EXPECT_TRUE(X_W_pad_R.isApprox(layout.X_W_base_right * X_base_pad, 1e-12));
    for (int i = 0; i < 7; ++i) {
      EXPECT_TRUE(
          data.right.X_W_joint[i].isApprox(layout.X_W_base_right * local_data.X_W_joint[i], 1e-12));
    }
    // The left arm sits at the world origin.
    EXPECT_TRUE(model::framePose(sys.left, data.left, pad).isApprox(X_base_pad, 1e-12));
    // Gravity is a world vector: a yawed base about z leaves joint torques unchanged.
    Vector7 G_right, G_local;
    model::gravity(sys.right, data.right, q, G_right);
    model::gravity(local, local_data, q, G_local);
    EXPECT_LT((G_right - G_local).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(BimanualSystem, LoadErrorNamesTheSide) {
  urdf::ChainSpec bad = pandaSpec();
  bad.tip_link = "nope";
  try {
    (void)urdf::loadBimanual(pandaSpec(), bad, model::BimanualLayout{});
    ADD_FAILURE() << "a missing tip link must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("right arm: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace bimanual

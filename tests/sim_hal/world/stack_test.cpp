// More boxes than the one object (SimConfig::extra_boxes): each its own body, in contact with the
// table, the others and the pads. A row of books on the table and a box on top of another rest
// where they are put; the single-box API still addresses the first box; too many are refused.
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

SimConfig rowOfBooks() {
  SimConfig c = test::baseConfig();
  c.pad_mode = PadMode::kFreePads;  // no arms needed; the pads stand clear of the books
  c.box.size = Vector3(0.2, 0.08, 0.2);
  c.box.mass = 1.2;
  c.box.position = Vector3(0.5, -0.22, 0.301);  // 1 mm above the table top (z = 0.2)
  c.table.top_centre = Vector3(0.5, -0.3, 0.2);
  for (int i = 1; i <= 2; ++i) {
    BoxConfig b = c.box;
    b.mass = 1.2 - 0.2 * i;
    b.position.y() -= 0.0805 * i;  // side by side, 0.5 mm apart (touching faces: LCP degeneracy)
    c.extra_boxes.push_back(b);
  }
  BoxConfig top = c.box;  // and one lying on the first book
  top.size = Vector3(0.2, 0.08, 0.04);
  top.mass = 0.5;
  top.position.z() += 0.5 * (0.2 + 0.04);
  c.extra_boxes.push_back(top);
  return c;
}

TEST(SimStack, BooksRestWhereTheyArePut) {
  const SimConfig c = rowOfBooks();
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  ASSERT_EQ(w->extraBoxCount(), 3);
  // The pads sit 0.1 mm off the first box's faces (free-pad default); move them out of the way.
  for (int pad = 0; pad < 2; ++pad) {
    SE3 X = w->padContactPose(pad);
    X.p.z() += 0.5;
    w->setPadPose(pad, X);
  }
  for (int k = 0; k < 1000; ++k) {
    for (int pad = 0; pad < 2; ++pad) {
      w->addPadWrench(pad, Vector3(0, 0, 9.81 * w->padMass()), Vector3::Zero());  // hover
    }
    w->step();
  }
  ASSERT_TRUE(w->healthy()) << w->fault();
  // Settled on the table (the 1 mm drop) and on each other, without sinking in or sliding.
  EXPECT_NEAR(w->boxPose().p.z(), 0.3, 1e-3);
  EXPECT_NEAR(w->boxPose().p.y(), c.box.position.y(), 1e-3);
  for (int i = 0; i < 3; ++i) {
    const SE3 X = w->extraBoxPose(i);
    const BoxConfig& b = c.extra_boxes[static_cast<std::size_t>(i)];
    EXPECT_NEAR(X.p.x(), b.position.x(), 1e-3) << "box " << i;
    EXPECT_NEAR(X.p.y(), b.position.y(), 1e-3) << "box " << i;
    EXPECT_NEAR(X.p.z(), b.position.z() - 1e-3, 1e-3) << "box " << i;
    EXPECT_LT(Eigen::AngleAxisd(X.R).angle(), 1e-2) << "box " << i;
    EXPECT_NEAR((w->extraBoxComPosition(i) - X.p).norm(), 0.0, 1e-12);  // no CoM offset here
  }
  EXPECT_DOUBLE_EQ(w->boxMass(), 1.2);  // the single-box API is the first box
}

TEST(SimStack, TooManyBoxesAreRefused) {
  SimConfig c = rowOfBooks();
  c.extra_boxes.resize(kMaxExtraBoxes + 1, c.box);
  std::string error = bimanual::test::errorOf([&] { (void)SimWorld::create(c); });
  EXPECT_NE(error.find("extra boxes"), std::string::npos) << error;
  c = rowOfBooks();
  c.extra_boxes[0].mass = 0.0;
  error = bimanual::test::errorOf([&] { (void)SimWorld::create(c); });
  EXPECT_NE(error.find("extra box"), std::string::npos) << error;
}

}  // namespace
}  // namespace bimanual::sim

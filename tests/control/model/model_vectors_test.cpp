// The Panda test vectors (tests/data/panda_test_vectors.csv, copied from
// shared/reference/franka): flange FK and gUrdf gravity torques reproduced from robots/panda.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "test_paths.hpp"

namespace bimanual {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;

struct Row {
  Vector7 q;
  Vector3 p;
  Matrix3 R;
  Vector7 g_urdf;
};

std::vector<Row> readVectors() {
  std::ifstream in(test::dataPath("panda_test_vectors.csv"));
  std::vector<Row> rows;
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {  // column names
      header_seen = true;
      continue;
    }
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != 33) ADD_FAILURE() << "bad row: " << line;
    if (v.size() != 33) continue;
    Row r;
    for (int i = 0; i < 7; ++i) r.q[i] = v[i];
    r.p = Vector3(v[7], v[8], v[9]);
    for (int i = 0; i < 9; ++i) r.R(i / 3, i % 3) = v[10 + i];
    for (int i = 0; i < 7; ++i) r.g_urdf[i] = v[26 + i];
    rows.push_back(r);
  }
  return rows;
}

TEST(PandaVectors, FlangePoseAndGravityReproduced) {
  const auto rows = readVectors();
  ASSERT_EQ(rows.size(), 10u);
  urdf::ChainSpec spec;
  spec.urdf_path = test::pandaUrdf();
  spec.tip_link = "panda_link8";             // the vectors' gUrdf excludes our contact pad
  spec.gravity_W = Vector3(0, 0, -9.80665);  // g0 of the CSV header
  const model::ArmModel m = urdf::loadArm(spec);
  const int flange = m.frameIndex("panda_link8");
  ASSERT_GE(flange, 0);
  model::ArmData d;
  for (const Row& r : rows) {
    model::forwardKinematics(m, d, r.q);
    const SE3 X = model::framePose(m, d, flange);
    EXPECT_LT((X.p - r.p).cwiseAbs().maxCoeff(), 1e-8) << r.q.transpose();
    EXPECT_LT((X.R - r.R).cwiseAbs().maxCoeff(), 1e-8) << r.q.transpose();
    Vector7 G;
    model::gravity(m, d, r.q, G);
    EXPECT_LT((G - r.g_urdf).cwiseAbs().maxCoeff(), 1e-6)
        << "q " << r.q.transpose() << "\nG " << G.transpose() << "\nref " << r.g_urdf.transpose();
  }
}

TEST(PandaVectors, ReadyPoseNeedsAbout18NmOnJoint4) {
  // A sanity anchor from the reference README: holding the ready pose takes ~18.5 N*m on joint 4.
  const auto rows = readVectors();
  ASSERT_GE(rows.size(), 2u);
  urdf::ChainSpec spec;
  spec.urdf_path = test::pandaUrdf();
  spec.tip_link = "panda_link8";
  const model::ArmModel m = urdf::loadArm(spec);
  model::ArmData d;
  Vector7 G;
  model::gravity(m, d, rows[1].q, G);
  EXPECT_NEAR(G[3], 18.5, 0.2);
}

}  // namespace
}  // namespace bimanual

// The bimanual_model host tool: on the Panda (tip panda_link8, ready pose) its JSON reproduces the
// test vector's flange pose and gUrdf, and its Jacobian/M match the (KDL-checked) library; bad
// input gives a clear message on stderr and a non-zero exit.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "panda.hpp"
#include "process_helpers.hpp"

namespace bimanual {
namespace {

struct ToolRun {
  int status = -1;
  std::string out;
};

// Runs the tool with `args`; `stderr_only` captures stderr instead of stdout.
ToolRun runTool(const std::string& args, bool stderr_only = false) {
  const std::string cmd = std::string("'") + BIMANUAL_MODEL_TOOL + "' " + args +
                          (stderr_only ? " 2>&1 1>/dev/null" : " 2>/dev/null");
  ToolRun r;
  r.status = test::runCommand(cmd, r.out);
  return r;
}

// All numbers of the JSON array that follows "key": (flattening nested arrays).
std::vector<double> field(const std::string& json, const std::string& key) {
  const auto start = json.find("\"" + key + "\":");
  if (start == std::string::npos) return {};
  auto pos = json.find('[', start);
  int depth = 0;
  std::string body;
  for (; pos < json.size(); ++pos) {
    if (json[pos] == '[') ++depth;
    if (json[pos] == ']' && --depth == 0) break;
    body += json[pos];
  }
  std::vector<double> v;
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), number);
       it != std::sregex_iterator(); ++it) {
    v.push_back(std::stod(it->str()));
  }
  return v;
}

const char* const kReady = "\"0 -0.785398163 0 -2.356194490 0 1.570796327 0.785398163\"";

TEST(ModelTool, ReadyPoseMatchesTestVector) {
  const ToolRun r = runTool("--urdf '" + test::pandaUrdf() + "' --q " + kReady +
                            " --tip panda_link8 --gravity 0,0,-9.80665");
  ASSERT_EQ(r.status, 0) << r.out;
  // Row 2 of tests/data/panda_test_vectors.csv (the "ready" pose).
  const std::vector<double> p = {0.306890567, 0.0, 0.590282052};
  const std::vector<double> R = {0.707106781, -0.707106781, 0, -0.707106781, -0.707106781, 0, 0, 0,
                                 -1};
  const std::vector<double> g = {0.0,         -1.770770645, -0.643780401, 18.567247728,
                                 0.633629734, 1.693106357,  0.0};
  const auto pos = field(r.out, "position"), rot = field(r.out, "rotation"),
             grav = field(r.out, "gravity");
  ASSERT_EQ(pos.size(), 3u);
  ASSERT_EQ(rot.size(), 9u);
  ASSERT_EQ(grav.size(), 7u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[i], p[i], 1e-8);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(rot[i], R[i], 1e-8);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(grav[i], g[i], 1e-6);

  // Layout of the matrices: 3x7 row-major linear/angular world Jacobian and 7x7 M.
  urdf::ChainSpec spec = test::pandaSpec();
  spec.tip_link = "panda_link8";
  const model::ArmModel arm = test::loadPanda(spec);
  Eigen::Matrix<double, 7, 1> q;
  q << 0, -0.785398163, 0, -2.356194490, 0, 1.570796327, 0.785398163;
  model::ArmData d;
  model::forwardKinematics(arm, d, q);
  model::Matrix6N<7> J;
  model::frameJacobianWorld(arm, d, arm.frameIndex("panda_link8"), J);
  model::MatrixNN<7> M;
  model::massMatrix(arm, d, q, M);
  const auto Jl = field(r.out, "jacobian_linear"), Ja = field(r.out, "jacobian_angular"),
             Mo = field(r.out, "mass_matrix");
  ASSERT_EQ(Jl.size(), 21u);
  ASSERT_EQ(Ja.size(), 21u);
  ASSERT_EQ(Mo.size(), 49u);
  for (int r_ = 0; r_ < 3; ++r_) {
    for (int c = 0; c < 7; ++c) {
      EXPECT_NEAR(Jl[r_ * 7 + c], J(3 + r_, c), 1e-14);
      EXPECT_NEAR(Ja[r_ * 7 + c], J(r_, c), 1e-14);
    }
  }
  for (int i = 0; i < 49; ++i) EXPECT_NEAR(Mo[i], M(i / 7, i % 7), 1e-14);
  // Joint 1's linear column is z x p: the ready-pose flange in the x-z plane moves along +y.
  EXPECT_NEAR(Jl[7 + 0], p[0], 1e-8);
}

TEST(ModelTool, DefaultTipIsDeepestLinkAndDefaultGravity) {
  const ToolRun r = runTool("--urdf '" + test::pandaUrdf() + "' --q " + kReady);
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("\"tip\": \"panda_pad_contact\""), std::string::npos) << r.out;
  const auto pos = field(r.out, "position");
  ASSERT_EQ(pos.size(), 3u);
  EXPECT_NEAR(pos[2], 0.590282052 - 0.05,
              1e-8);  // pad contact 0.05 m beyond the down-facing flange
}

TEST(ModelTool, BadInputFailsWithMessage) {
  const std::string urdf = "--urdf '" + test::pandaUrdf() + "' ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "--urdf FILE is required"},
      {urdf, "--q \"q1 ... q7\" is required"},
      {"--urdf /nonexistent.urdf --q \"0 0 0 0 0 0 0\"", "/nonexistent.urdf: cannot open file"},
      {"--urdf '" + test::dataPath("urdf/two_joints.urdf") + "' --q \"0 0 0 0 0 0 0\"",
       "has 2 revolute joints"},
      {urdf + "--q \"0 0 0\"", "--q needs 7 joint angles, got 3"},
      {urdf + "--q \"0 0 0 0 0 0 0 0\"", "--q needs 7 joint angles, got 8"},
      {urdf + "--q \"0 0 zero 0 0 0 0\"", "--q: 'zero' is not a number"},
      {urdf + "--q \"0 0 nan 0 0 0 0\"", "--q: 'nan' is not finite"},
      {urdf + "--q \"0 0 0 inf 0 0 0\"", "--q: 'inf' is not finite"},
      {urdf + "--q \"0 0 0 0 0 0 0\" --tip nope", "tip link 'nope' not found"},
      {urdf + "--q \"0 0 0 0 0 0 0\" --gravity 0,-9.81", "--gravity needs 3 components"},
      {urdf + "--q \"0 0 0 0 0 0 0\" --gravity 0,0,x", "--gravity: 'x' is not a number"},
      {urdf + "--q", "--q needs a value"},
      {urdf + "--frobnicate 1", "unknown option '--frobnicate'"},
      {urdf + "--q \"0 0 0 0 0 0 0\" --q \"0 0 0 0 0 0 0\"", "--q is given twice"},
      {urdf + "--q \"0 0 0 90 0 0 0\"", "--q: '90' must be in [-6.28319, 6.28319]"},
      {urdf + "--q \"0 0 0 0 0 0 0\" --gravity 0,0,-981",
       "--gravity: '-981' must be in [-100, 100]"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const ToolRun r = runTool(args, true);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.out.find(message), std::string::npos) << r.out;
    EXPECT_EQ(runTool(args).out, "");  // nothing on stdout
  }
}

}  // namespace
}  // namespace bimanual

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

// A description shipped in the source tree (robots/*/).
std::string robot(const std::string& relative) {
  return "--urdf '" + test::sourcePath("robots/" + relative) + "' --q \"0 0.3 0 -1.5 0 1.8 0\" ";
}

TEST(ModelTool, PublicTreesLoadWithBaseTipAndLumpedJoints) {
  const ToolRun hand = runTool(robot("panda_hand/panda_hand.urdf") +
                               "--base panda_link0 --tip panda_pad_contact "
                               "--lumped panda_finger_joint1=0.0");
  ASSERT_EQ(hand.status, 0) << hand.out;
  // Link 7 + hand + two fingers + pad.
  const auto at = hand.out.find("\"moving_mass\": ");
  ASSERT_NE(at, std::string::npos) << hand.out;
  const double moving_mass = std::stod(hand.out.substr(at + 15));
  const model::ArmModel arm = test::loadPanda();
  double arm_mass = 0;
  for (int i = 0; i < 6; ++i) arm_mass += arm.body[i].mass;
  EXPECT_NEAR(moving_mass, arm_mass + 0.735522 + 0.6544 + 2 * 0.0291 + 0.20, 1e-9);
  EXPECT_NE(hand.out.find("\"panda_leftfinger\""), std::string::npos) << hand.out;
  const ToolRun warned = runTool(robot("panda_hand/panda_hand.urdf") +
                                     "--tip panda_pad_contact --lumped panda_finger_joint1=0.0",
                                 true);
  EXPECT_NE(warned.out.find("bimanual_model: warning: " +
                            test::sourcePath("robots/panda_hand/panda_hand.urdf") +
                            ": joint 'panda_finger_joint2' (prismatic, below link 'panda_hand') is "
                            "held at 0 m (mimics 'panda_finger_joint1')"),
            std::string::npos)
      << warned.out;
  EXPECT_EQ(
      runTool(robot("iiwa14/iiwa14_no_collision.urdf") + "--base base --tip iiwa_link_ee").status,
      0);
  // franka_description's FER inertials: loaded, with the warning on stderr.
  const std::string fer = test::dataPath("urdf/panda_arm_fer_inertials.urdf");
  const std::string fer_args =
      "--urdf '" + fer + "' --q \"0 0.3 0 -1.5 0 1.8 0\" --tip panda_link8";
  EXPECT_EQ(runTool(fer_args).status, 0);
  EXPECT_NE(runTool(fer_args, true)
                .out.find("bimanual_model: warning: " + fer +
                          ": link 'panda_link4' <inertial>: inertia violates "
                          "the triangle inequality"),
            std::string::npos);
  EXPECT_EQ(
      runTool(robot("baxter/baxter.urdf") + "--base left_arm_mount --tip left_gripper").status, 0);
  EXPECT_EQ(
      runTool(robot("baxter/baxter.urdf") + "--base right_arm_mount --tip right_gripper").status,
      0);
}

TEST(ModelTool, TreeErrorsNameTheElementAndTheFix) {
  const std::string hand = robot("panda_hand/panda_hand.urdf");
  const auto data = [](const char* f) {
    return "--urdf '" + test::dataPath(std::string("urdf/") + f) + "' --q \"0 0 0 0 0 0 0\" ";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {hand + "--base panda_link5 --tip panda_link2",
       "tip link 'panda_link2' is not below base link 'panda_link5': name a base that is an "
       "ancestor of the tip"},
      {hand + "--tip panda_pad_contact",
       "joint 'panda_finger_joint1' (prismatic, below link 'panda_hand') moves a side branch off "
       "the "
       "chain: hold it at a position (robot.lumped_joints: {panda_finger_joint1: VALUE} in the "
       "system configuration, --lumped panda_finger_joint1=VALUE for bimanual_model)"},
      {hand, "link 'panda_hand' branches (children "},
      {hand + "--tip panda_pad_contact --lumped panda_finger_joint1=0.5",
       "joint 'panda_finger_joint1' is held at 0.5, outside its limits [0, 0.04]"},
      {hand + "--tip panda_pad_contact --lumped panda_finger_joint1",
       "--lumped: 'panda_finger_joint1' is not JOINT=VALUE"},
      {data("closed_loop.urdf"),
       "link 'panda_link2' is the child of joints 'panda_joint2' and 'shortcut': a closed loop"},
      {data("mimic_on_chain.urdf"),
       "joint 'panda_joint6' on the chain mimics 'panda_joint5': the model's joints are "
       "independent"},
      {data("planar_joint.urdf"),
       "joint 'panda_joint4' has type planar: only revolute (with limits) and fixed joints are "
       "supported on the chain"},
      {data("continuous_joint.urdf"), "has type continuous: the model needs position limits"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const ToolRun r = runTool(args, true);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.out.find(message), std::string::npos) << r.out;
  }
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

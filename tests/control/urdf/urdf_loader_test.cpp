// URDF loader: the good Panda loads with the documented frames and merged inertias; every broken
// variant (generated here from the good file by string edits) is rejected with an error naming the
// file and the element, and never yields a partial model.
#include "bimanual/control/urdf/urdf_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "bimanual/control/model/inertia.hpp"
#include "error_of.hpp"
#include "panda.hpp"
#include "test_paths.hpp"

namespace bimanual {
namespace {

// Replaces the single occurrence of `from` (asserting it exists exactly once).
std::string edit(std::string xml, const std::string& from, const std::string& to) {
  const auto pos = xml.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  EXPECT_EQ(xml.find(from, pos + 1), std::string::npos) << "ambiguous edit: " << from;
  if (pos != std::string::npos) xml.replace(pos, from.size(), to);
  return xml;
}

using test::errorOf;

TEST(UrdfLoader, PandaLoadsWithFramesLimitsAndMergedPad) {
  const model::ArmModel m = urdf::loadArm(test::pandaSpec());
  EXPECT_EQ(m.base_link, "panda_link0");
  EXPECT_EQ(m.source, test::pandaUrdf());
  EXPECT_EQ(m.joint_names[0], "panda_joint1");
  EXPECT_EQ(m.joint_names[6], "panda_joint7");
  ASSERT_EQ(m.num_frames, 4);
  EXPECT_EQ(m.frameIndex("panda_link7"), 0);
  EXPECT_EQ(m.frameIndex("panda_link8"), 1);
  EXPECT_EQ(m.frameIndex("panda_pad"), 2);
  EXPECT_EQ(m.frameIndex("panda_pad_contact"), 3);
  EXPECT_EQ(m.frameIndex("nope"), -1);
  EXPECT_NEAR(m.frames[3].X_joint_frame.p.z(), 0.107 + 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(m.q_min[3], -3.0718);
  EXPECT_DOUBLE_EQ(m.q_max[5], 3.7525);
  EXPECT_DOUBLE_EQ(m.dq_max[6], 2.61);
  EXPECT_DOUBLE_EQ(m.tau_max[0], 87.0);
  EXPECT_DOUBLE_EQ(m.tau_max[4], 12.0);
  // The pad (0.30 kg, CoM 0.107 + 0.03 m along the flange axis) is merged into body 7.
  const double m7 = 0.735522, mp = 0.30;
  EXPECT_NEAR(m.body[6].mass, m7 + mp, 1e-12);
  EXPECT_NEAR(m.body[6].com.z(), (m7 * 6.1597e-02 + mp * 0.137) / (m7 + mp), 1e-12);
  EXPECT_TRUE(m.body[6].I_com.isApprox(m.body[6].I_com.transpose()));
}

TEST(UrdfLoader, TipAtFlangeExcludesPad) {
  // Below the tip is not the model's: tip panda_link8 is the bare arm (the test vectors').
  urdf::ChainSpec spec = test::pandaSpec();
  spec.tip_link = "panda_link8";
  const model::ArmModel m = urdf::loadArm(spec);
  EXPECT_EQ(m.num_frames, 2);
  EXPECT_NEAR(m.body[6].mass, 0.735522, 1e-15);
  EXPECT_EQ(m.frameIndex("panda_pad_contact"), -1);
}

// A Panda with a tool changer on its flange: a massless camera fixed to link 4, a heavy bracket
// on link 5, and a two-finger gripper (prismatic, the second mimics the first) below the pad.
std::string pandaTree() {
  std::string xml = test::pandaXml();
  const std::string branches =
      "<joint name=\"cam_joint\" type=\"fixed\"><origin xyz=\"0.1 0 0\" rpy=\"0 0 0.5\"/>"
      "<parent link=\"panda_link4\"/><child link=\"camera\"/></joint><link name=\"camera\"/>"
      "<joint name=\"bracket_joint\" type=\"fixed\"><origin xyz=\"0 0.05 0\"/>"
      "<parent link=\"panda_link5\"/><child link=\"bracket\"/></joint>"
      "<link name=\"bracket\"><inertial><origin xyz=\"0.01 0 0\"/><mass value=\"0.5\"/>"
      "<inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/>"
      "</inertial></link>"
      "<joint name=\"finger1\" type=\"prismatic\"><origin xyz=\"0 0 0.02\"/><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"0\" upper=\"0.04\" effort=\"20\" velocity=\"0.2\"/>"
      "<parent link=\"panda_pad\"/><child link=\"finger_a\"/></joint>"
      "<link name=\"finger_a\"><inertial><mass value=\"0.1\"/>"
      "<inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/>"
      "</inertial></link>"
      "<joint name=\"finger2\" type=\"prismatic\"><origin xyz=\"0 0 0.02\"/><axis xyz=\"0 -1 0\"/>"
      "<limit lower=\"0\" upper=\"0.04\" effort=\"20\" velocity=\"0.2\"/>"
      "<mimic joint=\"finger1\"/><parent link=\"panda_pad\"/><child link=\"finger_b\"/></joint>"
      "<link name=\"finger_b\"><inertial><mass value=\"0.1\"/>"
      "<inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/>"
      "</inertial></link></robot>";
  return edit(xml, "</robot>", branches);
}

TEST(UrdfLoader, TreeBranchesAreLumpedAndKeptAsFrames) {
  urdf::ChainSpec spec;
  spec.tip_link = "panda_pad_contact";
  spec.lumped_joints = {{"finger1", 0.03}};
  urdf::LoadNotes notes;
  const model::ArmModel m = urdf::loadArmFromString(pandaTree(), "tree.urdf", spec, &notes);
  const model::ArmModel plain = urdf::loadArm(test::pandaSpec());
  // The camera: a frame on body 4 (index 3), no mass.
  const int cam = m.frameIndex("camera");
  ASSERT_GE(cam, 0);
  EXPECT_EQ(m.frames[cam].parent_joint, 3);
  EXPECT_NEAR(m.frames[cam].X_joint_frame.p.x(), 0.1, 1e-15);
  EXPECT_NEAR(m.body[3].mass, plain.body[3].mass, 1e-15);
  // The bracket: its 0.5 kg in body 5, CoM where it is.
  EXPECT_NEAR(m.body[4].mass, plain.body[4].mass + 0.5, 1e-12);
  const Vector3 c = (plain.body[4].mass * plain.body[4].com + 0.5 * Vector3(0.01, 0.05, 0)) /
                    (plain.body[4].mass + 0.5);
  EXPECT_TRUE(m.body[4].com.isApprox(c, 1e-12));
  // The fingers: held 3 cm open (the second by its mimic), both lumped into body 7.
  EXPECT_NEAR(m.body[6].mass, plain.body[6].mass + 0.2, 1e-12);
  const auto finger = [&](const char* name) {
    return m.frames[m.frameIndex(name)].X_joint_frame.p -
           m.frames[m.frameIndex("panda_pad")].X_joint_frame.p;
  };
  EXPECT_TRUE(
      finger("finger_a")
          .isApprox(m.frames[m.frameIndex("panda_pad")].X_joint_frame.R * Vector3(0, 0.03, 0.02),
                    1e-12));
  EXPECT_TRUE(
      finger("finger_b")
          .isApprox(m.frames[m.frameIndex("panda_pad")].X_joint_frame.R * Vector3(0, -0.03, 0.02),
                    1e-12));
  ASSERT_EQ(notes.warnings.size(), 2u);
  EXPECT_EQ(notes.warnings[0],
            "tree.urdf: joint 'finger1' (prismatic, below link 'panda_pad') is held at 0.03 m: its "
            "links are lumped into the body of 'panda_joint7'");
  EXPECT_EQ(notes.warnings[1],
            "tree.urdf: joint 'finger2' (prismatic, below link 'panda_pad') is held at 0.03 m "
            "(mimics 'finger1'): its links are lumped into the body of 'panda_joint7'");
}

TEST(UrdfLoader, InconsistentInertiaIsAcceptedWithAWarning) {
  // franka_description's FER link 4 has this defect: the model takes it as given and says so.
  const std::string xml =
      edit(test::pandaXml(),
           "ixx=\"0.001964\" ixy=\"0.000109\" ixz=\"-0.001158\" iyy=\"0.004354\" "
           "iyz=\"0.000341\" izz=\"0.005433\"",
           "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.01\"");
  urdf::LoadNotes notes;
  const model::ArmModel m = urdf::loadArmFromString(xml, "fer.urdf", urdf::ChainSpec{}, &notes);
  EXPECT_NEAR(m.body[5].I_com(2, 2), 0.01, 1e-15);
  ASSERT_EQ(notes.warnings.size(), 1u);
  EXPECT_EQ(notes.warnings[0].rfind("fer.urdf: link 'panda_link6' <inertial>: inertia violates the "
                                    "triangle inequality (principal moments 0.001 + 0.001 < 0.01)",
                                    0),
            0u)
      << notes.warnings[0];
}

TEST(UrdfLoader, NearestConsistentInertiaKeepsTheAxesAndMeetsTheInequality) {
  Matrix3 I;
  I << 0.001, 0, 0, 0, 0.001, 0, 0, 0, 0.01;
  const Matrix3 R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const Matrix3 J = model::nearestConsistentInertia(R * I * R.transpose());
  const Matrix3 local = R.transpose() * J * R;
  // d = 0.01 - 0.002 = 0.008: the small moments up by d/3, the large one down by d/3.
  EXPECT_NEAR(local(0, 0), 0.001 + 0.008 / 3, 1e-15);
  EXPECT_NEAR(local(1, 1), 0.001 + 0.008 / 3, 1e-15);
  EXPECT_NEAR(local(2, 2), 0.01 - 0.008 / 3, 1e-15);
  EXPECT_NEAR(local(0, 1), 0.0, 1e-15);
  EXPECT_TRUE(model::satisfiesTriangleInequality(model::principalMoments(J)));
  const Matrix3 ok = Vector3(0.002, 0.003, 0.004).asDiagonal();
  EXPECT_EQ(model::nearestConsistentInertia(ok), ok);
}

struct BrokenCase {
  const char* name;
  std::string xml;
  std::string tip;
  std::string base;
  std::string expected;  // substring the error must contain (the element and what is wrong)
};

std::vector<BrokenCase> brokenCases() {
  const std::string good = test::pandaXml();
  const std::string limit2 =
      "<limit lower=\"-1.7628\" upper=\"1.7628\" effort=\"87.0\" velocity=\"2.175\"/>";
  std::vector<BrokenCase> c;
  c.push_back({"empty", "", "", "", "URDF parse error"});
  c.push_back({"truncated_xml", good.substr(0, good.size() / 2), "", "", "URDF parse error"});
  c.push_back({"not_urdf", "<?xml version=\"1.0\"?><foo/>", "", "", "URDF parse error"});
  c.push_back({"continuous_joint",
               edit(good, "<joint name=\"panda_joint3\" type=\"revolute\">",
                    "<joint name=\"panda_joint3\" type=\"continuous\">"),
               "", "", "joint 'panda_joint3' has type continuous"});
  c.push_back({"prismatic_joint",
               edit(good, "<joint name=\"panda_joint5\" type=\"revolute\">",
                    "<joint name=\"panda_joint5\" type=\"prismatic\">"),
               "", "", "joint 'panda_joint5' has type prismatic"});
  c.push_back({"floating_joint",
               edit(good, "<joint name=\"panda_joint6\" type=\"revolute\">",
                    "<joint name=\"panda_joint6\" type=\"floating\">"),
               "", "", "joint 'panda_joint6' has type floating"});
  c.push_back({"six_joints",
               edit(good, "<joint name=\"panda_joint7\" type=\"revolute\">",
                    "<joint name=\"panda_joint7\" type=\"fixed\">"),
               "", "", "has 6 revolute joints; exactly 7"});
  c.push_back({"eight_joints",
               edit(good, "<joint name=\"panda_joint8\" type=\"fixed\">",
                    "<joint name=\"panda_joint8\" type=\"revolute\"><axis xyz=\"0 0 1\"/>"
                    "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
               "", "", "has 8 revolute joints; exactly 7"});
  c.push_back({"missing_tip", good, "panda_hand", "", "tip link 'panda_hand' not found"});
  c.push_back({"missing_base", good, "", "panda_base", "base link 'panda_base' not found"});
  c.push_back({"tip_not_below_base", good, "panda_link2", "panda_link5",
               "tip link 'panda_link2' is not below base link 'panda_link5'"});
  c.push_back({"tip_too_short", good, "panda_link5", "", "has 5 revolute joints"});
  const std::string side =
      "<joint name=\"cam_joint\" type=\"fixed\"><parent link=\"panda_link4\"/>"
      "<child link=\"camera\"/></joint><link name=\"camera\"/></robot>";
  c.push_back({"branch_default_tip", edit(good, "</robot>", side), "", "",
               "link 'panda_link4' branches (children "});
  const std::string finger =
      "<joint name=\"finger\" type=\"prismatic\"><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"0\" upper=\"0.04\" effort=\"20\" velocity=\"0.2\"/>"
      "<parent link=\"panda_link8\"/><child link=\"tip_finger\"/></joint>"
      "<link name=\"tip_finger\"/></robot>";
  c.push_back({"moving_branch_unconfigured", edit(good, "</robot>", finger), "panda_pad_contact",
               "",
               "joint 'finger' (prismatic, below link 'panda_link8') moves a side branch off the "
               "chain: hold it at a position (robot.lumped_joints: {finger: VALUE}"});
  const std::string planar =
      "<joint name=\"slider\" type=\"planar\"><parent link=\"panda_link8\"/>"
      "<child link=\"plate\"/></joint><link name=\"plate\"/></robot>";
  c.push_back({"planar_branch", edit(good, "</robot>", planar), "panda_pad_contact", "",
               "joint 'slider' (below link 'panda_link8') has type planar: the model takes"});
  c.push_back(
      {"mimic_on_chain",
       edit(good, "<joint name=\"panda_joint6\" type=\"revolute\">",
            "<joint name=\"panda_joint6\" type=\"revolute\"><mimic joint=\"panda_joint5\"/>"),
       "", "",
       "joint 'panda_joint6' on the chain mimics 'panda_joint5': the model's joints are "
       "independent"});
  c.push_back({"zero_mass", edit(good, "<mass value=\"3.228604\"/>", "<mass value=\"0\"/>"), "", "",
               "link 'panda_link3' <inertial>: mass must be positive"});
  c.push_back({"negative_mass", edit(good, "<mass value=\"1.225946\"/>", "<mass value=\"-1.2\"/>"),
               "", "", "link 'panda_link5' <inertial>: mass must be positive"});
  c.push_back({"non_pd_inertia", edit(good, "izz=\"0.025995\"", "izz=\"-0.025995\""), "", "",
               "link 'panda_link2' <inertial>: inertia is not positive definite"});
  c.push_back({"pad_zero_mass", edit(good, "<mass value=\"0.30\"/>", "<mass value=\"0.0\"/>"), "",
               "", "link 'panda_pad' <inertial>: mass must be positive"});
  c.push_back({"missing_limit", edit(good, limit2, ""), "", "", "panda_joint2"});
  c.push_back(
      {"inverted_limit",
       edit(good, limit2,
            "<limit lower=\"1.7628\" upper=\"-1.7628\" effort=\"87.0\" velocity=\"2.175\"/>"),
       "", "", "joint 'panda_joint2': <limit> needs lower < upper"});
  c.push_back({"zero_effort",
               edit(good, limit2,
                    "<limit lower=\"-1.7628\" upper=\"1.7628\" effort=\"0\" velocity=\"2.175\"/>"),
               "", "", "joint 'panda_joint2': <limit effort> must be positive"});
  const std::string j4 = "<axis xyz=\"0 0 1\"/>\n    <limit lower=\"-3.0718\" upper=\"-0.0698\"";
  c.push_back(
      {"zero_axis",
       edit(good, j4, "<axis xyz=\"0 0 0\"/>\n    <limit lower=\"-3.0718\" upper=\"-0.0698\""), "",
       "", "joint 'panda_joint4'"});
  c.push_back(
      {"non_unit_axis",
       edit(good, j4, "<axis xyz=\"0 0 2\"/>\n    <limit lower=\"-3.0718\" upper=\"-0.0698\""), "",
       "", "joint 'panda_joint4': <axis> must be a unit vector"});
  // Closed loops are refused before urdfdom builds them (it leaked their shared_ptr cycles: found
  // by fuzz_urdf, tests/fuzz/corpus/urdf/self_loop.urdf).
  c.push_back({"joint_to_itself",
               "<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\">"
               "<parent link=\"a\"/><child link=\"a\"/></joint></robot>",
               "", "", "joint 'j' closes a loop through link 'a'"});
  c.push_back({"two_link_loop",
               "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>"
               "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
               "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>"
               "</robot>",
               "", "", "closes a loop through link"});
  c.push_back({"second_parent",
               edit(good, "</robot>",
                    "<joint name=\"shortcut\" type=\"fixed\"><parent link=\"panda_link5\"/>"
                    "<child link=\"panda_link2\"/></joint></robot>"),
               "", "",
               "link 'panda_link2' is the child of joints 'panda_joint2' and 'shortcut': a closed "
               "loop (URDF describes a tree; remove one of the joints)"});
  // TinyXML read past the end of a UTF-8 sequence cut short (found by fuzz_urdf:
  // tests/fuzz/corpus/urdf/regression_truncated_utf8.urdf).
  c.push_back({"truncated_utf8", good + "<!-- \xee", "", "",
               "not valid UTF-8 text (byte " + std::to_string(good.size() + 5) + ")"});
  c.push_back({"nul_byte", std::string("<robot name=\"r\">\0</robot>", 25), "", "",
               "not valid UTF-8 text (byte 16)"});
  c.push_back({"nan_origin", edit(good, "<origin xyz=\"0.0825 0 0\"", "<origin xyz=\"nan 0 0\""),
               "", "", "Malformed parent origin element for joint [panda_joint4]"});
  return c;
}

TEST(UrdfLoader, BrokenFilesAreRejectedWithNamedElement) {
  const auto cases = brokenCases();
  ASSERT_GE(cases.size(), 12u);
  for (const auto& bc : cases) {
    SCOPED_TRACE(bc.name);
    urdf::ChainSpec spec;
    spec.tip_link = bc.tip;
    spec.base_link = bc.base;
    const std::string source = std::string("broken_") + bc.name + ".urdf";
    const std::string error = errorOf([&] { (void)urdf::loadArmFromString(bc.xml, source, spec); });
    EXPECT_EQ(error.rfind(source + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(bc.expected), std::string::npos) << error;
  }
}

TEST(UrdfLoader, LumpedJointsMustBeSideBranchJointsInTheirLimits) {
  struct Case {
    urdf::LumpedJoint held;
    std::string expected;
  };
  const Case cases[] = {
      {{"nope", 0.0}, "robot.lumped_joints names joint 'nope', which is not in the URDF"},
      {{"panda_joint3", 0.0},
       "joint 'panda_joint3' is on the chain and cannot be lumped (robot.lumped_joints names "
       "joints "
       "of side branches only)"},
      {{"finger1", 0.05}, "joint 'finger1' is held at 0.05, outside its limits [0, 0.04]"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.held.name);
    urdf::ChainSpec spec;
    spec.tip_link = "panda_pad_contact";
    spec.lumped_joints = {c.held};
    const std::string error =
        errorOf([&] { (void)urdf::loadArmFromString(pandaTree(), "tree.urdf", spec); });
    EXPECT_EQ(error.rfind("tree.urdf: ", 0), 0u) << error;
    EXPECT_NE(error.find(c.expected), std::string::npos) << error;
  }
}

TEST(UrdfLoader, MissingFileIsAnError) {
  urdf::ChainSpec spec;
  spec.urdf_path = "/nonexistent/arm.urdf";
  EXPECT_EQ(errorOf([&] { (void)urdf::loadArm(spec); }), "/nonexistent/arm.urdf: cannot open file");
}

TEST(UrdfLoader, ShippedBrokenFilesAreRejected) {
  // Small hand-written files in tests/data/urdf, one per defect, loaded from disk.
  const char* files[] = {"continuous_joint.urdf", "two_joints.urdf", "bad_inertia.urdf"};
  for (const char* f : files) {
    SCOPED_TRACE(f);
    urdf::ChainSpec spec;
    spec.urdf_path = test::dataPath(std::string("urdf/") + f);
    const std::string error = errorOf([&] { (void)urdf::loadArm(spec); });
    EXPECT_NE(error.find(spec.urdf_path), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace bimanual

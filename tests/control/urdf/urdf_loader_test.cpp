// URDF loader: the good Panda loads with the documented frames and merged inertias; every broken
// variant (generated here from the good file by string edits) is rejected with an error naming the
// file and the element, and never yields a partial model.
#include "bimanual/control/urdf/urdf_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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
  urdf::ChainSpec spec = test::pandaSpec();
  spec.tip_link = "panda_link8";
  const model::ArmModel m = urdf::loadArm(spec);
  EXPECT_EQ(m.num_frames, 2);
  EXPECT_NEAR(m.body[6].mass, 0.735522, 1e-15);
  EXPECT_EQ(m.frameIndex("panda_pad_contact"), -1);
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
  c.push_back(
      {"branch_default_tip", edit(good, "</robot>", side), "", "", "link 'panda_link4' branches"});
  c.push_back({"branch_explicit_tip", edit(good, "</robot>", side), "panda_link8", "",
               "link 'panda_link4' branches"});
  c.push_back({"zero_mass", edit(good, "<mass value=\"3.228604\"/>", "<mass value=\"0\"/>"), "", "",
               "link 'panda_link3' <inertial>: mass must be positive"});
  c.push_back({"negative_mass", edit(good, "<mass value=\"1.225946\"/>", "<mass value=\"-1.2\"/>"),
               "", "", "link 'panda_link5' <inertial>: mass must be positive"});
  c.push_back({"non_pd_inertia", edit(good, "izz=\"0.025995\"", "izz=\"-0.025995\""), "", "",
               "link 'panda_link2' <inertial>: inertia is not positive definite"});
  c.push_back({"triangle_inequality",
               edit(good,
                    "ixx=\"0.001964\" ixy=\"0.000109\" ixz=\"-0.001158\" iyy=\"0.004354\" "
                    "iyz=\"0.000341\" izz=\"0.005433\"",
                    "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.01\""),
               "", "", "link 'panda_link6' <inertial>: inertia violates the triangle inequality"});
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

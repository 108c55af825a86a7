// Test-only generator of random 7-DoF URDFs (random joint origins, axes and physically consistent
// inertias, with fixed joints before, inside and after the actuated chain), serial or trees, to
// show that nothing in the model is Panda-specific.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>

namespace bimanual::test {

class RandomUrdf {
 public:
  explicit RandomUrdf(unsigned seed) : rng_(seed) {}

  // base "base", tip "tool"; links: mount (fixed), l1..l7 with a fixed massive "mid" link after l3,
  // then fixed "flange" (massless) and "tool" (massive) after l7.
  std::string make() {
    std::ostringstream os;
    os << "<?xml version=\"1.0\"?>\n<robot name=\"random_arm\">\n";
    os << link("base", true);
    os << fixedJoint("mount_joint", "base", "mount") << link("mount", true);
    std::string parent = "mount";
    for (int i = 1; i <= 7; ++i) {
      const std::string child = "l" + std::to_string(i);
      os << revoluteJoint("j" + std::to_string(i), parent, child) << link(child, true);
      parent = child;
      if (i == 3) {
        os << fixedJoint("mid_joint", parent, "mid") << link("mid", true);
        parent = "mid";
      }
    }
    os << fixedJoint("flange_joint", parent, "flange") << link("flange", false);
    os << fixedJoint("tool_joint", "flange", "tool") << link("tool", true);
    os << "</robot>\n";
    return os.str();
  }

  // make()'s arm with side branches (the tip is still "tool"): a massive fixed bracket with a
  // massive grandchild on l2, a massless camera frame on l5, a gripper on the flange (finger_a
  // prismatic; finger_b mimics it with multiplier -1 and offset 0.01; a revolute wrist_cam with a
  // child), and a revolute head on the base's side (not part of the model). Hold finger_a and
  // wrist_cam (kTreeHeld) to load it.
  std::string makeTree() {
    std::string xml = make();
    std::ostringstream os;
    os << fixedJoint("bracket_joint", "l2", "bracket") << link("bracket", true);
    os << fixedJoint("weight_joint", "bracket", "weight") << link("weight", true);
    os << fixedJoint("camera_joint", "l5", "camera") << link("camera", false);
    os << movingJoint("finger_a", "prismatic", "flange", "finger_a_link", "")
       << link("finger_a_link", true);
    os << movingJoint("finger_b", "prismatic", "flange", "finger_b_link",
                      "<mimic joint=\"finger_a\" multiplier=\"-1\" offset=\"0.01\"/>")
       << link("finger_b_link", true);
    os << fixedJoint("pad_b_joint", "finger_b_link", "pad_b") << link("pad_b", true);
    os << movingJoint("wrist_cam", "revolute", "flange", "wrist_cam_link", "")
       << link("wrist_cam_link", true);
    os << movingJoint("head_pan", "revolute", "mount", "head", "") << link("head", true);
    return xml.replace(xml.rfind("</robot>"), 8, os.str() + "</robot>");
  }

 private:
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  static std::string num(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
  }

  std::string origin() {
    return "<origin xyz=\"" + num(uniform(-0.3, 0.3)) + " " + num(uniform(-0.3, 0.3)) + " " +
           num(uniform(-0.3, 0.3)) + "\" rpy=\"" + num(uniform(-3.1, 3.1)) + " " +
           num(uniform(-1.5, 1.5)) + " " + num(uniform(-3.1, 3.1)) + "\"/>";
  }

  std::string link(const std::string& name, bool massive) {
    if (!massive) return "<link name=\"" + name + "\"/>\n";
    const double m = uniform(0.3, 4.0);
    const double a = uniform(0.02, 0.3), b = uniform(0.02, 0.3), c = uniform(0.02, 0.3);
    const Eigen::Vector3d d(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12,
                            m * (a * a + b * b) / 12);
    const Eigen::Vector4d qv(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const Eigen::Matrix3d Q = Eigen::Quaterniond(qv.normalized()).toRotationMatrix();
    const Eigen::Matrix3d I = Q * d.asDiagonal() * Q.transpose();
    return "<link name=\"" + name + "\"><inertial>" + origin() + "<mass value=\"" + num(m) +
           "\"/><inertia ixx=\"" + num(I(0, 0)) + "\" ixy=\"" + num(I(0, 1)) + "\" ixz=\"" +
           num(I(0, 2)) + "\" iyy=\"" + num(I(1, 1)) + "\" iyz=\"" + num(I(1, 2)) + "\" izz=\"" +
           num(I(2, 2)) + "\"/></inertial></link>\n";
  }

  std::string fixedJoint(const std::string& name, const std::string& parent,
                         const std::string& child) {
    return "<joint name=\"" + name + "\" type=\"fixed\">" + origin() + "<parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/></joint>\n";
  }

  std::string movingJoint(const std::string& name, const char* type, const std::string& parent,
                          const std::string& child, const std::string& extra) {
    Eigen::Vector3d axis(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    axis.normalize();
    return "<joint name=\"" + name + "\" type=\"" + type + "\">" + origin() + "<parent link=\"" +
           parent + "\"/><child link=\"" + child + "\"/><axis xyz=\"" + num(axis.x()) + " " +
           num(axis.y()) + " " + num(axis.z()) +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"50\" velocity=\"2\"/>" + extra +
           "</joint>\n";
  }

  std::string revoluteJoint(const std::string& name, const std::string& parent,
                            const std::string& child) {
    Eigen::Vector3d axis(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    axis.normalize();
    return "<joint name=\"" + name + "\" type=\"revolute\">" + origin() + "<parent link=\"" +
           parent + "\"/><child link=\"" + child + "\"/><axis xyz=\"" + num(axis.x()) + " " +
           num(axis.y()) + " " + num(axis.z()) + "\"/><limit lower=\"" + num(uniform(-3, -0.5)) +
           "\" upper=\"" + num(uniform(0.5, 3)) + "\" effort=\"50\" velocity=\"2\"/></joint>\n";
  }

  std::mt19937 rng_;
};

}  // namespace bimanual::test

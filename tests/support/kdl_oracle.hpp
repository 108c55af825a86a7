// Test-only oracle: an orocos KDL chain built straight from urdfdom (no kdl_parser, none of our
// loader code), so that our model and KDL share nothing but the URDF text.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/control/math/spatial.hpp"

namespace bimanual::test {

inline KDL::Frame toKdl(const ::urdf::Pose& pose) {
  const auto& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

inline KDL::Frame toKdl(const SE3& X) {
  return KDL::Frame(KDL::Rotation(X.R(0, 0), X.R(0, 1), X.R(0, 2), X.R(1, 0), X.R(1, 1), X.R(1, 2),
                                  X.R(2, 0), X.R(2, 1), X.R(2, 2)),
                    KDL::Vector(X.p.x(), X.p.y(), X.p.z()));
}

inline SE3 fromKdl(const KDL::Frame& F) {
  SE3 X;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.R(r, c) = F.M(r, c);
    X.p(r) = F.p(r);
  }
  return X;
}

// A KDL chain world -> base -> ... -> tip. Segment 0 is a fixed "world" segment placing the base
// at X_W_base, so KDL's chain root is our world frame. segment_of[link name] gives the
// 1-based segment count to pass to JntToCart/JntToJac for that link's frame.
struct KdlArm {
  KDL::Chain chain;
  std::vector<std::string> link_names;  // link of segment k+1 (k = index)
  int segmentCount(const std::string& link) const {
    for (std::size_t i = 0; i < link_names.size(); ++i) {
      if (link_names[i] == link) return static_cast<int>(i) + 2;  // world segment + links
    }
    throw std::runtime_error("no KDL segment for link " + link);
  }
  // Segment count up to and including the segment moved by joint `joint_name`.
  int segmentCountOfJoint(const std::string& joint_name) const {
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
      if (chain.getSegment(i).getJoint().getName() == joint_name) return static_cast<int>(i) + 1;
    }
    throw std::runtime_error("no KDL segment for joint " + joint_name);
  }
};

inline KdlArm kdlArmFromUrdf(const std::string& xml, const std::string& base_link,
                             const std::string& tip_link, const SE3& X_W_base) {
  const auto model = ::urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("urdfdom failed to parse");
  std::vector<::urdf::LinkConstSharedPtr> path;
  for (auto l = model->getLink(tip_link); l; l = l->getParent()) {
    path.push_back(l);
    if (l->name == base_link) break;
  }
  std::reverse(path.begin(), path.end());  // base first
  if (path.empty() || path.front()->name != base_link) throw std::runtime_error("bad chain");
  KdlArm arm;
  arm.chain.addSegment(KDL::Segment("world", KDL::Joint(KDL::Joint::Fixed), toKdl(X_W_base)));
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto& link = path[i];
    const auto& joint = link->parent_joint;
    const KDL::Frame F_origin = toKdl(joint->parent_to_joint_origin_transform);
    KDL::Joint kj(joint->name, KDL::Joint::Fixed);
    if (joint->type == ::urdf::Joint::REVOLUTE || joint->type == ::urdf::Joint::CONTINUOUS) {
      const KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
      kj = KDL::Joint(joint->name, F_origin.p, F_origin.M * axis, KDL::Joint::RotAxis);
    }
    KDL::RigidBodyInertia I = KDL::RigidBodyInertia::Zero();
    if (link->inertial) {
      const auto& in = *link->inertial;
      // Inertia about the CoM in the inertial frame, moved into the link frame by KDL itself.
      const KDL::RigidBodyInertia I_com(
          in.mass, KDL::Vector::Zero(),
          KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz));
      I = toKdl(in.origin) * I_com;
    }
    arm.chain.addSegment(KDL::Segment(link->name, kj, F_origin, I));
    arm.link_names.push_back(link->name);
  }
  return arm;
}

}  // namespace bimanual::test

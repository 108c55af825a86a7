// Test-only oracle (KDL 1.5: GetTreeElement* are its macros): an orocos KDL tree built straight
// from urdfdom (no kdl_parser, none of our loader code), so that our model and KDL share nothing
// but the URDF text.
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
#include <kdl/tree.hpp>
#include <map>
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

// A KDL chain world -> base -> ... -> tip, cut from a KDL::Tree of the whole URDF by KDL's own
// Tree::getChain. Segment 0 is a fixed "world" segment placing the base at X_W_base, so KDL's chain
// root is our world frame. Every side branch off the chain (not below the tip) is lumped into the
// chain segment it hangs from with KDL's RigidBodyInertia algebra, its moving joints held at
// `held` (a <mimic> joint follows its master): the same physics as our loader, computed by KDL.
struct KdlArm {
  KDL::Chain chain;
  std::vector<std::string> link_names;  // link of segment k+1 (k = index)
  // A side-branch link: the chain link it hangs from and its pose there.
  struct BranchFrame {
    std::string chain_link;
    KDL::Frame F_link_frame;
  };
  std::map<std::string, BranchFrame> branch_frames;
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
  // The segment count to solve for, and the offset from that segment's tip, of any model frame.
  std::pair<int, KDL::Frame> frameOf(const std::string& link) const {
    const auto b = branch_frames.find(link);
    if (b == branch_frames.end()) return {segmentCount(link), KDL::Frame::Identity()};
    return {segmentCount(b->second.chain_link), b->second.F_link_frame};
  }
};

inline KDL::Joint kdlJoint(const ::urdf::Joint& joint) {
  const KDL::Frame F_origin = toKdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case ::urdf::Joint::REVOLUTE:
    case ::urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, F_origin.p, F_origin.M * axis, KDL::Joint::RotAxis);
    case ::urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, F_origin.p, F_origin.M * axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(joint.name, KDL::Joint::Fixed);
  }
}

inline KDL::RigidBodyInertia kdlInertia(const ::urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const auto& in = *link.inertial;
  // Inertia about the CoM in the inertial frame, moved into the link frame by KDL itself.
  const KDL::RigidBodyInertia I_com(
      in.mass, KDL::Vector::Zero(),
      KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz));
  return toKdl(in.origin) * I_com;
}

inline void addSubtree(KDL::Tree& tree, const ::urdf::Link& link) {
  for (const auto& child : link.child_links) {
    const KDL::Segment seg(child->name, kdlJoint(*child->parent_joint),
                           toKdl(child->parent_joint->parent_to_joint_origin_transform),
                           kdlInertia(*child));
    if (!tree.addSegment(seg, link.name)) throw std::runtime_error("KDL refused " + child->name);
    addSubtree(tree, *child);
  }
}

// The position a side-branch joint is held at (its master's through <mimic>).
inline double heldPosition(const ::urdf::Joint& joint, const std::map<std::string, double>& held) {
  const std::string master = joint.mimic ? joint.mimic->joint_name : joint.name;
  const auto it = held.find(master);
  if (it == held.end()) throw std::runtime_error("oracle: no held position for " + master);
  return joint.mimic ? joint.mimic->multiplier * it->second + joint.mimic->offset : it->second;
}

// The inertia of the subtree at `e`, whose parent link sits at F_ref_parent in the frame of
// `chain_link`, there; every link of it recorded as a frame.
inline KDL::RigidBodyInertia lumpSubtree(const ::urdf::ModelInterface& urdf,
                                         KDL::SegmentMap::const_iterator e,
                                         const KDL::Frame& F_ref_parent,
                                         const std::string& chain_link,
                                         const std::map<std::string, double>& held, KdlArm& arm) {
  const KDL::Segment& seg = GetTreeElementSegment(e->second);
  const double q = seg.getJoint().getType() == KDL::Joint::Fixed
                       ? 0.0
                       : heldPosition(*urdf.getJoint(seg.getJoint().getName()), held);
  const KDL::Frame F_ref_e = F_ref_parent * seg.pose(q);
  arm.branch_frames[seg.getName()] = {chain_link, F_ref_e};
  KDL::RigidBodyInertia I = F_ref_e * seg.getInertia();
  for (const auto& c : GetTreeElementChildren(e->second)) {
    I = I + lumpSubtree(urdf, c, F_ref_e, chain_link, held, arm);
  }
  return I;
}

inline KdlArm kdlArmFromUrdf(const std::string& xml, const std::string& base_link,
                             const std::string& tip_link, const SE3& X_W_base,
                             const std::map<std::string, double>& held = {}) {
  const auto model = ::urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("urdfdom failed to parse");
  KDL::Tree tree(model->getRoot()->name);
  addSubtree(tree, *model->getRoot());
  KDL::Chain cut;
  if (!tree.getChain(base_link, tip_link, cut)) throw std::runtime_error("bad chain");
  KdlArm arm;
  arm.chain.addSegment(KDL::Segment("world", KDL::Joint(KDL::Joint::Fixed), toKdl(X_W_base)));
  bool moves = false;  // a link after the first joint: the base's side does not move
  for (unsigned i = 0; i < cut.getNrOfSegments(); ++i) {
    const KDL::Segment& seg = cut.getSegment(i);
    const std::string& name = seg.getName();
    KDL::RigidBodyInertia I = seg.getInertia();
    const std::string next = i + 1 < cut.getNrOfSegments() ? cut.getSegment(i + 1).getName() : "";
    const auto element = tree.getSegment(name);
    moves = moves || seg.getJoint().getType() != KDL::Joint::Fixed;
    if (moves && !next.empty()) {  // not the base's side, not below the tip
      for (const auto& c : GetTreeElementChildren(element->second)) {
        if (GetTreeElementSegment(c->second).getName() != next) {
          I = I + lumpSubtree(*model, c, KDL::Frame::Identity(), name, held, arm);
        }
      }
    }
    arm.chain.addSegment(KDL::Segment(name, seg.getJoint(), seg.getFrameToTip(), I));
    arm.link_names.push_back(name);
  }
  return arm;
}

}  // namespace bimanual::test

// Init-time loading of a serial revolute chain from URDF (urdfdom) into a fixed-size ChainModel.
// Never used in the real-time loop. Every failure throws std::runtime_error whose message names
// the file and the offending element ("arm.urdf: joint 'j3': <limit> needs lower < upper ...");
// no partial model is ever returned.
#pragma once

#include <string>
#include <vector>

#include "bimanual/control/model/bimanual_system.hpp"
#include "bimanual/control/model/model.hpp"

namespace bimanual::urdf {

// A moving joint of a side branch (a gripper's finger), held at `position` (rad, or m for a
// prismatic joint) so that its links can be lumped into the arm's body. A joint that mimics it
// follows (multiplier * position + offset).
struct LumpedJoint {
  std::string name;
  double position = 0.0;
};

struct ChainSpec {
  std::string urdf_path;
  std::string base_link;  // empty: the URDF root link
  std::string tip_link;   // empty: the deepest link of the chain, if it does not branch
  SE3 X_W_base;           // where this arm's base sits in the world
  Vector3 gravity_W{0.0, 0.0, -9.81};
  std::vector<LumpedJoint> lumped_joints;  // side-branch joints held for lumping
};

// What a load accepted but a user should know, each line starting with the source: a link's
// inertia that violates the triangle inequality, a side-branch joint held and lumped.
struct LoadNotes {
  std::vector<std::string> warnings;
  // Geometry the model ignores: <collision> elements on the model's links, and how many are meshes.
  int collisions = 0;
  int collision_meshes = 0;
};

// Loads the chain base_link -> tip_link of a URDF tree (docs/robots.md). Its 7 revolute joints
// are the model's; fixed joints are collapsed (a child's inertia merged into the moving body).
// Every side branch of a moving body is lumped into that body: fixed joints as they are, moving
// ones held at spec.lumped_joints (refused without). Every link fixed to a body, and every link
// of the last body (panda_link7, panda_link8, pads, a TCP, lumped fingers), becomes an operational
// Frame (ChainModel::frames) with its name. Links below the tip are not part of the model (tip
// panda_link8: the bare arm), nor are those on the base's side of the first joint (they do not
// move). Warnings go to `notes` when given.
model::ArmModel loadArm(const ChainSpec& spec, LoadNotes* notes = nullptr);

// Same, from a URDF XML string (`source_name` is used in messages).
model::ArmModel loadArmFromString(const std::string& xml, const std::string& source_name,
                                  const ChainSpec& spec, LoadNotes* notes = nullptr);

// Loads both arms and places them at the layout's bases (each spec's X_W_base is replaced by the
// layout's); the message starts with the side that failed ("left arm: ...").
model::BimanualSystem loadBimanual(const ChainSpec& left, const ChainSpec& right,
                                   const model::BimanualLayout& layout, LoadNotes* notes = nullptr);

}  // namespace bimanual::urdf

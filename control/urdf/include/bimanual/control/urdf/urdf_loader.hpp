// Init-time loading of a serial revolute chain from URDF (urdfdom) into a fixed-size ChainModel.
// Never used in the real-time loop. Every failure throws std::runtime_error whose message names
// the file and the offending element ("arm.urdf: joint 'j3': <limit> needs lower < upper ...");
// no partial model is ever returned.
#pragma once

#include <string>

#include "bimanual/control/model/bimanual_system.hpp"
#include "bimanual/control/model/model.hpp"

namespace bimanual::urdf {

struct ChainSpec {
  std::string urdf_path;
  std::string base_link;  // empty: the URDF root link
  std::string tip_link;   // empty: the deepest link of the (unbranched) chain
  SE3 X_W_base;           // where this arm's base sits in the world
  Vector3 gravity_W{0.0, 0.0, -9.81};
};

// Loads the chain base_link -> tip_link. Links beyond tip_link are not part of the model.
// Fixed joints are collapsed: their child's inertia is merged into the moving body, and every link
// on the chain after the last actuated joint (e.g. panda_link8, pad frames) becomes an operational
// Frame (ChainModel::frames) with its name.
model::ArmModel loadArm(const ChainSpec& spec);

// Same, from a URDF XML string (`source_name` is used in messages).
model::ArmModel loadArmFromString(const std::string& xml, const std::string& source_name,
                                  const ChainSpec& spec);

// Loads both arms and places them at the layout's bases (each spec's X_W_base is replaced by the
// layout's); the message starts with the side that failed ("left arm: ...").
model::BimanualSystem loadBimanual(const ChainSpec& left, const ChainSpec& right,
                                   const model::BimanualLayout& layout);

}  // namespace bimanual::urdf

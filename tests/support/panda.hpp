// The shipped Panda (robots/panda/panda.urdf) as the tests load it: its URDF text, the loader's
// chain description and the model. Tests including it link bimanual_control_urdf.
#pragma once

#include <string>

#include "bimanual/control/urdf/urdf_loader.hpp"
#include "test_paths.hpp"

namespace bimanual::test {

// The Panda chain with its base at X_W_base: the loader's defaults otherwise (root link to the
// deepest one, panda_pad_contact; gravity -9.81 m/s^2 along W z). Tests change tip or gravity on
// the copy.
inline urdf::ChainSpec pandaSpec(const SE3& X_W_base = SE3::Identity()) {
  urdf::ChainSpec spec;
  spec.urdf_path = pandaUrdf();
  spec.X_W_base = X_W_base;
  return spec;
}

// The Panda's model for `spec`; the loader's std::runtime_error fails the calling test.
inline model::ArmModel loadPanda(const urdf::ChainSpec& spec) { return urdf::loadArm(spec); }
inline model::ArmModel loadPanda(const SE3& X_W_base = SE3::Identity()) {
  return loadPanda(pandaSpec(X_W_base));
}

// The URDF text, for tests that edit it or hand it to an oracle.
inline std::string pandaXml() { return readText(pandaUrdf()); }

}  // namespace bimanual::test

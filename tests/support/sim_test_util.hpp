// Shared set-up of the simulation tests and bench_sim: the default world with the shipped Panda,
// the iterative stepper variant, an operator script, and creating a world (failing the calling
// test on an error).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "bimanual/sim_hal/world/world.hpp"
#include "test_paths.hpp"

namespace bimanual::sim::test {

// A remote operator script (docs/sim_scripts.md) with poses, a twist, a hold, a button and a mode.
inline constexpr const char* kRemoteScript = R"(# remote operator
0.0  pose   left   0 0 0   0 0 0   0.1
1.0  pose   left   0.02 0 0   0 0 0.5   0.3
1.0  twist  right  0 0.01 0   0 0 0
2.0  hold   right
0.5  button left user down
0.8  button left user up
1.5  mode   bimanual
)";

inline SimConfig baseConfig() {
  SimConfig c;
  c.urdf_path = bimanual::test::pandaUrdf();
  return c;
}

// dWorldQuickStep with 40 iterations and the contact spring it needs (config.hpp).
inline SimConfig quickStepConfig() {
  SimConfig c = baseConfig();
  c.stepper.method = Stepper::kQuick;
  c.stepper.iterations = 40;
  c.contact.soft_erp = 0.091;
  c.contact.soft_cfm = 9.1e-4;
  return c;
}

inline std::unique_ptr<SimWorld> makeWorld(const SimConfig& c) {
  std::unique_ptr<SimWorld> w;
  EXPECT_NO_THROW(w = SimWorld::create(c));
  return w;
}

}  // namespace bimanual::sim::test

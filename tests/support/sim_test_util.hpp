// Shared set-up of the simulation tests and bench_sim: the default world with the shipped Panda,
// the iterative stepper variant, and creating a world (failing the calling test on an
// error).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "bimanual/sim_hal/world/world.hpp"
#include "test_paths.hpp"

namespace bimanual::sim::test {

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
  std::string error;
  auto w = SimWorld::create(c, error);
  EXPECT_TRUE(w) << error;
  return w;
}

}  // namespace bimanual::sim::test

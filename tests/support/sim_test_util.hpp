// Shared set-up for the simulation tests.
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

inline std::unique_ptr<SimWorld> makeWorld(const SimConfig& c) {
  std::string error;
  auto w = SimWorld::create(c, error);
  EXPECT_TRUE(w) << error;
  return w;
}

}  // namespace bimanual::sim::test

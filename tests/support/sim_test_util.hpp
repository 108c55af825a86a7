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

// The world, or null (and a test failure naming the error) when create() throws.
inline std::unique_ptr<SimWorld> makeWorld(const SimConfig& c) {
  std::unique_ptr<SimWorld> w;
  EXPECT_NO_THROW(w = SimWorld::create(c));
  return w;
}

}  // namespace bimanual::sim::test

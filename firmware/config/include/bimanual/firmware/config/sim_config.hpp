// The reader of config/sim.yaml, the simulated world's parameters (sim::SimConfig; every key
// documented in the file and in docs/sim_scripts.md). Every key is optional over the defaults of
// sim_hal/world/include/bimanual/sim_hal/world/config.hpp, unknown keys are rejected, and every
// error is a ConfigError naming the file, line, column and key. Relative paths are resolved against
// the file's folder. A scenario builds the run's simulation from it (scenario.hpp, Scenario::sim).
#pragma once

#include <string>

#include "bimanual/firmware/config/yaml_reader.hpp"
#include "bimanual/sim_hal/world/config.hpp"

namespace bimanual::firmware {

// The URDF when the file names none (relative to the file's folder, as config/sim.yaml's).
inline constexpr const char* kDefaultSimUrdf = "../robots/panda/panda.urdf";

// The simulation's section of `path`: its `sim:` mapping, or the whole file when it has none.
ConfigNode loadSimSection(const std::string& path);

// Reads a section (loadSimSection's) over the defaults. Throws ConfigError.
sim::SimConfig readSimConfig(const ConfigNode& section);

// readSimConfig(loadSimSection(path)).
sim::SimConfig loadSimConfig(const std::string& path);

}  // namespace bimanual::firmware

// libFuzzer target for one YAML door of the configuration, chosen at compile time with
// -DBIMANUAL_FUZZ_DOOR=1..6: 1 the system configuration (bimanual.yaml), 2 seiko.yaml,
// 3 fic.yaml, 4 operator.yaml, 5 sim.yaml, 6 a scenario. The input replaces that one file in a
// copy of the shipped config/ and robots/ (inside the run's own temporary directory), and the
// loader a user's run goes through reads it with the other files as shipped.
// Properties: the loader never crashes or hangs; it either accepts, and what it accepted passes
// the checks a hand-written configuration must pass (seiko::validate, fic::validate, the
// simulation's delay lines) and builds what a run builds from it (the controller on the shipped
// Panda models, the remote devices), or it throws an error whose message starts with the file it
// names ("/…/seiko.yaml:3:5: seiko.weights.posture: …").
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/pipeline/controller.hpp"
#include "bimanual/control/seiko/seiko_config.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/config/sim_config.hpp"
#include "bimanual/firmware/config/system_config.hpp"
#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"
#include "fuzz_property.hpp"
#include "temp_dir.hpp"

namespace fw = bimanual::firmware;
namespace fz = bimanual::test::fuzz;
namespace pipeline = bimanual::pipeline;
namespace fs = std::filesystem;

namespace {

#if BIMANUAL_FUZZ_DOOR == 1
constexpr const char* kDoor = "config/bimanual.yaml";
#elif BIMANUAL_FUZZ_DOOR == 2
constexpr const char* kDoor = "config/seiko.yaml";
#elif BIMANUAL_FUZZ_DOOR == 3
constexpr const char* kDoor = "config/fic.yaml";
#elif BIMANUAL_FUZZ_DOOR == 4
constexpr const char* kDoor = "config/operator.yaml";
#elif BIMANUAL_FUZZ_DOOR == 5
constexpr const char* kDoor = "config/sim.yaml";
#elif BIMANUAL_FUZZ_DOOR == 6
constexpr const char* kDoor = "config/scenarios/fuzz.yaml";
#else
#error "BIMANUAL_FUZZ_DOOR must be 1..6"
#endif

constexpr const char* kHandFrame = "panda_pad_contact";

// The shipped tree, copied once: config/ (with scenarios/) and robots/; and the shipped arm model.
struct Tree {
  bimanual::test::TempDir dir{"fuzz_config"};
  std::string door = dir.file(kDoor);
  bimanual::model::ArmModel arm;
  Tree() {
    for (const char* part : {"config", "robots"}) {
      fs::copy(fs::path(BIMANUAL_SOURCE_DIR) / part, fs::path(dir.path()) / part,
               fs::copy_options::recursive);
    }
    bimanual::urdf::ChainSpec spec;
    spec.urdf_path = dir.file("robots/panda/panda.urdf");
    spec.base_link = "panda_link0";
    spec.tip_link = kHandFrame;
    arm = bimanual::urdf::loadArm(spec);
  }
  std::string file(const char* name) const { return dir.file(name); }
};

Tree& tree() {
  static Tree t;
  return t;
}

// Builds the controller as a run does (the shipped models: the robot description is another
// door); a throw lands in the error check below without a path, and fails.
void buildController(const pipeline::ControllerConfig& config) {
  const Tree& t = tree();
  const pipeline::BimanualController controller(t.arm, t.arm, config, kHandFrame);
}

void checkSystem(const fw::SystemConfig& c) {
  const bimanual::seiko::Status s = bimanual::seiko::validate(c.seiko);
  fz::require(s.ok(), "an accepted SEIKO configuration passes seiko::validate", s.reason());
  bimanual::fic::validate(c.fic);  // throws: an accepted value that fails validation (below)
  fz::require(std::isfinite(c.loop.period) && c.loop.period > 0.0, "a positive loop period");
  fz::require(c.seiko.dt == c.loop.period, "SEIKO's dt is the loop period");
  pipeline::ControllerConfig config;
  config.seiko = c.seiko;
  config.fic = c.fic;
  config.dtau_max = c.dtau_max;
  config.op = c.op;
  config.period = c.loop.period;
  buildController(config);
  const fw::RemoteHaptic remote(0, c.remote);
}

[[maybe_unused]] void checkSim(const bimanual::sim::SimConfig& c) {
  fz::require(std::isfinite(c.dt) && c.dt > 0.0, "a positive simulation step");
  const std::string delay = bimanual::sim::hapticDelayError(c.haptic, c.dt);
  fz::require(delay.empty(), "accepted haptic delays fit the delay lines", delay);
}

[[maybe_unused]] void checkScenario(const fw::Scenario& s) {
  checkSystem(s.system);
  checkSim(s.sim);
  fz::require(std::isfinite(s.duration) && s.duration > 0.0, "a positive duration");
  fz::require(s.object.mass > 0.0 && s.object.size.minCoeff() > 0.0, "a massive, sized object");
  for (std::size_t i = 1; i < s.commands.size(); ++i) {
    fz::require(s.commands[i - 1].t <= s.commands[i].t, "the commands are sorted by time");
  }
  buildController(fw::controllerConfigFor(s, true));
  buildController(fw::controllerConfigFor(s, false));
}

void load() {
  const Tree& t = tree();
#if BIMANUAL_FUZZ_DOOR <= 4
  checkSystem(fw::loadSystemConfig(t.file("config/bimanual.yaml")));
#elif BIMANUAL_FUZZ_DOOR == 5
  checkSim(fw::loadSimConfig(t.door));
#else
  checkScenario(fw::loadScenario(t.door));
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Tree& t = tree();
  {
    std::ofstream out(t.door, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  fz::expectAcceptOrError(load, [&](const std::exception& e) {
    // The loaders resolve every path they read to an absolute one, so every error starts with
    // one ('/'); an accepted value that a validator refuses lands here too (no path) and fails.
    const std::string message = e.what();
    fz::require(!message.empty() && message[0] == '/' && message.find(": ") != std::string::npos,
                "an error starts with the file it is about, then ': '", message);
  });
  return 0;
}

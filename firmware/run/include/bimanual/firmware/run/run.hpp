// A run: the controller on one backend, built from a scenario, and the one schedule of a cycle
// that bimanual_fw, the closed-loop test and the CAN emulator's plant share:
//   1. the scripted operator station's commands that are due enter the loop's command ring;
//   2. ControlLoop::cycle: read the HALs, commands, the controller pipeline, safety, write,
//      telemetry;
//   3. the backend ends the cycle: CAN sends the cycle's frames; the simulated plant steps
//      (stepPlant: the physical world, outside the allocation count) and the object watch samples;
//   4. the motion watch and the CSV log sample the loop.
// Construction is init-time and throws std::runtime_error naming what failed; cycle() is
// real-time safe (no allocation, lock, exception or I/O; BIMANUAL_TRACE's debug lines excepted).
#pragma once

#include <array>
#include <csignal>
#include <cstdint>
#include <memory>
#include <string>

#include "bimanual/control/model/model.hpp"
#include "bimanual/control/pipeline/controller.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/firmware/report/csv_log.hpp"
#include "bimanual/firmware/report/motion_watch.hpp"
#include "bimanual/firmware/report/summary.hpp"
#include "bimanual/firmware/run/can_backend.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"

namespace bimanual::firmware {

enum class Backend { kSim, kCan };
const char* backendName(Backend backend) noexcept;  // "sim", "can"

struct RunOptions {
  Backend backend = Backend::kSim;
  bool seiko_enabled = true;  // false: the paper's comparison (--no-seiko)
  CanBackendOptions can;      // --backend can
  bool csv = false;           // keep the loop's records for CsvLog::write (every 10th cycle)
  long trace_every = 0;       // BIMANUAL_TRACE: print the simulation's truth every N cycles
  // The operator's haptic devices in place of the backend's (not owned; null: the backend's own).
  // bimanual_fw --haptic dds puts the console's remote devices here (firmware/remote): the
  // scenario's scripted remote operator then drives nothing.
  std::array<hal::HapticInterface*, 2> haptics{};
};

// One step of the simulated world after the cycle's HAL writes, then the object watch (`holding`:
// the object is held, slip counts). The world's step is the physical world, not the controller:
// it is left out of the allocation count.
void stepPlant(SimBackend& sim, ObjectWatch& watch, bool holding) noexcept;

class Run {
 public:
  // The controller as bimanual_fw configures it (controllerConfigFor) on the scenario's world.
  Run(Scenario scenario, const RunOptions& options);
  // The same with a controller configuration of the caller's (a test's variation of it).
  Run(Scenario scenario, const RunOptions& options, pipeline::ControllerConfig controller);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  void addCommandSource(CommandRing* ring) { loop_->addCommandSource(ring); }
  void setTelemetry(TelemetryRings* rings) { loop_->setTelemetry(rings); }

  // One cycle of the schedule above, at time(); `overrun`: the previous one missed its deadline.
  void cycle(bool overrun) noexcept;
  // Cycles until the scenario's duration or `stop`, on the loop's clock (or as fast as possible),
  // counting the allocations of the loop thread. Call once, after any real-time setup.
  void execute(bool fast, const volatile std::sig_atomic_t& stop);

  std::uint64_t plannedCycles() const { return planned_cycles_; }
  double time() const { return static_cast<double>(done_) * period_; }
  const Scenario& scenario() const { return scenario_; }
  // What the URDF loader accepted with a warning (an inconsistent inertia, a lumped finger), once.
  const std::vector<std::string>& modelWarnings() const { return model_notes_.warnings; }
  ControlLoop& loop() { return *loop_; }
  const ControlLoop& loop() const { return *loop_; }
  SimBackend* sim() { return sim_.get(); }
  const CanBackend* can() const { return can_.get(); }
  const ObjectWatch& objectWatch() const { return object_watch_; }
  const MotionWatch& motionWatch() const { return motion_; }
  const CsvLog& csv() const { return csv_; }

  // What the summary needs beyond the loop (shutdown; allocates).
  RunFacts facts() const;

 private:
  class Station;
  void build(pipeline::ControllerConfig controller);

  Scenario scenario_;
  RunOptions options_;
  double period_;
  std::uint64_t planned_cycles_;
  urdf::LoadNotes model_notes_;
  model::ArmModel left_, right_;
  std::unique_ptr<SimBackend> sim_;
  std::unique_ptr<CanBackend> can_;
  std::unique_ptr<pipeline::BimanualController> controller_;
  std::unique_ptr<ControlLoop> loop_;
  std::unique_ptr<Station> station_;
  ObjectWatch object_watch_;
  MotionWatch motion_;
  CsvLog csv_;
  std::uint64_t done_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t allocations_ = 0;
};

}  // namespace bimanual::firmware

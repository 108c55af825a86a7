#include "bimanual/firmware/run/run.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/rt/periodic_clock.hpp"
#include "trace.hpp"

namespace bimanual::firmware {

// The scenario's timed commands, pushed into the loop's command ring as time passes: the scripted
// operator station. Runs on the loop thread (the ring is its source), so it must not allocate.
class Run::Station {
 public:
  explicit Station(const Scenario& s) : commands_(s.commands), ring_(64) {}
  CommandRing& ring() { return ring_; }
  void advance(double t) noexcept {
    while (next_ < commands_.size() && commands_[next_].t <= t + 1e-9) {
      (void)ring_.tryPush(commands_[next_].command);
      ++next_;
    }
  }

 private:
  std::vector<TimedCommand> commands_;
  std::size_t next_ = 0;
  CommandRing ring_;
};

const char* backendName(Backend backend) noexcept {
  return backend == Backend::kSim ? "sim" : "can";
}

void stepPlant(SimBackend& sim, ObjectWatch& watch, bool holding) noexcept {
  rt::pauseAllocationCounter();
  sim.world->step();
  rt::resumeAllocationCounter();
  watch.observe(*sim.world, holding);
}

Run::Run(Scenario scenario, const RunOptions& options)
    : Run(scenario, options, controllerConfigFor(scenario, options.seiko_enabled)) {}

Run::Run(Scenario scenario, const RunOptions& options, pipeline::ControllerConfig controller)
    : scenario_(std::move(scenario)),
      options_(options),
      period_(scenario_.system.loop.period),
      planned_cycles_(static_cast<std::uint64_t>(std::llround(scenario_.duration / period_))),
      left_(loadArmModel(scenario_.system.robot, scenario_.system.robot.X_W_base_left,
                         &model_notes_)),
      right_(loadArmModel(scenario_.system.robot, scenario_.system.robot.X_W_base_right)),
      csv_(options.csv ? planned_cycles_ : 0, 10) {
  build(std::move(controller));
}

Run::~Run() = default;

// Exactly one backend; the loop and the controller are the same for both.
void Run::build(pipeline::ControllerConfig controller) {
  LoopDevices devices;
  if (options_.backend == Backend::kSim) {
    sim_ = std::make_unique<SimBackend>(makeSimBackend(scenario_, left_, right_));
    devices = sim_->devices();
  } else {
    can_ = makeCanBackend(options_.can);
    devices = can_->devices();
  }
  for (std::size_t h = 0; h < 2; ++h) {
    if (options_.haptics[h] != nullptr) devices.haptics[h] = options_.haptics[h];
  }
  controller.backend_compensates_gravity = devices.arms[0]->compensatesGravity();
  if (devices.arms[1]->compensatesGravity() != controller.backend_compensates_gravity) {
    throw std::runtime_error("both arm backends must agree on gravity compensation");
  }
  const RobotConfig& robot = scenario_.system.robot;
  controller_ = std::make_unique<pipeline::BimanualController>(left_, right_, controller,
                                                               robot.hand_frame.c_str());
  loop_ = std::make_unique<ControlLoop>(devices, *controller_, scenario_.system.safety, period_);
  station_ = std::make_unique<Station>(scenario_);
  loop_->addCommandSource(&station_->ring());
  loop_->boot();
  object_watch_.mu = scenario_.object.mu;
  if (sim_) {
    object_watch_.begin(*sim_->world);
    motion_.begin(sim_->world->boxPose());
  }
}

void Run::cycle(bool overrun) noexcept {
  const double t = time();
  station_->advance(t);
  loop_->cycle(t, overrun);
  if (can_) can_->endCycle();
  if (sim_) {
    stepPlant(*sim_, object_watch_, loop_->stateMachine().mode() == Mode::kBimanual);
    if (options_.trace_every > 0 && done_ % static_cast<std::uint64_t>(options_.trace_every) == 0) {
      traceLine(t, *sim_, *loop_);
    }
  }
  motion_.observe(t, *loop_);
  csv_.record(*loop_, std::llround(t * 1e9));
  ++done_;
}

void Run::execute(bool fast, const volatile std::sig_atomic_t& stop) {
  PeriodicClock clock(std::llround(period_ * 1e9), fast);
  rt::armAllocationCounter();
  clock.start();
  bool overrun = false;
  while (done_ < planned_cycles_ && stop == 0) {
    cycle(overrun);
    overrun = clock.waitNext() > 0;
  }
  allocations_ = rt::disarmAllocationCounter();
  overruns_ = clock.overruns();
}

RunFacts Run::facts() const {
  RunFacts f;
  f.scenario = scenario_.name;
  f.backend = backendName(options_.backend);
  f.seiko_enabled = options_.seiko_enabled;
  f.seed = scenario_.sim.seed;
  f.period = period_;
  f.overruns = overruns_;
  f.allocations_after_init = allocations_;
  f.pad_normal_force_limit = scenario_.system.seiko.object.contact.f_max;
  f.object = {object_watch_.start, object_watch_.dropped, object_watch_.max_slip,
              object_watch_.max_friction_ratio, object_watch_.max_normal_force};
  if (sim_) {
    f.object_final = ObjectFinal{sim_->objectPosition(), sim_->world->boxPose()};
    f.goal_enabled = scenario_.goal.enabled;
    f.goal_position = scenario_.goal.position;
    f.goal_tolerance = scenario_.goal.tolerance;
  }
  if (can_) f.can_links = canLinkSummaries(can_->reports());
  return f;
}

}  // namespace bimanual::firmware

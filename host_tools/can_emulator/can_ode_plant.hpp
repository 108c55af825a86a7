// The emulator's ODE plant mode (bimanual_can_emulator --plant ode): the far side of the bus for
// bimanual_fw --backend can. One ODE world, built from a scenario exactly as the sim backend
// builds it (bimanual::firmware::makeSimBackend: object, table, grasp start configuration,
// remote and local operator scripts), serves both arms and both haptic devices through the
// device side of the protocol (hal/can/device, device.hpp), and is stepped once per control cycle
// in lockstep with the host's commands.
#pragma once

#include <array>
#include <atomic>
#include <string>

namespace bimanual::host {

struct OdePlantOptions {
  std::string scenario;
  // Left arm, right arm, left haptic, right haptic (nodes 1, 2, 1, 2 as bimanual_fw uses them).
  std::array<std::string, 4> interfaces = {"can0", "can1", "can2", "can3"};
  long long seed = -1;     // -1: the scenario's
  double duration = 0.0;   // wall-clock seconds, 0 = until stopped
  double idle_exit = 0.0;  // exit after this many seconds without a command (after the first)
  std::string ready_file;  // written once the sockets are open
  std::string summary;     // JSON with the object truth and the device counters
  int rt_priority = 0;
};

// Runs until `stop`, --duration or --idle-exit; prints one summary line; returns the exit status.
int runOdePlant(const OdePlantOptions& options, const std::atomic<bool>& stop);

}  // namespace bimanual::host

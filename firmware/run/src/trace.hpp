// BIMANUAL_TRACE=N: the simulation's truth every N cycles on stderr, a debugging aid. It does I/O
// on the loop thread, so it is off by default and never for a real-time run; stdio's first use
// may show up in allocations_after_init.
#pragma once

#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"

namespace bimanual::firmware {

void traceLine(double t, const SimBackend& sim, const ControlLoop& loop);

}  // namespace bimanual::firmware

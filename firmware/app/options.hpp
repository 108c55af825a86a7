// bimanual_fw's command line. Every flag is checked: an unknown, repeated, non-numeric or
// out-of-range flag is an error that names the flag and why.
#pragma once

#include <optional>
#include <string>

#include "bimanual/firmware/run/run.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"

namespace bimanual::firmware {

struct FwOptions {
  std::string scenario;
  RunOptions run;
  bool fast = false;
  std::string summary;  // JSON path
  std::string csv_dir;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;  // s
  std::optional<int> overrun_cycles;
  bool dds = false;
  DdsOptions dds_options;
  bool remote_haptics = false;  // --haptic dds
};

// Exits with the usage (status 0 for --help, 2 with the error otherwise) when argv is wrong.
FwOptions parseFwOptions(int argc, char** argv);

}  // namespace bimanual::firmware

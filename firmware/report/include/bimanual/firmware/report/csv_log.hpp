// --csv DIR: the loop's telemetry records kept in memory during the run (preallocated, every
// `decimation` cycles) and written at shutdown as the same CSV files bimanual_record writes
// (columns in docs/telemetry.md), so bimanual_plot reads either.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bimanual/firmware/loop/telemetry_types.hpp"

namespace bimanual::firmware {

class ControlLoop;

class CsvLog {
 public:
  // Room for cycles / decimation records; capacity 0 disables the log.
  CsvLog(std::uint64_t cycles, std::uint32_t decimation);
  // Real-time safe. nominal_ns: the cycle's time since the start of the run, which the files use
  // as stamp_ns and recv_ns (so a --fast run plots on its simulated time axis).
  void record(const ControlLoop& loop, std::int64_t nominal_ns) noexcept;
  void write(const std::string& dir) const;  // throws std::runtime_error naming the file

 private:
  std::vector<TelemetrySample> rows_;
  std::size_t used_ = 0;
  std::uint32_t decimation_;
  std::uint64_t calls_ = 0;
};

}  // namespace bimanual::firmware

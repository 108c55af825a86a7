#include "bimanual/firmware/report/csv_log.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "bimanual/firmware/loop/control_loop.hpp"

namespace bimanual::firmware {

CsvLog::CsvLog(std::uint64_t cycles, std::uint32_t decimation)
    : rows_(cycles / decimation + 1), decimation_(decimation) {
  if (cycles == 0) rows_.clear();
}

void CsvLog::record(const ControlLoop& loop, std::int64_t nominal_ns) noexcept {
  if (calls_++ % decimation_ != 0 || used_ >= rows_.size()) return;
  loop.fillTelemetry(rows_[used_]);
  rows_[used_++].stamp_ns = nominal_ns;  // run time, also in --fast mode
}

namespace {

struct File {
  std::FILE* f;
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "w")) {
    if (f == nullptr) throw std::runtime_error(path + ": cannot write");
  }
  ~File() { std::fclose(f); }
};

template <std::size_t N>
void list(std::FILE* f, const std::array<double, N>& a) {
  for (double x : a) std::fprintf(f, ",%.9g", x);
}

void armFile(const std::string& dir, const std::vector<TelemetrySample>& rows, std::size_t n) {
  File out(dir + "/arm_state.csv");
  std::fprintf(out.f, "recv_ns,cycle,stamp_ns,arm,mode");
  for (const char* name : {"q", "dq", "tau_measured", "tau_commanded", "tau_limit"}) {
    for (int j = 0; j < hal::kArmJoints; ++j) std::fprintf(out.f, ",%s%d", name, j);
  }
  std::fprintf(out.f, ",clamp_mask,clamps_total\n");
  for (std::size_t i = 0; i < n; ++i) {
    const TelemetrySample& s = rows[i];
    for (std::size_t a = 0; a < hal::kArmCount; ++a) {
      const ArmTelemetry& t = s.arms[a];
      std::fprintf(out.f, "%lld,%llu,%lld,%zu,%u", static_cast<long long>(s.stamp_ns),
                   static_cast<unsigned long long>(s.cycle), static_cast<long long>(s.stamp_ns), a,
                   static_cast<unsigned>(s.mode));
      list(out.f, t.q);
      list(out.f, t.dq);
      list(out.f, t.tau_measured);
      list(out.f, t.tau_commanded);
      list(out.f, t.tau_limit);
      std::fprintf(out.f, ",%u,%llu\n", t.clamp_mask,
                   static_cast<unsigned long long>(t.clamps_total));
    }
  }
}

void objectFile(const std::string& dir, const std::vector<TelemetrySample>& rows, std::size_t n) {
  File out(dir + "/object_state.csv");
  std::fprintf(out.f,
               "recv_ns,cycle,stamp_ns,mode,p_cmd_x,p_cmd_y,p_cmd_z,q_cmd_w,q_cmd_x,q_cmd_y,"
               "q_cmd_z,p_adapted_x,p_adapted_y,p_adapted_z,q_adapted_w,q_adapted_x,q_adapted_y,"
               "q_adapted_z");
  for (const char* hand : {"left", "right"}) {
    for (const char* c : {"tx", "ty", "tz", "fx", "fy", "fz"}) {
      std::fprintf(out.f, ",wrench_%s_%s", hand, c);
    }
  }
  std::fprintf(out.f, ",friction_mu\n");
  for (std::size_t i = 0; i < n; ++i) {
    const TelemetrySample& s = rows[i];
    const ObjectTelemetry& o = s.object;
    std::fprintf(out.f, "%lld,%llu,%lld,%u", static_cast<long long>(s.stamp_ns),
                 static_cast<unsigned long long>(s.cycle), static_cast<long long>(s.stamp_ns),
                 static_cast<unsigned>(s.mode));
    list(out.f, o.position_commanded_W);
    list(out.f, o.orientation_commanded_W);
    list(out.f, o.position_adapted_W);
    list(out.f, o.orientation_adapted_W);
    list(out.f, o.wrench_left_C);
    list(out.f, o.wrench_right_C);
    std::fprintf(out.f, ",%.9g\n", o.friction_mu);
  }
}

void seikoFile(const std::string& dir, const std::vector<TelemetrySample>& rows, std::size_t n) {
  File out(dir + "/seiko_status.csv");
  std::fprintf(out.f,
               "recv_ns,cycle,stamp_ns,solve_time_us,iterations,active_constraints,"
               "equilibrium_residual,status,consecutive_failures,sqp_iterations,sqp_stop\n");
  for (std::size_t i = 0; i < n; ++i) {
    const TelemetrySample& s = rows[i];
    const SeikoTelemetry& k = s.seiko;
    std::fprintf(out.f, "%lld,%llu,%lld,%.9g,%u,%u,%.9g,%d,%u,%u,%u\n",
                 static_cast<long long>(s.stamp_ns), static_cast<unsigned long long>(s.cycle),
                 static_cast<long long>(s.stamp_ns), k.solve_time_us, k.iterations,
                 k.active_constraints, k.equilibrium_residual, k.status, k.consecutive_failures,
                 k.sqp_iterations, k.sqp_stop);
  }
}

}  // namespace

void CsvLog::write(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  armFile(dir, rows_, used_);
  objectFile(dir, rows_, used_);
  seikoFile(dir, rows_, used_);
}

}  // namespace bimanual::firmware

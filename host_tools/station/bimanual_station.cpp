// bimanual_station: a remote operator station with a scripted operator instead of a person. The
// scenario's remote operator script (its `remote_operator` .op file) holds two simulated Sigma.7
// handles (sim_hal's HapticDeviceSim, with the dynamics of the scenario's sim haptic section);
// their states go to the controller over DDS (rt/bimanual/remote_device, as the console's
// handles' do) and the force feedback that comes back (rt/bimanual/remote_feedback) pushes the
// handles against the operator's hands, as on the real devices. With `bimanual_fw --haptic dds`
// on the robot's computer this is the paper's remote operator across a network: the link tests
// (tests/firmware/remote/link_netem.py) run it, and a deployment's link can be tried with it
// before a person holds the handles. docs/console.md, "A scripted station".
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/telemetry/remote_device_msg.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual/hal/clock.hpp"
#include "bimanual/sim_hal/world/haptic_device.hpp"
#include "bimanual/sim_hal/world/script.hpp"

namespace {

namespace bf = bimanual::firmware;
namespace sim = bimanual::sim;
using bimanual::hal::monotonicNs;

constexpr double kDt = 1e-3;                     // s, the handles' dynamics and their state rate
constexpr std::int64_t kFeedbackSilentNs = 1e8;  // forces off when the last one is older
constexpr std::size_t kSentRing = 4096;          // send times by sequence, for the round trip

void usage(std::ostream& out = std::cout) {
  out << "usage: bimanual_station --scenario FILE [--duration S] [--wait S] [--rate HZ]\n"
         "                        [--summary OUT.json] [--csv OUT.csv] [--domain N] [--dds-config "
         "FILE]\n"
         "                        [--system FILE | --security DIR] [--identity NAME]\n"
         "The scenario's remote operator script moves two simulated Sigma.7 handles (1 kHz);\n"
         "their states go to the controller (bimanual_fw --haptic dds) and its force feedback\n"
         "pushes them back. The script's clock starts at the controller's first feedback (the\n"
         "handles rest at the script's start until then, at most --wait S: 0..3600, default 10).\n"
         "--duration S: seconds of script (0.001..86400; default: the script's length + 1).\n"
         "--rate HZ: device states sent per second and handle (1..1000, default 1000, a\n"
         "Sigma.7's; the handles' dynamics run at 1 kHz whatever the rate; 1000 / HZ whole steps\n"
         "apart).\n"
         "--summary: the run in JSON (round trip state -> force, feedback gaps, handle speeds);\n"
         "--csv: per 1 ms, each handle's position, velocity and the force applied to it.\n"
         "DDS: --domain N (0..230), --dds-config FILE and DDS Security as bimanual_teleop\n"
         "(identity default: station).\n"
         "Exit status: 0 the script ran, 1 an error, 2 bad arguments, 3 no controller answered.\n";
}

struct Options {
  std::string scenario, summary, csv;
  double duration = 0.0, wait = 10.0;
  int send_every = 1;  // 1 kHz steps per state sent
  bf::DdsOptions dds;
};

// Throws std::invalid_argument (or ConfigError for --system) naming the flag; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(argc, argv,
                                 bimanual::cli::withFlags({{"--scenario", true},
                                                           {"--duration", true},
                                                           {"--wait", true},
                                                           {"--rate", true},
                                                           {"--summary", true},
                                                           {"--csv", true}},
                                                          bf::kDdsFlags));
  if (args.help()) {
    usage();
    std::exit(0);
  }
  Options o;
  o.dds.security.identity = "station";
  o.dds = bf::ddsOptionsFrom(args, o.dds);
  o.scenario = args.value("--scenario");
  if (o.scenario.empty()) throw std::invalid_argument("--scenario FILE is required");
  if (args.has("--duration")) {
    o.duration = bimanual::cli::numberIn("--duration", args.value("--duration"), 0.001, 86400.0);
  }
  if (args.has("--wait"))
    o.wait = bimanual::cli::numberIn("--wait", args.value("--wait"), 0.0, 3600.0);
  if (args.has("--rate")) {
    const double rate = bimanual::cli::numberIn("--rate", args.value("--rate"), 1.0, 1000.0);
    o.send_every = static_cast<int>(std::lround(1000.0 / rate));
  }
  o.summary = args.value("--summary");
  o.csv = args.value("--csv");
  return o;
}

// Percentiles of a sample (sorted in place); 0 for none.
double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

struct Row {  // one 1 ms step of the CSV
  double t;
  std::array<std::array<double, 9>, 2> hand;  // position, velocity, force applied (D)
};

class Station {
 public:
  Station(const bf::Scenario& scenario, const bf::DdsOptions& dds)
      : script_(loadScript(scenario)),
        devices_{sim::HapticDeviceSim(scenario.sim.haptic),
                 sim::HapticDeviceSim(scenario.sim.haptic)},
        participant_(dds) {
    const dds_entity_t p = participant_.handle();
    dds_qos_t* qos = bf::makeTelemetryQos();
    const dds_entity_t device =
        bf::createTopic(p, &bimanual_msgs_msg_dds__RemoteDevice__desc, bf::topics::kRemoteDevice);
    const dds_entity_t feedback = bf::createTopic(p, &bimanual_msgs_msg_dds__RemoteFeedback__desc,
                                                  bf::topics::kRemoteFeedback);
    writer_ = bf::ddsCheck(dds_create_writer(p, device, qos, nullptr), "writer remote_device");
    reader_ = bf::ddsCheck(dds_create_reader(p, feedback, qos, nullptr), "reader remote_feedback");
    dds_delete_qos(qos);
    for (int d = 0; d < 2; ++d) devices_[d].reset(script_.at(d, 0.0).pose);
  }

  double scriptLength() const { return script_.duration(); }
  const bf::DdsParticipant& participant() const { return participant_; }

  // The handles at the script's start, published until the controller's first feedback.
  bool waitForController(double seconds) {
    const std::int64_t end = monotonicNs() + static_cast<std::int64_t>(seconds * 1e9);
    std::int64_t next = monotonicNs();
    while (next < end) {
      for (int d = 0; d < 2; ++d) publish(d, next);
      if (takeFeedback(next) > 0) return true;
      next += 10000000;  // 100 Hz while nobody answers
      bimanual::hal::sleepUntilNs(next);
    }
    return false;
  }

  void run(double duration, int send_every, bool keep_rows) {
    const std::int64_t start = monotonicNs();
    const auto steps = static_cast<std::size_t>(std::llround(duration / kDt));
    if (keep_rows) rows_.reserve(steps);
    round_trip_.reserve(steps * 2);
    gaps_.reserve(steps * 2);
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * kDt;
      const std::int64_t now = monotonicNs();
      takeFeedback(now);
      Row row{t, {}};
      for (int d = 0; d < 2; ++d) {
        applyFeedback(d, now);
        devices_[d].step(kDt, script_.at(d, t));
        if (k % static_cast<std::size_t>(send_every) == 0) publish(d, now);
        record(d, t, duration, row);
      }
      if (keep_rows) rows_.push_back(row);
      bimanual::hal::sleepUntilNs(start + static_cast<std::int64_t>((k + 1) * kDt * 1e9));
      late_ += monotonicNs() > start + static_cast<std::int64_t>((k + 2) * kDt * 1e9) ? 1 : 0;
    }
    wall_s_ = 1e-9 * static_cast<double>(monotonicNs() - start);
  }

  nlohmann::json summary(double duration) {
    nlohmann::json j;
    j["duration_s"] = duration;
    j["wall_s"] = wall_s_;  // > duration: this computer could not keep the handles' 1 kHz
    j["states_sent"] = sent_total_;
    j["feedback_received"] = feedback_total_;
    j["feedback_silences"] = silences_;
    j["steps_late"] = late_;
    j["round_trip_ms"] = {{"p50", 1e3 * percentile(round_trip_, 0.5)},
                          {"p99", 1e3 * percentile(round_trip_, 0.99)},
                          {"max", 1e3 * percentile(round_trip_, 1.0)}};
    j["feedback_gap_ms"] = {{"p50", 1e3 * percentile(gaps_, 0.5)},
                            {"p99", 1e3 * percentile(gaps_, 0.99)},
                            {"max", 1e3 * percentile(gaps_, 1.0)}};
    j["force_max_N"] = {force_max_[0], force_max_[1]};
    j["speed_last_s_m_per_s"] = {speed_last_[0], speed_last_[1]};
    j["speed_max_m_per_s"] = {speed_max_[0], speed_max_[1]};
    return j;
  }

  void writeCsv(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << "t";
    for (const char* h : {"left", "right"}) {
      for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"}) {
        out << "," << h << "_" << c;
      }
    }
    out << "\n";
    char buf[32];
    for (const Row& r : rows_) {
      out << r.t;
      for (const auto& h : r.hand) {
        for (const double v : h) {
          std::snprintf(buf, sizeof buf, ",%.6g", v);
          out << buf;
        }
      }
      out << "\n";
    }
  }

 private:
  static sim::RemoteOperatorScript loadScript(const bf::Scenario& s) {
    if (s.sim.remote_script.empty()) {
      throw std::runtime_error(s.source +
                               ": the scenario has no remote_operator script for the station");
    }
    return sim::RemoteOperatorScript::load(s.sim.remote_script);
  }

  void publish(int d, std::int64_t now) {
    const sim::HapticDeviceSim::State& s = devices_[d].state();
    bimanual::hal::HapticState state;
    state.position = s.x;
    state.rotation = s.R;
    state.linear_velocity = s.v;
    state.angular_velocity = s.w;
    state.gripper_angle = s.g;
    state.buttons = devices_[d].buttons();
    state.sequence = ++sequence_[d];
    state.time_ns = static_cast<std::uint64_t>(now);
    const bf::RemoteDeviceMsg m = bf::msgOf(state, d);
    sent_ns_[d][state.sequence % kSentRing] = now;
    if (dds_write(writer_, &m) >= 0) ++sent_total_;
  }

  // Takes what arrived: the newest force per hand, its round trip and the gaps between arrivals.
  int takeFeedback(std::int64_t now) {
    bf::RemoteFeedbackMsg m{};
    void* ptr = &m;
    dds_sample_info_t info{};
    int n = 0;
    while (dds_take(reader_, &ptr, &info, 1, 1) > 0) {
      if (!info.valid_data || m.hand > 1) continue;
      const int d = m.hand;
      if (m.state_seq > 0 && m.state_seq <= sequence_[d] &&
          sequence_[d] - m.state_seq < kSentRing) {
        round_trip_.push_back(1e-9 *
                              static_cast<double>(now - sent_ns_[d][m.state_seq % kSentRing]));
      }
      if (feedback_ns_[d] > 0) gaps_.push_back(1e-9 * static_cast<double>(now - feedback_ns_[d]));
      feedback_[d] = m;
      feedback_ns_[d] = now;
      ++feedback_total_;
      ++n;
    }
    return n;
  }

  // The newest force on the handle while it is fresh; a silent controller turns the forces off.
  void applyFeedback(int d, std::int64_t now) {
    bimanual::hal::HapticCommand c;
    const bool fresh = feedback_ns_[d] > 0 && now - feedback_ns_[d] <= kFeedbackSilentNs;
    if (fresh && feedback_[d].enabled) {
      c.enable = true;
      c.force = Eigen::Vector3d(feedback_[d].force_D[0], feedback_[d].force_D[1],
                                feedback_[d].force_D[2]);
      c.torque = Eigen::Vector3d(feedback_[d].torque_D[0], feedback_[d].torque_D[1],
                                 feedback_[d].torque_D[2]);
    }
    if (!fresh && was_fresh_[d]) ++silences_;
    was_fresh_[d] = fresh;
    devices_[d].setCommand(c);
    applied_[d] = c.enable ? c.force : Eigen::Vector3d::Zero();
  }

  void record(int d, double t, double duration, Row& row) {
    const sim::HapticDeviceSim::State& s = devices_[d].state();
    for (int i = 0; i < 3; ++i) {
      row.hand[d][i] = s.x(i);
      row.hand[d][3 + i] = s.v(i);
      row.hand[d][6 + i] = applied_[d](i);
    }
    force_max_[d] = std::max(force_max_[d], applied_[d].norm());
    speed_max_[d] = std::max(speed_max_[d], s.v.norm());
    if (t >= duration - 1.0) speed_last_[d] = std::max(speed_last_[d], s.v.norm());
  }

  sim::RemoteOperatorScript script_;
  std::array<sim::HapticDeviceSim, 2> devices_;
  bf::DdsParticipant participant_;
  dds_entity_t writer_ = 0, reader_ = 0;
  std::array<std::uint64_t, 2> sequence_{};
  std::array<std::array<std::int64_t, kSentRing>, 2> sent_ns_{};
  std::array<bf::RemoteFeedbackMsg, 2> feedback_{};
  std::array<std::int64_t, 2> feedback_ns_{};
  std::array<bool, 2> was_fresh_{};
  std::array<Eigen::Vector3d, 2> applied_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> force_max_{}, speed_max_{}, speed_last_{};
  std::vector<double> round_trip_, gaps_;
  std::vector<Row> rows_;
  double wall_s_ = 0.0;
  std::uint64_t sent_total_ = 0, feedback_total_ = 0, silences_ = 0, late_ = 0;
};

void printSummary(const nlohmann::json& j) {
  std::printf(
      "bimanual_station: %llu device states sent, %llu force feedback samples received; round "
      "trip (state -> its force) p50 %.1f ms, p99 %.1f ms, max %.1f ms; feedback gaps p99 %.1f "
      "ms, max %.1f ms; the controller fell silent %llu times; handle speed in the last second "
      "left %.1f mm/s, right %.1f mm/s; force on the handles at most %.1f / %.1f N\n",
      j["states_sent"].get<unsigned long long>(), j["feedback_received"].get<unsigned long long>(),
      j["round_trip_ms"]["p50"].get<double>(), j["round_trip_ms"]["p99"].get<double>(),
      j["round_trip_ms"]["max"].get<double>(), j["feedback_gap_ms"]["p99"].get<double>(),
      j["feedback_gap_ms"]["max"].get<double>(), j["feedback_silences"].get<unsigned long long>(),
      1e3 * j["speed_last_s_m_per_s"][0].get<double>(),
      1e3 * j["speed_last_s_m_per_s"][1].get<double>(), j["force_max_N"][0].get<double>(),
      j["force_max_N"][1].get<double>());
}

int runStation(const Options& o) {
  const bf::Scenario scenario = bf::loadScenario(o.scenario);
  auto station = std::make_unique<Station>(scenario, o.dds);  // large: the send-time rings
  if (!station->waitForController(o.wait)) {
    std::fprintf(stderr,
                 "bimanual_station: no force feedback from a controller within %.1f s on domain "
                 "%u (%s): is bimanual_fw running with --dds --haptic dds there?\n",
                 o.wait, station->participant().domainId(),
                 station->participant().configSource().c_str());
    return 3;
  }
  const double duration = o.duration > 0.0 ? o.duration : station->scriptLength() + 1.0;
  station->run(duration, o.send_every, !o.csv.empty());
  const nlohmann::json j = station->summary(duration);
  if (!o.summary.empty()) {
    std::ofstream out(o.summary);
    if (!(out << j.dump(2) << "\n")) throw std::runtime_error(o.summary + ": cannot write");
  }
  if (!o.csv.empty()) station->writeCsv(o.csv);
  printSummary(j);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bimanual_station: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  }
  try {
    return runStation(options);
  } catch (const std::exception& e) {
    std::cerr << "bimanual_station: error: " << e.what() << "\n";
    return 1;
  }
}

// bimanual_record: subscribes to the controller's telemetry over DDS and writes one CSV file per
// topic (columns documented in docs/telemetry.md) until Ctrl-C or --duration.
#include <dds/dds.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/clock.hpp"
#include "bimanual_msgs.h"

namespace {

using namespace bimanual::firmware;

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

// Joint columns per arm. The IDL states its own array sizes; they are the HAL's joint count.
constexpr int kJoints = bimanual::hal::kArmJoints;
static_assert(std::extent_v<decltype(bimanual_msgs_msg_dds__ArmState_::q)> == kJoints);
static_assert(std::extent_v<decltype(bimanual_msgs_msg_dds__ArmState_::tau_limit)> == kJoints);

// Column-name helpers: "q" x 7 -> q0,...,q6.
std::string cols(const std::string& name, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "," + name + std::to_string(i);
  return s;
}
std::string cols(const std::string& name, std::initializer_list<const char*> suffixes) {
  std::string s;
  for (const char* suffix : suffixes) s += "," + name + suffix;
  return s;
}

void put(FILE* f, const double* v, int n) {
  for (int i = 0; i < n; ++i) std::fprintf(f, ",%.10g", v[i]);
}
void putText(FILE* f, const char* text, std::size_t size) {
  // Quote and neutralise separators so that a free-text field never breaks the CSV.
  std::fputc(',', f);
  std::fputc('"', f);
  for (std::size_t i = 0; i < size && text[i] != '\0'; ++i) {
    const char c = text[i];
    std::fputc(c == '"' || c == '\n' || c == '\r' ? '\'' : c, f);
  }
  std::fputc('"', f);
}

// One subscribed topic: its reader, its CSV file and how to format a sample.
struct Recorder {
  std::string name;
  dds_entity_t reader = 0;
  FILE* file = nullptr;
  std::size_t sample_size = 0;
  std::function<void(FILE*, const void*)> row;
  std::vector<unsigned char> buffers;
  std::uint64_t rows = 0;
};

constexpr std::size_t kBatch = 64;

template <typename Msg>
std::unique_ptr<Recorder> makeRecorder(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                                       const char* topic, const std::string& name,
                                       const std::string& header,
                                       std::function<void(FILE*, const Msg&)> row,
                                       const std::filesystem::path& dir, bool transient_local) {
  auto r = std::make_unique<Recorder>();
  r->name = name;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1024);
  if (transient_local) dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t t = createTopic(participant, desc, topic);
  r->reader = ddsCheck(dds_create_reader(participant, t, qos, nullptr), topic);
  dds_delete_qos(qos);
  const std::filesystem::path path = dir / (name + ".csv");
  r->file = std::fopen(path.c_str(), "w");
  if (r->file == nullptr) throw std::runtime_error("cannot write " + path.string());
  std::fprintf(r->file, "recv_ns%s\n", header.c_str());
  r->sample_size = sizeof(Msg);
  r->buffers.resize(sizeof(Msg) * kBatch);
  r->row = [row](FILE* f, const void* p) { row(f, *static_cast<const Msg*>(p)); };
  return r;
}

using ArmMsg = bimanual_msgs_msg_dds__ArmState_;
using ObjectMsg = bimanual_msgs_msg_dds__ObjectState_;
using SeikoMsg = bimanual_msgs_msg_dds__SeikoStatus_;
using LoopMsg = bimanual_msgs_msg_dds__LoopStats_;
using EventMsg = bimanual_msgs_msg_dds__Event_;
using CommandMsg = bimanual_msgs_msg_dds__Command_;
using StatusMsg = bimanual_msgs_msg_dds__CommandStatus_;

// What --topics may name, as makeRecorders knows them.
const char* const kTopicNames[] = {"arm_state",    "events",       "command",   "command_status",
                                   "object_state", "seiko_status", "loop_stats"};
constexpr double kMaxDurationS = 86400.0;

std::vector<std::unique_ptr<Recorder>> makeRecorders(dds_entity_t p,
                                                     const std::set<std::string>& want,
                                                     const std::filesystem::path& dir) {
  std::vector<std::unique_ptr<Recorder>> out;
  auto wanted = [&](const char* n) { return want.empty() || want.count(n) != 0; };
  const char* xyz[] = {"x", "y", "z"};
  (void)xyz;
  if (wanted("arm_state")) {
    out.push_back(makeRecorder<ArmMsg>(
        p, &bimanual_msgs_msg_dds__ArmState__desc, topics::kArmState, "arm_state",
        ",cycle,stamp_ns,arm,mode" + cols("q", kJoints) + cols("dq", kJoints) +
            cols("tau_measured", kJoints) + cols("tau_commanded", kJoints) +
            cols("tau_limit", kJoints) + ",clamp_mask,clamps_total" +
            cols("p_hand_cmd_", {"x", "y", "z"}) + cols("q_hand_cmd_", {"w", "x", "y", "z"}) +
            cols("p_hand_adapted_", {"x", "y", "z"}) +
            cols("q_hand_adapted_", {"w", "x", "y", "z"}),
        [](FILE* f, const ArmMsg& m) {
          std::fprintf(f, ",%llu,%lld,%u,%u", static_cast<unsigned long long>(m.cycle),
                       static_cast<long long>(m.stamp_ns), m.arm, m.mode);
          put(f, m.q, kJoints);
          put(f, m.dq, kJoints);
          put(f, m.tau_measured, kJoints);
          put(f, m.tau_commanded, kJoints);
          put(f, m.tau_limit, kJoints);
          std::fprintf(f, ",%u,%llu", m.clamp_mask,
                       static_cast<unsigned long long>(m.clamps_total));
          put(f, m.position_hand_commanded_W, 3);
          put(f, m.orientation_hand_commanded_W, 4);
          put(f, m.position_hand_adapted_W, 3);
          put(f, m.orientation_hand_adapted_W, 4);
        },
        dir, false));
  }
  if (wanted("object_state")) {
    out.push_back(makeRecorder<ObjectMsg>(
        p, &bimanual_msgs_msg_dds__ObjectState__desc, topics::kObjectState, "object_state",
        ",cycle,stamp_ns,mode" + cols("p_cmd_", {"x", "y", "z"}) +
            cols("q_cmd_", {"w", "x", "y", "z"}) + cols("p_adapted_", {"x", "y", "z"}) +
            cols("q_adapted_", {"w", "x", "y", "z"}) +
            cols("wrench_left_", {"tx", "ty", "tz", "fx", "fy", "fz"}) +
            cols("wrench_right_", {"tx", "ty", "tz", "fx", "fy", "fz"}) + ",friction_mu" +
            cols("p_meas_", {"x", "y", "z"}) + cols("q_meas_", {"w", "x", "y", "z"}),
        [](FILE* f, const ObjectMsg& m) {
          std::fprintf(f, ",%llu,%lld,%u", static_cast<unsigned long long>(m.cycle),
                       static_cast<long long>(m.stamp_ns), m.mode);
          put(f, m.position_commanded_W, 3);
          put(f, m.orientation_commanded_W, 4);
          put(f, m.position_adapted_W, 3);
          put(f, m.orientation_adapted_W, 4);
          put(f, m.wrench_left_C, 6);
          put(f, m.wrench_right_C, 6);
          put(f, &m.friction_mu, 1);
          put(f, m.position_measured_W, 3);
          put(f, m.orientation_measured_W, 4);
        },
        dir, false));
  }
  if (wanted("seiko_status")) {
    out.push_back(makeRecorder<SeikoMsg>(
        p, &bimanual_msgs_msg_dds__SeikoStatus__desc, topics::kSeikoStatus, "seiko_status",
        ",cycle,stamp_ns,solve_time_us,iterations,active_constraints,equilibrium_residual,status,"
        "consecutive_failures,sqp_iterations,sqp_stop,diagnosis",
        [](FILE* f, const SeikoMsg& m) {
          std::fprintf(f, ",%llu,%lld,%.10g,%u,%u,%.10g,%d,%u,%u,%u",
                       static_cast<unsigned long long>(m.cycle), static_cast<long long>(m.stamp_ns),
                       m.solve_time_us, m.iterations, m.active_constraints, m.equilibrium_residual,
                       m.status, m.consecutive_failures, m.sqp_iterations, m.sqp_stop);
          putText(f, m.diagnosis, sizeof(m.diagnosis));
        },
        dir, false));
  }
  if (wanted("loop_stats")) {
    out.push_back(makeRecorder<LoopMsg>(
        p, &bimanual_msgs_msg_dds__LoopStats__desc, topics::kLoopStats, "loop_stats",
        ",cycle,stamp_ns,mode,cycle_time_us,cycle_time_max_us,wakeup_latency_us,overruns,ring_"
        "drops,"
        "event_drops,commands_accepted,commands_rejected",
        [](FILE* f, const LoopMsg& m) {
          std::fprintf(f, ",%llu,%lld,%u,%.10g,%.10g,%.10g,%llu,%llu,%llu,%llu,%llu",
                       static_cast<unsigned long long>(m.cycle), static_cast<long long>(m.stamp_ns),
                       m.mode, m.cycle_time_us, m.cycle_time_max_us, m.wakeup_latency_us,
                       static_cast<unsigned long long>(m.overruns),
                       static_cast<unsigned long long>(m.ring_drops),
                       static_cast<unsigned long long>(m.event_drops),
                       static_cast<unsigned long long>(m.commands_accepted),
                       static_cast<unsigned long long>(m.commands_rejected));
        },
        dir, false));
  }
  if (wanted("events")) {
    out.push_back(makeRecorder<EventMsg>(
        p, &bimanual_msgs_msg_dds__Event__desc, topics::kEvents, "events",
        ",cycle,stamp_ns,from_mode,to_mode,severity,reason,command_seq,text",
        [](FILE* f, const EventMsg& m) {
          std::fprintf(f, ",%llu,%lld,%u,%u,%u,%u,%u", static_cast<unsigned long long>(m.cycle),
                       static_cast<long long>(m.stamp_ns), m.from_mode, m.to_mode, m.severity,
                       m.reason, m.command_seq);
          putText(f, m.text, sizeof(m.text));
        },
        dir, true));
  }
  if (wanted("command")) {
    out.push_back(makeRecorder<CommandMsg>(
        p, &bimanual_msgs_msg_dds__Command__desc, topics::kCommand, "command",
        ",seq,stamp_ns,kind,mode,hand,x,y,z,qw,qx,qy,qz",
        [](FILE* f, const CommandMsg& m) {
          std::fprintf(f, ",%u,%lld,%u,%u,%u", m.seq, static_cast<long long>(m.stamp_ns), m.kind,
                       m.mode, m.hand);
          put(f, m.position_W, 3);
          put(f, m.orientation_W, 4);
        },
        dir, false));
  }
  if (wanted("command_status")) {
    out.push_back(makeRecorder<StatusMsg>(
        p, &bimanual_msgs_msg_dds__CommandStatus__desc, topics::kCommandStatus, "command_status",
        ",seq,kind,accepted,reason,accepted_total,rejected_total,text",
        [](FILE* f, const StatusMsg& m) {
          std::fprintf(f, ",%u,%u,%d,%u,%llu,%llu", m.seq, m.kind, m.accepted ? 1 : 0, m.reason,
                       static_cast<unsigned long long>(m.accepted_total),
                       static_cast<unsigned long long>(m.rejected_total));
          putText(f, m.text, sizeof(m.text));
        },
        dir, false));
  }
  return out;
}

// Takes everything available on one reader and appends it to its CSV.
void drain(Recorder& r) {
  std::array<void*, kBatch> ptrs{};
  std::array<dds_sample_info_t, kBatch> infos{};
  for (std::size_t i = 0; i < kBatch; ++i) ptrs[i] = r.buffers.data() + i * r.sample_size;
  for (;;) {
    const dds_return_t n = dds_take(r.reader, ptrs.data(), infos.data(), kBatch, kBatch);
    if (n <= 0) return;
    const std::int64_t now = bimanual::hal::monotonicNs();
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
      std::fprintf(r.file, "%lld", static_cast<long long>(now));
      r.row(r.file, ptrs[static_cast<std::size_t>(i)]);
      std::fputc('\n', r.file);
      ++r.rows;
    }
    if (static_cast<std::size_t>(n) < kBatch) return;
  }
}

void usage(std::ostream& out = std::cout) {
  out << "usage: bimanual_record [--domain N] [--dds-config FILE] [--out DIR] [--duration S]\n"
         "                       [--topics a,b,...] [--quiet]\n"
         "                       [--system FILE | --security DIR] [--identity NAME]\n"
         "Records telemetry topics to DIR/<topic>.csv (default DIR: telemetry_csv).\n"
         "topics: arm_state object_state seiko_status loop_stats events command\n"
         "        command_status (default: all). Stops on Ctrl-C or after S seconds (> 0,\n"
         "        <= 86400). --quiet: no start-up line. --domain N: 0..230 (default 0).\n"
         "DDS stays on loopback unless CYCLONEDDS_URI or --dds-config says otherwise.\n"
         "DDS Security: --system FILE takes the system configuration's security.directory,\n"
         "--security DIR a site folder; --identity NAME its identity (default observer).\n";
}

struct Options {
  DdsOptions dds;
  std::filesystem::path out_dir = "telemetry_csv";
  double duration_s = 0.0;       // 0: until Ctrl-C
  std::set<std::string> topics;  // empty: all
  bool quiet = false;
};

// "a,b" -> {a, b}, each one of kTopicNames.
std::set<std::string> topicList(const std::string& text) {
  std::set<std::string> topics;
  std::stringstream ss(text);
  for (std::string t; std::getline(ss, t, ',');) {
    if (std::find(std::begin(kTopicNames), std::end(kTopicNames), t) == std::end(kTopicNames)) {
      throw std::invalid_argument("--topics: '" + t + "' is not a topic (see the list below)");
    }
    topics.insert(t);
  }
  if (topics.empty()) throw std::invalid_argument("--topics: '" + text + "' names no topic");
  return topics;
}

// Throws std::invalid_argument (or ConfigError for --system) naming the flag; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(
      argc, argv,
      bimanual::cli::withFlags(
          {{"--out", true}, {"--duration", true}, {"--topics", true}, {"--quiet", false}},
          kDdsFlags));
  if (args.help()) {
    usage();
    std::exit(0);
  }
  Options o;
  o.dds.security.identity = "observer";
  o.dds = ddsOptionsFrom(args, o.dds);
  o.out_dir = args.value("--out", o.out_dir.string());
  if (args.has("--duration")) {
    o.duration_s = bimanual::cli::duration("--duration", args.value("--duration"), kMaxDurationS);
  }
  if (args.has("--topics")) o.topics = topicList(args.value("--topics"));
  o.quiet = args.has("--quiet");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bimanual_record: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  }
  const std::filesystem::path& out_dir = o.out_dir;
  const double duration_s = o.duration_s;
  try {  // a failure from here on exits 2 as well, as it always has (scripts may rely on it)
    std::filesystem::create_directories(out_dir);
    DdsParticipant participant(o.dds);
    if (!o.quiet) {
      std::cerr << "bimanual_record: domain " << participant.domainId() << ", DDS config "
                << participant.configSource() << ", writing " << out_dir << "/\n";
    }
    auto recorders = makeRecorders(participant.handle(), o.topics, out_dir);
    const dds_entity_t ws = ddsCheck(dds_create_waitset(participant.handle()), "waitset");
    for (auto& r : recorders) {
      const dds_entity_t rc = dds_create_readcondition(r->reader, DDS_ANY_STATE);
      ddsCheck(dds_waitset_attach(ws, ddsCheck(rc, "readcondition"), 0), "waitset_attach");
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const std::int64_t end_ns =
        duration_s > 0 ? bimanual::hal::monotonicNs() + static_cast<std::int64_t>(duration_s * 1e9)
                       : INT64_MAX;
    while (g_stop == 0 && bimanual::hal::monotonicNs() < end_ns) {
      dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
      for (auto& r : recorders) drain(*r);
    }
    for (auto& r : recorders) {
      drain(*r);
      std::fclose(r->file);
      std::cout << "recorded " << r->name << " " << r->rows << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bimanual_record: " << e.what() << "\n";
    return 2;
  }
}

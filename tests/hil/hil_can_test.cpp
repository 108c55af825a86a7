// HIL over a real SocketCAN vcan0 (inside the UML guest, see run_in_uml.sh): CanArm / CanHaptic
// at 1 kHz against the bimanual_can_emulator process, with and without injected faults, and
// frames written by can-utils' cansend decoded by the driver.
// Asserts loss, order, integrity and fault reactions; never timing (the guest jitters by ms).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bimanual/hal/can/device/device.hpp"
#include "bimanual/hal/can/host/can_arm.hpp"
#include "bimanual/hal/can/host/can_haptic.hpp"
#include "bimanual/hal/can/transport/socketcan_transport.hpp"
#include "bimanual/hal/clock.hpp"
#include "temp_dir.hpp"

extern char** environ;

namespace bimanual::hal::can {
namespace {

const char* kIf = "vcan0";
// The guest shares a loaded VM whose multi-ms stalls can delay an answer past 3 cycles without
// losing it. Tests about other properties (loss, integrity, rejection, stalls) use this wide
// missing-cycle threshold; the default 3-cycle reaction is asserted by the drop-burst, silent and
// bus-off tests.
constexpr int kWideThreshold = 50;

int hilSeconds() {
  const char* s = std::getenv("BIMANUAL_HIL_SECONDS");
  return s != nullptr && std::atoi(s) > 0 ? std::atoi(s) : 5;
}

// The emulator as a child process; stops it and collects its summary line.
class Emulator {
 public:
  explicit Emulator(std::vector<std::string> args)
      : dir_("hil_emulator"), ready_(dir_.file("ready")), out_(dir_.file("out")) {
    args.insert(args.begin(), {BIMANUAL_CAN_EMULATOR, "--interface", kIf, "--ready-file", ready_,
                               "--rt-priority", "60"});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
    for (int i = 0; i < 500 && pid_ > 0; ++i) {
      if (std::ifstream(ready_).good()) return;
      ::usleep(10000);
    }
  }
  ~Emulator() { stop(); }
  bool running() const { return pid_ > 0 && std::ifstream(ready_).good(); }
  // Stops the emulator; returns its summary line.
  std::string stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      pid_ = -1;
      std::ifstream in(out_);
      std::getline(in, summary_);
    }
    return summary_;
  }
  std::uint64_t field(const std::string& key) {
    stop();
    const auto p = summary_.find(" " + key + "=");
    if (p == std::string::npos) return ~0ull;
    return std::strtoull(summary_.c_str() + p + key.size() + 2, nullptr, 10);
  }

 private:
  test::TempDir dir_;  // the emulator's ready file and output, removed with the emulator
  std::string ready_, out_;
  pid_t pid_ = -1;
  std::string summary_;
};

// A 1 kHz loop on CLOCK_MONOTONIC absolute deadlines (as the firmware runs it).
struct LoopStats {
  int cycles = 0, ok = 0, stale = 0, not_ready = 0, fault = 0;
  int first_fault = -1;
  int consecutive_bad_before_fault = 0;
  std::uint64_t overruns = 0;
};

template <class ReadFn, class WriteFn>
LoopStats runLoop(int cycles, ReadFn read, WriteFn write) {
  LoopStats st;
  std::int64_t next_ns = monotonicNs();
  int bad_run = 0;
  for (int k = 0; k < cycles; ++k) {
    const Status s = read(k);
    ++st.cycles;
    switch (s.code()) {
      case StatusCode::kOk:
        ++st.ok;
        bad_run = 0;
        break;
      case StatusCode::kStale:
        ++st.stale;
        ++bad_run;
        break;
      case StatusCode::kNotReady:
        ++st.not_ready;
        ++bad_run;
        break;
      case StatusCode::kFault:
        if (st.first_fault < 0) {
          st.first_fault = k;
          st.consecutive_bad_before_fault = bad_run + 1;
        }
        ++st.fault;
        break;
      default:
        ADD_FAILURE() << "unexpected read status " << toString(s.code()) << " at " << k;
    }
    write(k);
    next_ns += 1000000;
    sleepUntilNs(next_ns);
    const std::int64_t now_ns = monotonicNs();
    if (now_ns - next_ns > 10000000) {  // a VM stall (> 10 ms late): resynchronise, not burst
      next_ns = now_ns;
      ++st.overruns;
    }
  }
  return st;
}

struct ArmHost {
  explicit ArmHost(int max_missing = 3, int start_timeout_ms = 2000) {
    EXPECT_TRUE(tp.open(armHostSocketConfig(kIf, 1)).ok()) << "vcan0 must exist (run in UML)";
    CanArmConfig c;
    c.node = 1;
    c.max_missing_cycles = max_missing;
    c.name = "hil_arm";
    c.start_timeout_ms = start_timeout_ms;
    arm = std::make_unique<CanArm>(tp, c);
    EXPECT_TRUE(arm->open().ok());
    EXPECT_TRUE(arm->configure().ok());
    EXPECT_TRUE(arm->start().ok());
  }
  ArmCommand command(int k) const {
    ArmCommand c;
    for (int i = 0; i < 7; ++i) c.tau_d[i] = 0.5 * std::sin(0.003 * k + i);
    return c;
  }
  LoopStats run(int cycles, std::function<void(int)> each = nullptr) {
    return runLoop(
        cycles, [&](int) { return arm->read(state); },
        [&](int k) {
          const ArmCommand c = command(k);
          (void)arm->write(c);
          if (each) each(k);
        });
  }
  SocketCanTransport tp;
  std::unique_ptr<CanArm> arm;
  ArmState state;
};

void printStats(const char* what, const LoopStats& s, const CanLinkCounters& c) {
  std::printf(
      "[hil] %s: cycles=%d ok=%d stale=%d not_ready=%d fault_reads=%d first_fault=%d overruns=%llu "
      "states=%llu lost=%llu corrupt_rejected=%llu dup=%llu ooo=%llu foreign=%llu err_frames=%llu "
      "budget_exhausted=%llu\n",
      what, s.cycles, s.ok, s.stale, s.not_ready, s.fault, s.first_fault,
      static_cast<unsigned long long>(s.overruns),
      static_cast<unsigned long long>(c.states_completed),
      static_cast<unsigned long long>(c.lost_frames),
      static_cast<unsigned long long>(c.rejectedCorrupt()),
      static_cast<unsigned long long>(c.duplicates),
      static_cast<unsigned long long>(c.out_of_order),
      static_cast<unsigned long long>(c.rejected_id),
      static_cast<unsigned long long>(c.error_frames),
      static_cast<unsigned long long>(c.rx_budget_exhausted));
}

// The controller loop runs SCHED_FIFO below the emulator, as a firmware on an RT kernel would.
class RtEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    sched_param sp{};
    sp.sched_priority = 40;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::printf("[hil] warning: SCHED_FIFO not permitted; timing is best effort\n");
  }
};
const auto* const kRtEnv = ::testing::AddGlobalTestEnvironment(new RtEnvironment);

TEST(HilCan, ArmNoFaultAt1kHzLosesNoFrameAndDecodesState) {
  Emulator emu({"--device", "arm"});
  ASSERT_TRUE(emu.running());
  ArmHost host(kWideThreshold);
  DoubleIntegratorArm mirror;  // the emulator's plant, stepped here with the same commands
  ArmCommandMsg idle;
  mirror.step(idle, 1e-3);  // start()'s idle command
  const int cycles = hilSeconds() * 1000;
  const LoopStats s = host.run(cycles, [&](int k) {
    ArmCommandMsg m;
    m.mode = ArmCommandMode::kTorque;
    const ArmCommand c = host.command(k);
    for (int i = 0; i < 7; ++i)
      m.tau[i] = std::nearbyint(c.tau_d[i] / scale::kJointTorque) * scale::kJointTorque;
    mirror.step(m, 1e-3);
  });
  ::usleep(50000);
  const Status last = host.arm->read(host.state);
  const CanLinkCounters& c = host.arm->counters();
  printStats("arm no-fault", s, c);
  ASSERT_TRUE(last.ok()) << "reply to the last command: " << last.reason();
  EXPECT_EQ(s.fault, 0);
  EXPECT_EQ(c.lost_frames, 0u);
  EXPECT_EQ(c.rejectedCorrupt(), 0u);
  EXPECT_EQ(c.duplicates + c.out_of_order, 0u);
  EXPECT_EQ(c.states_completed, static_cast<std::uint64_t>(cycles) + 1) << "one sample per command";
  EXPECT_EQ(emu.field("commands_lost"), 0u);
  EXPECT_EQ(emu.field("commands_accepted"), static_cast<std::uint64_t>(cycles) + 1);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(host.state.q[i], mirror.q[i], 2e-6) << "joint " << i;
    EXPECT_NEAR(host.state.dq[i], mirror.dq[i], 2e-6) << "joint " << i;
  }
  std::printf("[hil] arm no-fault: %d cycles, %llu state samples (%llu frames), 0 lost\n", cycles,
              static_cast<unsigned long long>(c.states_completed),
              static_cast<unsigned long long>(c.frames_accepted));
}

// The guest (user-mode Linux, HZ=100) on a loaded VM sometimes stalls for longer than the 3-cycle
// fault threshold before anything is injected. Such a run says nothing about the reaction under
// test, so it is repeated with a fresh emulator (at most kAttempts = 5 attempts); every spurious
// fault is printed, and a spurious fault on every attempt fails the test.
constexpr int kAttempts = 5;

struct ArmRun {
  std::unique_ptr<Emulator> emu;
  std::unique_ptr<ArmHost> host;
  LoopStats stats;
};

ArmRun runArmWithoutSpuriousFault(const std::vector<std::string>& args, int cycles,
                                  int injection_cycle) {
  ArmRun r;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    r.emu = std::make_unique<Emulator>(args);
    r.host = std::make_unique<ArmHost>();
    if (!r.emu->running()) break;
    r.stats = r.host->run(cycles);
    if (r.stats.first_fault < 0 || r.stats.first_fault >= injection_cycle) break;
    std::printf(
        "[hil] attempt %d: spurious fault at cycle %d before the injection at %d "
        "(guest stall); repeating\n",
        attempt, r.stats.first_fault, injection_cycle);
  }
  return r;
}

TEST(HilCan, ArmDropBurstLatchesWithinConfiguredCyclesUntilReset) {
  ArmRun r = runArmWithoutSpuriousFault({"--device", "arm", "--drop-burst", "500:20"}, 1500, 500);
  ASSERT_TRUE(r.emu->running());
  const LoopStats& s = r.stats;
  printStats("arm drop-burst", s, r.host->arm->counters());
  ASSERT_GE(s.first_fault, 0) << "a 20-cycle burst must latch the fault";
  EXPECT_EQ(s.consecutive_bad_before_fault, 3) << "fault on the 3rd missing cycle";
  EXPECT_GE(s.first_fault, 500);
  EXPECT_LE(s.first_fault, 520);
  EXPECT_EQ(s.fault, 1500 - s.first_fault) << "latched after the burst ended";
  // Recovery by explicit reset. A guest stall right after the reset can latch a new (real,
  // timing) fault before the link settles; the reset is then repeated, at most kAttempts times, and
  // each extra attempt is printed.
  LoopStats after;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    ASSERT_TRUE(r.host->arm->reset().ok());
    after = r.host->run(300);
    if (after.fault == 0) break;
    std::printf("[hil] reset attempt %d: fault again after %d cycles (guest stall); repeating\n",
                attempt, after.first_fault);
  }
  EXPECT_EQ(after.fault, 0) << "explicit reset recovers";
  EXPECT_GT(after.ok, 290);
}

TEST(HilCan, ArmCorruptFramesRejectedAndCounted) {
  Emulator emu({"--device", "arm", "--corrupt", "300:200:4"});
  ASSERT_TRUE(emu.running());
  ArmHost host(kWideThreshold);
  const LoopStats s = host.run(1000);
  const CanLinkCounters& c = host.arm->counters();
  printStats("arm corrupt", s, c);
  const std::uint64_t corrupted = emu.field("corrupted");
  EXPECT_EQ(corrupted, 100u);
  EXPECT_EQ(c.rejectedCorrupt(), corrupted) << "every corrupted frame rejected and counted";
  EXPECT_EQ(s.fault, 0) << "every other cycle survives: below the missing threshold";
  EXPECT_EQ(c.lost_frames, corrupted);
}

TEST(HilCan, ArmDuplicateAndReorderNeverUsed) {
  Emulator emu({"--device", "arm", "--duplicate", "200:100", "--reorder", "500:100"});
  ASSERT_TRUE(emu.running());
  ArmHost host(kWideThreshold);
  std::uint64_t last = 0;
  bool monotonic = true;
  const LoopStats s = runLoop(
      1000,
      [&](int) {
        const Status st = host.arm->read(host.state);
        if (st.ok()) {
          monotonic = monotonic && host.state.sequence > last;
          last = host.state.sequence;
        }
        return st;
      },
      [&](int k) { (void)host.arm->write(host.command(k)); });
  const CanLinkCounters& c = host.arm->counters();
  printStats("arm duplicate+reorder", s, c);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(c.duplicates, 200u);
  EXPECT_GT(c.out_of_order, 0u);
  EXPECT_EQ(s.fault, 0);
}

TEST(HilCan, ArmBabbleDoesNotStallTheLoop) {
  // Junk on our own state identifier reaches user space (worst case), 10 frames per cycle.
  Emulator emu({"--device", "arm", "--babble", "100:800:10:0x111"});
  ASSERT_TRUE(emu.running());
  ArmHost host(kWideThreshold);
  const LoopStats s = host.run(1000);
  const CanLinkCounters& c = host.arm->counters();
  printStats("arm babble", s, c);
  EXPECT_EQ(s.cycles, 1000) << "loop completed: never stalled";
  const std::uint64_t babbled = emu.field("babbled");
  EXPECT_GT(babbled, 7000u);
  EXPECT_GE(c.rejected_checksum, babbled * 9 / 10) << "junk rejected, never used";
  EXPECT_EQ(c.duplicates + c.out_of_order, 0u);
  EXPECT_GE(c.states_completed, 900u) << "real state still gets through the flood";
  if (s.fault > 0) {
    EXPECT_NE(std::string(host.arm->faultReason()).find("missing"), std::string::npos);
  }
}

TEST(HilCan, ArmSilentDeviceLatchesFault) {
  ArmRun r = runArmWithoutSpuriousFault({"--device", "arm", "--silent-from", "300"}, 600, 300);
  ASSERT_TRUE(r.emu->running());
  const LoopStats& s = r.stats;
  printStats("arm silent", s, r.host->arm->counters());
  ASSERT_GE(s.first_fault, 300);
  EXPECT_LE(s.first_fault, 310);
  EXPECT_EQ(s.consecutive_bad_before_fault, 3);
  EXPECT_EQ(s.fault, 600 - s.first_fault);
  EXPECT_NE(std::string(r.host->arm->faultReason()).find("missing"), std::string::npos);
}

TEST(HilCan, ArmBusOffErrorFrameLatchesFault) {
  ArmRun r = runArmWithoutSpuriousFault({"--device", "arm", "--bus-off-at", "300"}, 600, 299);
  ASSERT_TRUE(r.emu->running());
  const LoopStats& s = r.stats;
  printStats("arm bus-off", s, r.host->arm->counters());
  ASSERT_GE(s.first_fault, 299);
  EXPECT_LE(s.first_fault, 310);
  EXPECT_STREQ(r.host->arm->faultReason(), "can_arm: bus-off");
  EXPECT_EQ(r.host->arm->counters().bus_off, 1u);
  EXPECT_EQ(r.emu->field("bus_off_sent"), 1u);
}

TEST(HilCan, HapticNoFaultAt1kHz) {
  Emulator emu({"--device", "haptic"});
  ASSERT_TRUE(emu.running());
  SocketCanTransport tp;
  ASSERT_TRUE(tp.open(hapticHostSocketConfig(kIf, 1)).ok());
  CanHapticConfig hc;
  hc.start_timeout_ms = 2000;
  CanHaptic haptic(tp, hc);
  ASSERT_TRUE(haptic.open().ok() && haptic.configure().ok() && haptic.start().ok());
  HapticState st;
  HapticCommand cmd;
  cmd.enable = true;
  cmd.force = Eigen::Vector3d(0.5, 0.0, -0.25);
  const LoopStats s = runLoop(
      2000, [&](int) { return haptic.read(st); }, [&](int) { (void)haptic.write(cmd); });
  printStats("haptic no-fault", s, haptic.counters());
  EXPECT_EQ(s.fault, 0);
  EXPECT_EQ(haptic.counters().lost_frames, 0u);
  EXPECT_EQ(haptic.counters().rejectedCorrupt(), 0u);
  EXPECT_GT(st.linear_velocity.x(), 0.0);
  EXPECT_EQ(st.mode, HapticMode::kForce);
}

std::string cansendArg(const CanFrame& f) {
  char buf[8];
  std::string s;
  std::snprintf(buf, sizeof buf, "%03X##1", f.id);
  s = buf;
  for (int i = 0; i < f.len; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  return s;
}

TEST(HilCan, CansendFramesAreDecodedByTheDriver) {
  ArmHost host(3, 0);  // no emulator: nobody answers start()
  ArmStateKinematicsMsg k;
  k.sequence = 77;
  k.mode = ArmDeviceMode::kTorque;
  k.q = {0.1, -0.2, 0.3, -1.5, 0.4, 1.6, 0.7};
  ArmStateDynamicsMsg d;
  d.sequence = 77;
  d.mode = ArmDeviceMode::kTorque;
  d.tau_J = {1, 2, 3, 4, 5, 6, 7};
  d.wrench_F = {0.1, 0.2, 0.3, 1, 2, -3};
  CanFrame a, b;
  ASSERT_EQ(encode(k, 1, a), CodecStatus::kOk);
  ASSERT_EQ(encode(d, 1, b), CodecStatus::kOk);
  const std::string cmd = "cansend vcan0 " + cansendArg(a) + " && cansend vcan0 " + cansendArg(b);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ::usleep(20000);
  ASSERT_TRUE(host.arm->read(host.state).ok());
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(host.state.q[i], k.q[i], 1e-6);
    EXPECT_NEAR(host.state.tau_J[i], d.tau_J[i], 1e-4);
  }
  EXPECT_NEAR(host.state.F_ext_hand[5], -3.0, 1e-4);
  // A corrupted one written by cansend is rejected.
  CanFrame bad = a;
  bad.data[0] = 78;  // new sequence, stale CRC
  ASSERT_EQ(std::system(("cansend vcan0 " + cansendArg(bad)).c_str()), 0);
  ::usleep(20000);
  (void)host.arm->read(host.state);
  EXPECT_EQ(host.arm->counters().rejected_checksum, 1u);
}

}  // namespace
}  // namespace bimanual::hal::can

#include "bimanual/firmware/run/can_backend.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace bimanual::firmware {
namespace {

namespace can = hal::can;

constexpr const char* kArmNames[2] = {"can_arm_left", "can_arm_right"};
constexpr const char* kHapticNames[2] = {"can_sigma7_left", "can_sigma7_right"};

can::HubPort& addPort(CanBackend& b, int index, const std::string& ifname,
                      std::array<std::uint32_t, 2> ids, std::size_t id_count, const char* device) {
  hal::Status error;
  can::HubPort* p = b.hub->addPort(ifname.c_str(), ids.data(), id_count, &error);
  if (p == nullptr) {
    throw std::runtime_error(std::string(device) + ": " + error.reason() + " on " + ifname + " (" +
                             std::strerror(b.hub->lastErrno()) + ")");
  }
  b.ports[static_cast<std::size_t>(index)] = p;
  return *p;
}

template <class Device>
void startDevice(Device& d, const std::string& ifname) {
  if (const hal::Status s = d.open(); !s.ok())
    throw std::runtime_error(std::string(d.name()) + ": open: " + s.reason());
  if (const hal::Status s = d.configure(); !s.ok())
    throw std::runtime_error(std::string(d.name()) + ": configure: " + s.reason());
  if (const hal::Status s = d.start(); !s.ok()) {
    throw std::runtime_error(std::string(d.name()) + ": start on " + ifname + ": " + s.reason() +
                             " (is the device or bimanual_can_emulator running?)");
  }
}

}  // namespace

std::array<std::string, kCanDevices> parseCanInterfaces(const std::string& list) {
  std::vector<std::string> names;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = list.find(',', pos);
    names.push_back(list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (names.size() == 1) names.assign(kCanDevices, names[0]);
  if (names.size() != kCanDevices) {
    throw std::invalid_argument(
        "--interfaces needs 1 or 4 comma-separated names (left arm, right "
        "arm, left haptic, right haptic), got '" +
        list + "'");
  }
  std::array<std::string, kCanDevices> out;
  for (int i = 0; i < kCanDevices; ++i) {
    const std::string& n = names[static_cast<std::size_t>(i)];
    if (n.empty() || n.size() >= sizeof(can::SocketCanConfig{}.interface)) {
      throw std::invalid_argument("--interfaces: bad interface name '" + n + "'");
    }
    out[static_cast<std::size_t>(i)] = n;
  }
  return out;
}

LoopDevices CanBackend::devices() const {
  LoopDevices d;
  for (std::size_t i = 0; i < 2; ++i) {
    d.arms[i] = arms[i].get();
    d.haptics[i] = haptics[i].get();
  }
  return d;
}

std::vector<CanDeviceReport> CanBackend::reports() const {
  std::vector<CanDeviceReport> r;
  for (std::size_t i = 0; i < 2; ++i) {
    r.push_back({arms[i]->name(), interfaces[i], kCanNodes[i], arms[i]->counters(),
                 arms[i]->faultReason()});
  }
  for (std::size_t i = 0; i < 2; ++i) {
    r.push_back({haptics[i]->name(), interfaces[2 + i], kCanNodes[i], haptics[i]->counters(),
                 haptics[i]->faultReason()});
  }
  return r;
}

std::unique_ptr<CanBackend> makeCanBackend(const CanBackendOptions& o) {
  auto b = std::make_unique<CanBackend>();
  b->interfaces = o.interfaces;
  b->hub = std::make_unique<can::SocketCanHub>();
  if (const hal::Status s = b->hub->open(); !s.ok()) {
    throw std::runtime_error(std::string("can backend: ") + s.reason() + " (" +
                             std::strerror(b->hub->lastErrno()) + ")");
  }
  for (std::size_t i = 0; i < 2; ++i) {
    can::CanArmConfig c;
    c.node = kCanNodes[i];
    c.max_missing_cycles = o.max_missing_cycles;
    c.start_timeout_ms = o.start_timeout_ms;
    c.name = kArmNames[i];
    can::HubPort& p =
        addPort(*b, static_cast<int>(i), o.interfaces[i],
                {can::armStateKinematicsId(c.node), can::armStateDynamicsId(c.node)}, 2, c.name);
    b->arms[i] = std::make_unique<can::CanArm>(p, c);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    can::CanHapticConfig c;
    c.node = kCanNodes[i];
    c.max_missing_cycles = o.max_missing_cycles;
    c.start_timeout_ms = o.start_timeout_ms;
    c.name = kHapticNames[i];
    can::HubPort& p = addPort(*b, static_cast<int>(2 + i), o.interfaces[2 + i],
                              {can::hapticStateId(c.node), 0}, 1, c.name);
    b->haptics[i] = std::make_unique<can::CanHaptic>(p, c);
  }
  for (std::size_t i = 0; i < 2; ++i) startDevice(*b->arms[i], o.interfaces[i]);
  for (std::size_t i = 0; i < 2; ++i) startDevice(*b->haptics[i], o.interfaces[2 + i]);
  b->hub->setBatching(true);
  return b;
}

std::vector<CanLinkSummary> canLinkSummaries(const std::vector<CanDeviceReport>& reports) {
  std::vector<CanLinkSummary> out;
  for (const CanDeviceReport& r : reports) {
    CanLinkSummary c;
    c.device = r.name;
    c.interface = r.interface;
    c.node = r.node;
    c.commands_sent = r.link.commands_sent;
    c.states_received = r.link.states_completed;
    c.frames_accepted = r.link.frames_accepted;
    c.lost = r.link.lost_frames;
    c.late = r.link.stale_reads;
    c.corrupt = r.link.rejectedCorrupt();
    c.duplicates = r.link.duplicates;
    c.out_of_order = r.link.out_of_order;
    c.error_frames = r.link.error_frames;
    c.bus_off = r.link.bus_off;
    c.faults_latched = r.link.faults_latched;
    c.tx_failures = r.link.tx_failures;
    c.fault_reason = r.fault_reason;
    out.push_back(c);
  }
  return out;
}

}  // namespace bimanual::firmware

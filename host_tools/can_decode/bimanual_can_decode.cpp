// bimanual_can_decode: prints the project's CAN FD protocol frames from `candump -l` log files.
//
//   bimanual_can_decode [--summary] [--quiet] FILE|-...
//   bimanual_can_decode --example KIND [SEQ] [NODE]     (prints a valid frame in cansend syntax)
//
// Log lines look like `(1700000000.123456) vcan0 111##1<128 hex digits>` (CAN FD: '##', one flags
// nibble, data) or `(…) vcan0 123#0011…` (classic; `123#R` remote). Each frame is printed decoded
// (or with the reason it is rejected: bad checksum, length, range, ...). A malformed line is
// reported as FILE:LINE with what is wrong; the exit status is then 1 (2 for usage errors).
// KIND: arm_command, arm_state_kinematics, arm_state_dynamics, haptic_command, haptic_state.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/hal/can/codec/protocol.hpp"

namespace can = bimanual::hal::can;

namespace {

struct LogLine {
  std::string time, iface;
  can::CanFrame frame;
};

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Parses one candump -l line; returns "" or the reason it is malformed.
std::string parseLine(const std::string& line, LogLine& out) {
  std::size_t p = 0;
  auto skipSpace = [&] {
    while (p < line.size() && std::isspace(static_cast<unsigned char>(line[p]))) ++p;
  };
  skipSpace();
  if (p >= line.size() || line[p] != '(') return "expected '(' time stamp at the start";
  const std::size_t close = line.find(')', p);
  if (close == std::string::npos) return "time stamp has no closing ')'";
  out.time = line.substr(p + 1, close - p - 1);
  if (out.time.empty() || out.time.find_first_not_of("0123456789.") != std::string::npos)
    return "time stamp '" + out.time + "' is not seconds.microseconds";
  p = close + 1;
  skipSpace();
  const std::size_t iface_end = line.find_first_of(" \t", p);
  if (iface_end == std::string::npos) return "missing interface name or frame";
  out.iface = line.substr(p, iface_end - p);
  p = iface_end;
  skipSpace();
  std::size_t end = line.find_first_of(" \t\r", p);
  const std::string f = line.substr(p, end == std::string::npos ? std::string::npos : end - p);
  const std::size_t hash = f.find('#');
  if (hash == std::string::npos) return "frame '" + f + "' has no '#'";
  const std::string id = f.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return "identifier '" + id + "' is not 3 or 8 hex digits";
  std::uint32_t v = 0;
  for (char c : id) {
    const int h = hexValue(c);
    if (h < 0) return "identifier '" + id + "' is not hexadecimal";
    v = v * 16 + static_cast<std::uint32_t>(h);
  }
  out.frame = can::CanFrame{};
  if (id.size() == 8) {
    if ((v & 0x20000000u) != 0) {
      out.frame.flags = can::kFlagError;
      out.frame.id = v & 0x1FFFFFFFu;
    } else {
      out.frame.flags = can::kFlagExtended;
      out.frame.id = v & 0x1FFFFFFFu;
    }
  } else {
    if (v > 0x7FF) return "identifier '" + id + "' exceeds 11 bits";
    out.frame.id = v;
  }
  std::size_t d = hash + 1;
  std::size_t max_len = 8;
  if (d < f.size() && f[d] == '#') {
    if (d + 1 >= f.size()) return "CAN FD frame lacks the flags nibble after '##'";
    const int flags = hexValue(f[d + 1]);
    if (flags < 0) return "CAN FD flags nibble is not hexadecimal";
    out.frame.flags |= can::kFlagFd;
    if (flags & 1) out.frame.flags |= can::kFlagBrs;
    if (flags & 2) out.frame.flags |= can::kFlagEsi;
    d += 2;
    max_len = 64;
  } else if (d < f.size() && (f[d] == 'R' || f[d] == 'r')) {
    out.frame.flags |= can::kFlagRtr;
    return "";
  }
  const std::string hex = f.substr(d);
  std::string clean;  // cansend syntax allows '.' between bytes; candump -l never prints them
  for (char c : hex)
    if (c != '.') clean.push_back(c);
  if (clean.size() % 2 != 0) return "data has an odd number of hex digits";
  if (clean.size() / 2 > max_len)
    return "data has " + std::to_string(clean.size() / 2) + " bytes, more than " +
           std::to_string(max_len);
  if ((out.frame.flags & can::kFlagFd) != 0 &&
      !can::isValidFdLength(static_cast<unsigned>(clean.size() / 2)))
    return "CAN FD data length " + std::to_string(clean.size() / 2) + " is not a valid FD length";
  for (std::size_t i = 0; i < clean.size(); i += 2) {
    const int hi = hexValue(clean[i]), lo = hexValue(clean[i + 1]);
    if (hi < 0 || lo < 0) return "data '" + clean + "' is not hexadecimal";
    out.frame.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  out.frame.len = static_cast<std::uint8_t>(clean.size() / 2);
  return "";
}

template <std::size_t N>
std::string vec(const std::array<double, N>& v, int prec = 6) {
  std::string s = "[";
  char buf[32];
  for (std::size_t i = 0; i < N; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.*f", i ? "," : "", prec, v[i]);
    s += buf;
  }
  return s + "]";
}

// Decodes a frame; returns the printable text and whether it was one of ours and valid.
std::string describe(const can::CanFrame& f, can::MessageKind& kind, bool& valid) {
  valid = false;
  if (f.error()) {
    kind = can::MessageKind::kUnknown;
    char b[96];
    std::snprintf(b, sizeof b, "error_frame class=0x%08x%s", f.id,
                  (f.id & 0x40u) != 0 ? " (bus-off)" : "");
    return b;
  }
  std::uint8_t node = 0;
  kind = (f.flags & can::kFlagExtended) != 0 ? can::MessageKind::kUnknown
                                             : can::classifyId(f.id, &node);
  std::string head = std::string(can::toString(kind)) + " node=" + std::to_string(node);
  char b[128];
  can::CodecStatus s = can::CodecStatus::kOk;
  std::string body;
  switch (kind) {
    case can::MessageKind::kArmCommand: {
      can::ArmCommandMsg m;
      if ((s = can::decode(f, node, m)) == can::CodecStatus::kOk) {
        std::snprintf(b, sizeof b, " seq=%u mode=%u", m.sequence, static_cast<unsigned>(m.mode));
        body = b + std::string(" tau=") + vec(m.tau, 4);
      }
      break;
    }
    case can::MessageKind::kArmStateKinematics: {
      can::ArmStateKinematicsMsg m;
      if ((s = can::decode(f, node, m)) == can::CodecStatus::kOk) {
        std::snprintf(b, sizeof b, " seq=%u mode=%u", m.sequence, static_cast<unsigned>(m.mode));
        body = b + std::string(" q=") + vec(m.q) + " dq=" + vec(m.dq);
      }
      break;
    }
    case can::MessageKind::kArmStateDynamics: {
      can::ArmStateDynamicsMsg m;
      if ((s = can::decode(f, node, m)) == can::CodecStatus::kOk) {
        std::snprintf(b, sizeof b, " seq=%u mode=%u cmd_echo=%u status=0x%04x", m.sequence,
                      static_cast<unsigned>(m.mode), m.command_sequence_echo, m.status);
        body = b + std::string(" tau_J=") + vec(m.tau_J, 4) + " wrench=" + vec(m.wrench_F, 4);
      }
      break;
    }
    case can::MessageKind::kHapticCommand: {
      can::HapticCommandMsg m;
      if ((s = can::decode(f, node, m)) == can::CodecStatus::kOk) {
        std::snprintf(b, sizeof b, " seq=%u mode=%u grip=%.5f", m.sequence,
                      static_cast<unsigned>(m.mode), m.gripper_force);
        body = b + std::string(" force=") + vec(m.force, 5) + " torque=" + vec(m.torque, 6);
      }
      break;
    }
    case can::MessageKind::kHapticState: {
      can::HapticStateMsg m;
      if ((s = can::decode(f, node, m)) == can::CodecStatus::kOk) {
        std::snprintf(b, sizeof b, " seq=%u mode=%u grip=%.6f buttons=0x%02x status=0x%04x",
                      m.sequence, static_cast<unsigned>(m.mode), m.gripper_angle, m.buttons,
                      m.status);
        body = b + std::string(" pos=") + vec(m.position) + " quat=" + vec(m.quaternion, 8) +
               " v=" + vec(m.linear_velocity, 4) + " w=" + vec(m.angular_velocity, 3);
      }
      break;
    }
    case can::MessageKind::kUnknown:
      std::snprintf(b, sizeof b, "foreign id=0x%03x len=%u", f.id, f.len);
      return b;
  }
  if (s != can::CodecStatus::kOk) return head + " REJECTED " + can::toString(s);
  valid = true;
  return head + body;
}

constexpr const char* kUsage =
    "usage: bimanual_can_decode [--summary] [--quiet] FILE|-...\n"
    "       bimanual_can_decode --example KIND [SEQ] [NODE]\n"
    "  FILE|-     candump -l logs to decode (-: standard input)\n"
    "  --summary  a last line with the count of each kind of frame\n"
    "  --quiet    no line per frame\n"
    "  --example  print a valid frame in cansend syntax: KIND arm_command,\n"
    "             arm_state_kinematics, arm_state_dynamics, haptic_command or haptic_state;\n"
    "             SEQ 0..65535 (default 1), NODE 0..15 (default 1)\n";

// Prints a valid frame of `kind`; exit status 0. Throws std::invalid_argument for an unknown kind.
int example(const std::string& kind, std::uint16_t seq, std::uint8_t node) {
  can::CanFrame f;
  can::CodecStatus s = can::CodecStatus::kInvalidInput;
  if (kind == "arm_command") {
    can::ArmCommandMsg m;
    m.sequence = seq;
    m.mode = can::ArmCommandMode::kTorque;
    m.tau = {1.5, -2.25, 0.5, 0, 0.125, -0.125, 0.0625};
    s = can::encode(m, node, f);
  } else if (kind == "arm_state_kinematics") {
    can::ArmStateKinematicsMsg m;
    m.sequence = seq;
    m.mode = can::ArmDeviceMode::kTorque;
    m.q = {0.1, -0.785398, 0.2, -2.356194, 0.3, 1.570796, 0.785398};
    m.dq = {0.01, -0.02, 0.03, -0.04, 0.05, -0.06, 0.07};
    s = can::encode(m, node, f);
  } else if (kind == "arm_state_dynamics") {
    can::ArmStateDynamicsMsg m;
    m.sequence = seq;
    m.mode = can::ArmDeviceMode::kTorque;
    m.tau_J = {1.5, -2.25, 0.5, 0, 0.125, -0.125, 0.0625};
    m.wrench_F = {0.1, -0.2, 0.3, 1.0, -2.0, -15.0};
    m.command_sequence_echo = seq;
    s = can::encode(m, node, f);
  } else if (kind == "haptic_command") {
    can::HapticCommandMsg m;
    m.sequence = seq;
    m.mode = can::HapticCommandMode::kForce;
    m.force = {1.0, -2.0, 3.0};
    m.torque = {0.01, 0.02, -0.03};
    m.gripper_force = 2.5;
    s = can::encode(m, node, f);
  } else if (kind == "haptic_state") {
    can::HapticStateMsg m;
    m.sequence = seq;
    m.mode = can::HapticDeviceMode::kForce;
    m.position = {0.01, -0.02, 0.03};
    m.quaternion = {std::cos(0.25), 0.0, 0.0, std::sin(0.25)};
    m.gripper_angle = 0.2;
    m.buttons = 1;
    s = can::encode(m, node, f);
  } else {
    throw std::invalid_argument("--example: unknown KIND '" + kind + "'");
  }
  if (s != can::CodecStatus::kOk) return 1;
  std::printf("%03X##%X", f.id, (f.flags & can::kFlagBrs) ? 1 : 0);
  for (int k = 0; k < f.len; ++k) std::printf("%02X", f.data[k]);
  std::printf("\n");
  return 0;
}

[[noreturn]] void usage(const std::string& error) {
  if (error.empty()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  std::fprintf(stderr, "bimanual_can_decode: %s\n%s", error.c_str(), kUsage);
  std::exit(2);
}

// --example KIND [SEQ] [NODE]: the bare arguments are SEQ and NODE. Throws std::invalid_argument.
int runExample(const bimanual::cli::Args& args) {
  if (args.has("--summary") || args.has("--quiet")) {
    throw std::invalid_argument("--summary and --quiet are for decoding logs, not --example");
  }
  const auto& rest = args.positional();
  if (rest.size() > 2) throw std::invalid_argument("--example takes KIND [SEQ] [NODE], no more");
  const auto seq = static_cast<std::uint16_t>(
      rest.size() > 0 ? bimanual::cli::integer("SEQ", rest[0], 0, 65535) : 1);
  const auto node = static_cast<std::uint8_t>(
      rest.size() > 1 ? bimanual::cli::integer("NODE", rest[1], 0, can::kMaxNodeId) : 1);
  return example(args.value("--example"), seq, node);
}

struct Tally {
  std::map<std::string, std::uint64_t> counts;
  int malformed = 0;
};

// Decodes one log (`name` for the messages), printing each frame unless quiet.
void decode(const std::string& name, std::istream& in, bool quiet, Tally& tally) {
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    LogLine l;
    const std::string err = parseLine(line, l);
    if (!err.empty()) {
      std::fprintf(stderr, "%s:%zu: malformed candump line: %s\n", name.c_str(), n, err.c_str());
      ++tally.malformed;
      continue;
    }
    can::MessageKind kind;
    bool valid = false;
    const std::string text = describe(l.frame, kind, valid);
    ++tally.counts[std::string(can::toString(kind)) +
                   (valid ? "" : (kind == can::MessageKind::kUnknown ? "" : "_rejected"))];
    ++tally.counts["frames"];
    if (!quiet) std::printf("(%s) %s %s\n", l.time.c_str(), l.iface.c_str(), text.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> inputs;
  bool summary = false, quiet = false;
  try {
    const bimanual::cli::Args args(argc, argv,
                                   {{"--summary", false}, {"--quiet", false}, {"--example", true}},
                                   /*takes_positional=*/true);
    if (args.help()) usage("");
    if (args.has("--example")) return runExample(args);
    summary = args.has("--summary");
    quiet = args.has("--quiet");
    inputs = args.positional();
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  if (inputs.empty()) usage("no input (give FILE or -)");
  Tally tally;
  for (const std::string& name : inputs) {
    std::ifstream file;
    if (name != "-") {
      file.open(name);
      if (!file) {
        std::fprintf(stderr, "bimanual_can_decode: cannot open '%s'\n", name.c_str());
        return 2;
      }
    }
    decode(name, name == "-" ? std::cin : file, quiet, tally);
  }
  if (summary) {
    std::printf("summary");
    for (const auto& [k, v] : tally.counts)
      std::printf(" %s=%llu", k.c_str(), static_cast<unsigned long long>(v));
    std::printf(" malformed_lines=%d\n", tally.malformed);
  }
  return tally.malformed == 0 ? 0 : 1;
}

// Parsers and evaluators for the operator scripts (formats: docs/sim_scripts.md).
#include "bimanual/sim_hal/world/script.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Line {
  int number = 0;
  std::vector<std::string> tokens;
};

std::vector<Line> tokenize(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw.erase(hash);
    std::istringstream words(raw);
    Line line{number, {}};
    std::string w;
    while (words >> w) line.tokens.push_back(w);
    if (!line.tokens.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

// The whole file; throws "<path>: cannot open <what>".
std::string readFile(const std::string& path, const char* what) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open " + what);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Error context: throws std::runtime_error "source:line N: what".
struct Ctx {
  const std::string& source;
  int line;
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source + ":line " + std::to_string(line) + ": " + what);
  }
};

bool parseNumber(const std::string& tok, double& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && std::isfinite(out);
}

// A numeric field of a script line and the magnitude it may have: a script is written by hand,
// and a value beyond these is a typo that would otherwise reach the simulation as a 1e308 m pose.
struct Field {
  const char* name;
  double max_abs;
  const char* unit;
};

// Parses tokens[first, first+n) as finite numbers within their fields' bounds; the message names
// the field.
void parseNumbers(const Line& l, std::size_t first, std::size_t n, const Field* fields, double* out,
                  const Ctx& ctx) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& tok = l.tokens[first + i];
    const Field& f = fields[i];
    if (!parseNumber(tok, out[i])) {
      ctx.fail(std::string("field '") + f.name + "' is not a finite number: '" + tok + "'");
    }
    if (std::abs(out[i]) > f.max_abs) {
      std::ostringstream os;
      os << "field '" << f.name << "' must be within +-" << f.max_abs << " " << f.unit << ", got '"
         << tok << "'";
      ctx.fail(os.str());
    }
  }
}

constexpr double kUnbounded = std::numeric_limits<double>::max();

// The longest script: bimanual_fw's longest run (--duration).
constexpr double kMaxScriptTime = 86400.0;  // s
// Keyframes of one device closer than this (but not at the same time) would make a pose
// segment's velocity arbitrarily large: a step is written as two keyframes at the same time.
constexpr double kMinKeyframeGap = 1e-3;  // s

double parseTime(const Line& l, const Ctx& ctx) {
  double t = 0.0;
  if (!parseNumber(l.tokens[0], t) || t < 0.0 || t > kMaxScriptTime) {
    ctx.fail("time '" + l.tokens[0] + "' is not a number in [0, 86400] (s)");
  }
  return t;
}

// Refuses a keyframe at t after one at `last` (< 0: none) of the same device or operator.
void checkGap(double last, double t, const Line& l, const Ctx& ctx) {
  if (t < last) ctx.fail("time " + l.tokens[0] + " is earlier than the previous keyframe's");
  // 1e-9 s of slack: "1.000" then "1.001" is 1 ms apart although its doubles differ by less.
  if (t > last && t - last < kMinKeyframeGap - 1e-9 && last >= 0.0) {
    ctx.fail("keyframes less than 1 ms apart (write a step as two keyframes at the same time)");
  }
}

bool parseDevice(const std::string& tok, int& dev) {
  if (tok == "left" || tok == "0") {
    dev = 0;
    return true;
  }
  if (tok == "right" || tok == "1") {
    dev = 1;
    return true;
  }
  return false;
}

std::string joinUsage(const char* usage) { return std::string("expected '") + usage + "'"; }

const double kGripperMax = hal::HapticLimits{}.gripper_max_angle;

double clampGripper(double g) { return std::clamp(g, 0.0, kGripperMax); }

using RKind = RemoteOperatorScript::Kind;
using RFrame = RemoteOperatorScript::Keyframe;

// Hand motion on the segment that starts at keyframe k (frames[k].pose = start pose).
HandSample evalSegment(const std::vector<RFrame>& f, std::size_t k, double t) {
  HandSample s;
  const RFrame& a = f[k];
  const double tau = std::max(0.0, t - a.t);
  if (a.kind == RKind::kTwist) {
    s.pose.position = a.pose.position + a.v * tau;
    s.pose.rotation = lie::so3Exp(a.w * tau) * a.pose.rotation;
    s.pose.gripper = clampGripper(a.pose.gripper + a.gripper_rate * tau);
    s.linear_velocity = a.v;
    s.angular_velocity = a.w;
    s.gripper_rate = a.gripper_rate;
    return s;
  }
  if (k + 1 < f.size() && f[k + 1].kind == RKind::kPose && f[k + 1].t > a.t) {
    const RFrame& b = f[k + 1];
    const double T = b.t - a.t;
    const double u = std::clamp(tau / T, 0.0, 1.0);
    s.pose.position = a.pose.position + u * (b.pose.position - a.pose.position);
    const Eigen::Quaterniond qa(a.pose.rotation), qb(b.pose.rotation);
    s.pose.rotation = qa.slerp(u, qb).toRotationMatrix();
    s.pose.gripper = a.pose.gripper + u * (b.pose.gripper - a.pose.gripper);
    if (tau < T) {
      s.linear_velocity = (b.pose.position - a.pose.position) / T;
      s.angular_velocity = lie::so3Log(b.pose.rotation * a.pose.rotation.transpose()) / T;
      s.gripper_rate = (b.pose.gripper - a.pose.gripper) / T;
    }
    return s;
  }
  s.pose = a.pose;
  return s;
}

}  // namespace

// ---------------------------------------------------------------- remote operator

RemoteOperatorScript RemoteOperatorScript::parse(const std::string& text,
                                                 const std::string& source) {
  RemoteOperatorScript s;
  std::array<double, kNumDevices> last_t{-1.0, -1.0};
  double last_mode_t = -1.0;
  for (const Line& l : tokenize(text)) {
    const Ctx ctx{source, l.number};
    if (l.tokens.size() < 2) {
      ctx.fail("expected '<time> <command> ...', got '" + l.tokens[0] + "'");
    }
    const double t = parseTime(l, ctx);
    const std::string& cmd = l.tokens[1];
    s.duration_ = std::max(s.duration_, t);
    if (cmd == "mode") {
      if (l.tokens.size() != 3) {
        ctx.fail(joinUsage("<time> mode <name>"));
      }
      if (t < last_mode_t) {
        ctx.fail("mode event time goes backwards");
      }
      last_mode_t = t;
      s.modes_.push_back(ModeEvent{t, l.tokens[2], l.number});
      continue;
    }
    if (cmd != "pose" && cmd != "twist" && cmd != "hold" && cmd != "button") {
      ctx.fail("unknown command '" + cmd + "' (pose, twist, hold, button, mode)");
    }
    int dev = 0;
    if (l.tokens.size() < 3 || !parseDevice(l.tokens[2], dev)) {
      ctx.fail("command '" + cmd + "' needs a device 'left' or 'right' as 3rd field");
    }
    if (cmd == "button") {
      if (l.tokens.size() != 5 || (l.tokens[4] != "down" && l.tokens[4] != "up")) {
        ctx.fail(joinUsage("<time> button <left|right> <user|clutch> <down|up>"));
      }
      std::uint32_t mask = 0;
      if (l.tokens[3] == "user") {
        mask = hal::kButtonUser;
      } else if (l.tokens[3] == "clutch") {
        mask = hal::kButtonClutch;
      } else {
        ctx.fail("unknown button '" + l.tokens[3] + "' (user, clutch)");
      }
      auto& ev = s.buttons_[dev];
      if (!ev.empty() && t < ev.back().t) {
        ctx.fail("button event time goes backwards for this device");
      }
      ev.push_back(ButtonEvent{t, mask, l.tokens[4] == "down"});
      continue;
    }
    checkGap(last_t[dev], t, l, ctx);
    last_t[dev] = t;
    Keyframe k;
    k.t = t;
    k.line = l.number;
    auto& frames = s.frames_[dev];
    if (cmd == "pose") {
      static const Field fields[] = {{"x", 1.0, "m"},
                                     {"y", 1.0, "m"},
                                     {"z", 1.0, "m"},
                                     {"roll", 10.0, "rad"},
                                     {"pitch", 10.0, "rad"},
                                     {"yaw", 10.0, "rad"},
                                     {"gripper", kUnbounded, "rad"}};  // checked below
      if (l.tokens.size() != 9 && l.tokens.size() != 10) {
        ctx.fail(joinUsage("<time> pose <dev> x y z roll pitch yaw [gripper]"));
      }
      double v[7] = {0, 0, 0, 0, 0, 0, 0};
      parseNumbers(l, 3, l.tokens.size() - 3, fields, v, ctx);
      if (v[6] < 0.0 || v[6] > kGripperMax) {
        ctx.fail("gripper angle must be within [0, 0.5236] rad");
      }
      if (!frames.empty() && frames.back().kind == Kind::kTwist) {
        ctx.fail("a pose may not directly follow a twist (line " +
                 std::to_string(frames.back().line) + "); end the twist with 'hold' first");
      }
      k.kind = Kind::kPose;
      k.pose.position = Vector3d(v[0], v[1], v[2]);
      k.pose.rotation = rotationFromRpy(v[3], v[4], v[5]);
      k.pose.gripper = v[6];
    } else if (cmd == "twist") {
      static const Field fields[] = {{"vx", 10.0, "m/s"},
                                     {"vy", 10.0, "m/s"},
                                     {"vz", 10.0, "m/s"},
                                     {"wx", 100.0, "rad/s"},
                                     {"wy", 100.0, "rad/s"},
                                     {"wz", 100.0, "rad/s"},
                                     {"gripper_rate", 100.0, "rad/s"}};
      if (l.tokens.size() != 9 && l.tokens.size() != 10) {
        ctx.fail(joinUsage("<time> twist <dev> vx vy vz wx wy wz [gripper_rate]"));
      }
      double v[7] = {0, 0, 0, 0, 0, 0, 0};
      parseNumbers(l, 3, l.tokens.size() - 3, fields, v, ctx);
      k.kind = Kind::kTwist;
      k.v = Vector3d(v[0], v[1], v[2]);
      k.w = Vector3d(v[3], v[4], v[5]);
      k.gripper_rate = v[6];
    } else {  // hold
      if (l.tokens.size() != 3) {
        ctx.fail(joinUsage("<time> hold <dev>"));
      }
      k.kind = Kind::kHold;
    }
    // Start pose of twist/hold segments: where the previous segment has brought the hand.
    if (k.kind != Kind::kPose && !frames.empty()) {
      k.pose = evalSegment(frames, frames.size() - 1, t).pose;
    }
    frames.push_back(k);
  }
  return s;
}

RemoteOperatorScript RemoteOperatorScript::load(const std::string& path) {
  return parse(readFile(path, "remote operator script"), path);
}

HandSample RemoteOperatorScript::at(int dev, double t) const noexcept {
  HandSample s;
  if (dev < 0 || dev >= kNumDevices) return s;
  const auto& f = frames_[dev];
  if (!f.empty()) {
    auto it = std::upper_bound(f.begin(), f.end(), t,
                               [](double tt, const Keyframe& k) { return tt < k.t; });
    if (it == f.begin()) {
      s.pose = f.front().pose;  // before the first keyframe: hold its pose
    } else {
      s = evalSegment(f, static_cast<std::size_t>(it - f.begin() - 1), t);
    }
  }
  std::uint32_t buttons = 0;
  for (const ButtonEvent& e : buttons_[dev]) {
    if (e.t > t) break;
    buttons = e.down ? (buttons | e.mask) : (buttons & ~e.mask);
  }
  s.buttons = buttons;
  return s;
}

const char* RemoteOperatorScript::modeAt(double t) const noexcept {
  const char* m = nullptr;
  for (const ModeEvent& e : modes_) {
    if (e.t > t) break;
    m = e.mode.c_str();
  }
  return m;
}

int RemoteOperatorScript::modeEventsUpTo(double t) const noexcept {
  int n = 0;
  for (const ModeEvent& e : modes_) {
    if (e.t > t) break;
    ++n;
  }
  return n;
}

// ---------------------------------------------------------------- local operator

LocalOperatorScript LocalOperatorScript::parse(const std::string& text, const std::string& source) {
  LocalOperatorScript s;
  double last_t = -1.0;
  for (const Line& l : tokenize(text)) {
    const Ctx ctx{source, l.number};
    if (l.tokens.size() < 2) {
      ctx.fail("expected '<time> <command> ...', got '" + l.tokens[0] + "'");
    }
    const double t = parseTime(l, ctx);
    checkGap(last_t, t, l, ctx);
    last_t = t;
    Keyframe k;
    k.t = t;
    k.line = l.number;
    const std::string& cmd = l.tokens[1];
    if (cmd == "force") {
      static const Field fields[] = {{"fx", 1e4, "N"},   {"fy", 1e4, "N"},   {"fz", 1e4, "N"},
                                     {"tx", 1e3, "N*m"}, {"ty", 1e3, "N*m"}, {"tz", 1e3, "N*m"}};
      if (l.tokens.size() != 5 && l.tokens.size() != 8) {
        ctx.fail(joinUsage("<time> force fx fy fz [tx ty tz]"));
      }
      double v[6] = {0, 0, 0, 0, 0, 0};
      parseNumbers(l, 2, l.tokens.size() - 2, fields, v, ctx);
      k.kind = Kind::kForce;
      k.a = Vector3d(v[0], v[1], v[2]);
      k.b = Vector3d(v[3], v[4], v[5]);
    } else if (cmd == "spring") {
      static const Field fields[] = {{"x", 10.0, "m"},
                                     {"y", 10.0, "m"},
                                     {"z", 10.0, "m"},
                                     {"stiffness", 1e6, "N/m"},
                                     {"damping", 1e5, "N*s/m"}};
      if (l.tokens.size() != 7) {
        ctx.fail(joinUsage("<time> spring x y z stiffness damping"));
      }
      double v[5];
      parseNumbers(l, 2, 5, fields, v, ctx);
      if (v[3] < 0.0 || v[4] < 0.0) {
        ctx.fail("spring stiffness and damping must be >= 0");
      }
      k.kind = Kind::kSpring;
      k.a = Vector3d(v[0], v[1], v[2]);
      k.k = v[3];
      k.d = v[4];
    } else if (cmd == "off") {
      if (l.tokens.size() != 2) {
        ctx.fail(joinUsage("<time> off"));
      }
      k.kind = Kind::kOff;
    } else {
      ctx.fail("unknown command '" + cmd + "' (force, spring, off)");
    }
    s.frames_.push_back(k);
  }
  return s;
}

LocalOperatorScript LocalOperatorScript::load(const std::string& path) {
  return parse(readFile(path, "local operator script"), path);
}

ObjectAction LocalOperatorScript::at(double t) const noexcept {
  ObjectAction a;
  auto it = std::upper_bound(frames_.begin(), frames_.end(), t,
                             [](double tt, const Keyframe& k) { return tt < k.t; });
  if (it == frames_.begin()) return a;
  const Keyframe& k = *(it - 1);
  const Keyframe* next =
      (it != frames_.end() && it->kind == k.kind && it->t > k.t) ? &*it : nullptr;
  const double u = next ? (t - k.t) / (next->t - k.t) : 0.0;
  switch (k.kind) {
    case Kind::kOff:
      break;
    case Kind::kForce:
      a.force_W = next ? Vector3d(k.a + u * (next->a - k.a)) : k.a;
      a.torque_W = next ? Vector3d(k.b + u * (next->b - k.b)) : k.b;
      break;
    case Kind::kSpring:
      a.spring = true;
      a.target_W = next ? Vector3d(k.a + u * (next->a - k.a)) : k.a;
      a.target_velocity_W = next ? Vector3d((next->a - k.a) / (next->t - k.t)) : Vector3d::Zero();
      a.stiffness = next ? k.k + u * (next->k - k.k) : k.k;
      a.damping = next ? k.d + u * (next->d - k.d) : k.d;
      break;
  }
  return a;
}

}  // namespace bimanual::sim

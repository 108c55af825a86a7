// Operator scripts for the simulation: a remote operator moving the two haptic handles, and a
// local operator pushing (or pulling on a spring) the held object. Formats: docs/sim_scripts.md.
//
// Parsing is init-time (allocates, reads files). Evaluation (the `at` functions) is real-time
// safe: no allocation, binary search over preparsed keyframes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bimanual::sim {

inline constexpr int kNumDevices = 2;  // 0 = left, 1 = right

// Pose of the operator's hand holding a device, in the device frame D.
struct HandPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double gripper = 0.0;  // rad
};

// Hand motion at one instant: pose and its rate (the spring-damper's set point).
struct HandSample {
  HandPose pose;
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  double gripper_rate = 0.0;
  std::uint32_t buttons = 0;
};

class RemoteOperatorScript {
 public:
  enum class Kind : std::uint8_t { kPose, kTwist, kHold };
  struct Keyframe {
    double t = 0.0;
    Kind kind = Kind::kHold;
    HandPose pose;  // kPose: the waypoint; otherwise filled: pose at t
    Eigen::Vector3d v = Eigen::Vector3d::Zero();  // kTwist
    Eigen::Vector3d w = Eigen::Vector3d::Zero();  // kTwist
    double gripper_rate = 0.0;                    // kTwist
    int line = 0;
  };
  struct ButtonEvent {
    double t;
    std::uint32_t mask;
    bool down;
  };
  struct ModeEvent {
    double t;
    std::string mode;
    int line;
  };

  // Hand of device `dev` at time t (s). Real-time safe.
  HandSample at(int dev, double t) const noexcept;
  // Last mode requested at or before t, or nullptr. The pointer stays valid for the script's
  // lifetime. Real-time safe.
  const char* modeAt(double t) const noexcept;
  // Number of mode events at or before t (lets a consumer detect a new request).
  int modeEventsUpTo(double t) const noexcept;
  double duration() const noexcept { return duration_; }

  // Init-time: throw std::runtime_error "file:line N: what is wrong" (or "path: cannot open ...").
  static RemoteOperatorScript parse(const std::string& text, const std::string& source);
  static RemoteOperatorScript load(const std::string& path);

  const std::vector<Keyframe>& keyframes(int dev) const { return frames_[dev]; }

 private:
  std::array<std::vector<Keyframe>, kNumDevices> frames_;
  std::array<std::vector<ButtonEvent>, kNumDevices> buttons_;
  std::vector<ModeEvent> modes_;
  double duration_ = 0.0;
};

// Local operator acting on the object: a wrench profile or a spring to a moving target.
struct ObjectAction {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   // N, at the object's CoM
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();  // N*m
  bool spring = false;  // true: compute force from the spring below instead
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_velocity_W = Eigen::Vector3d::Zero();
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N*s/m
  // Spring force for an object CoM at p with velocity v (zero force when not a spring).
  Eigen::Vector3d springForce(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const noexcept {
    if (!spring) return force_W;
    return stiffness * (target_W - p) + damping * (target_velocity_W - v);
  }
};

class LocalOperatorScript {
 public:
  enum class Kind : std::uint8_t { kOff, kForce, kSpring };
  struct Keyframe {
    double t = 0.0;
    Kind kind = Kind::kOff;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();  // force or target
    Eigen::Vector3d b = Eigen::Vector3d::Zero();  // torque (force) / unused
    double k = 0.0, d = 0.0;                      // spring
    int line = 0;
  };
  // What the local operator does at t. Real-time safe.
  ObjectAction at(double t) const noexcept;
  double duration() const noexcept { return frames_.empty() ? 0.0 : frames_.back().t; }

  // Init-time: throw std::runtime_error "file:line N: what is wrong" (or "path: cannot open ...").
  static LocalOperatorScript parse(const std::string& text, const std::string& source);
  static LocalOperatorScript load(const std::string& path);

 private:
  std::vector<Keyframe> frames_;
};

}  // namespace bimanual::sim

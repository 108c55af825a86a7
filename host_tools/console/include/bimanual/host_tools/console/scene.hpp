// The scene the operator's page draws (docs/console.md, "Frames"): the static part (table,
// fixtures, object and pad sizes, link count) from the scenario the firmware runs, and each
// frame's robot state from the telemetry, with the links placed by the controller's own model
// (forward kinematics of the URDF the controller uses). Poses are [x, y, z, qw, qx, qy, qz] in W
// (m, unit quaternion); forces in N, torques in N*m.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>

#include "bimanual/control/model/model.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual_msgs.h"

namespace bimanual::console {

// The latest telemetry, as the console's DDS readers leave it.
struct Snapshot {
  std::array<bimanual_msgs_msg_dds__ArmState_, 2> arm{};
  std::array<bool, 2> have_arm{};
  bimanual_msgs_msg_dds__ObjectState_ object{};
  bool have_object = false;
  bimanual_msgs_msg_dds__SeikoStatus_ seiko{};
  bool have_seiko = false;
  bimanual_msgs_msg_dds__LoopStats_ loop{};
  bool have_loop = false;
  // The controller's remote devices (bimanual_fw --haptic dds): force feedback and link state.
  std::array<bimanual_msgs_msg_dds__RemoteFeedback_, 2> feedback{};
  std::array<bool, 2> have_feedback{};
  std::deque<std::string> faults;  // latched fault texts, cleared by a leaving-fault event
  std::deque<std::string> events;  // the last few events, newest last
  void addEvent(const bimanual_msgs_msg_dds__Event_& e);
};

class Scene {
 public:
  // Init-time: loads the arm models of the scenario's robot (throws std::runtime_error).
  explicit Scene(const firmware::Scenario& scenario);

  // {"type": "scene", ...}: sent once to each page when it connects.
  std::string sceneJson() const;
  // {"type": "frame", ...}: the robot, object, SEIKO and loop state of `s`.
  std::string frameJson(const Snapshot& s, const std::string& bridge_json) const;

  const model::ArmModel& arm(int i) const { return arms_[static_cast<std::size_t>(i)]; }
  int handFrame() const { return hand_frame_; }

 private:
  firmware::Scenario scenario_;
  std::array<model::ArmModel, 2> arms_;
  int hand_frame_ = -1;
};

}  // namespace bimanual::console

// Remote haptic devices to and from their DDS samples (bimanual_msgs RemoteDevice_ and
// RemoteFeedback_): the one conversion, used by the controller's RemoteDeviceLink and by every
// station (bimanual_console). Field for field; the receiver checks the values
// (remoteStateProblem).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual_msgs.h"

namespace bimanual::firmware {

using RemoteDeviceMsg = bimanual_msgs_msg_dds__RemoteDevice_;
using RemoteFeedbackMsg = bimanual_msgs_msg_dds__RemoteFeedback_;

// Why the sample's orientation is refused (nullptr: a unit quaternion within 1e-6).
inline const char* orientationProblem(const RemoteDeviceMsg& m) noexcept {
  double n2 = 0.0;
  for (const double v : m.orientation_D) n2 += v * v;
  return std::abs(n2 - 1.0) <= 1e-6 ? nullptr : "the handle orientation is not a unit quaternion";
}

// Assumes a unit quaternion (orientationProblem).
inline hal::HapticState stateOf(const RemoteDeviceMsg& m) noexcept {
  hal::HapticState s;
  s.position = Eigen::Vector3d(m.position_D[0], m.position_D[1], m.position_D[2]);
  const Eigen::Quaterniond q(m.orientation_D[0], m.orientation_D[1], m.orientation_D[2],
                             m.orientation_D[3]);
  s.rotation = q.toRotationMatrix();
  s.linear_velocity =
      Eigen::Vector3d(m.linear_velocity_D[0], m.linear_velocity_D[1], m.linear_velocity_D[2]);
  s.angular_velocity =
      Eigen::Vector3d(m.angular_velocity_D[0], m.angular_velocity_D[1], m.angular_velocity_D[2]);
  s.gripper_angle = m.gripper_angle;
  s.buttons = m.buttons;
  s.sequence = m.seq;
  s.time_ns = static_cast<std::uint64_t>(m.stamp_ns);
  return s;
}

// Why the link refuses a received sample for a device with these limits (nullptr: it takes it):
// the orientation, then the values (remoteStateProblem).
inline const char* sampleProblem(const RemoteDeviceMsg& m,
                                 const hal::HapticLimits& limits) noexcept {
  if (const char* problem = orientationProblem(m)) return problem;
  return remoteStateProblem(stateOf(m), limits);
}

inline RemoteDeviceMsg msgOf(const hal::HapticState& s, int hand) noexcept {
  RemoteDeviceMsg m{};
  m.seq = s.sequence;
  m.stamp_ns = static_cast<std::int64_t>(s.time_ns);
  m.hand = static_cast<std::uint8_t>(hand);
  const Eigen::Quaterniond q(s.rotation);
  const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
  std::copy(quat, quat + 4, m.orientation_D);
  for (int i = 0; i < 3; ++i) {
    m.position_D[i] = s.position(i);
    m.linear_velocity_D[i] = s.linear_velocity(i);
    m.angular_velocity_D[i] = s.angular_velocity(i);
  }
  m.gripper_angle = s.gripper_angle;
  m.buttons = s.buttons;
  return m;
}

inline RemoteFeedbackMsg msgOf(const RemoteFeedback& f, int hand) noexcept {
  RemoteFeedbackMsg m{};
  m.stamp_ns = f.stamp_ns;
  m.hand = static_cast<std::uint8_t>(hand);
  m.link = static_cast<std::uint8_t>(f.link);
  m.enabled = f.enabled;
  m.state_seq = f.state_sequence;
  std::copy(f.force_D.begin(), f.force_D.end(), m.force_D);
  std::copy(f.torque_D.begin(), f.torque_D.end(), m.torque_D);
  return m;
}

}  // namespace bimanual::firmware

// The simulated world: one ODE world (double precision) with two Panda arms built from the URDF,
// flat pads on their link7 bodies, a box on a table, two simulated Sigma.7 devices and the scripted
// operators. step() advances it by SimConfig::dt (1 ms) with one dWorldStep.
//
// World frame W: at the LEFT arm's base, x forward (both arms face +x), z up; the right arm's base
// sits at (0, -arm_spacing, 0).
//
// Real-time: create() allocates everything (init). step() and every accessor allocate nothing of
// ours; ODE's collision and dWorldStep use ODE's own memory (see docs/sim_scripts.md, "Real time",
// for what the allocation probe measured). The sim is a plant, not the real-time part.
//
// Determinism: for the same config (incl. seed) and the same command sequence, results are
// bit-identical (ODE is deterministic single-threaded; noise comes from seeded std::mt19937_64).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bimanual/control/model/model.hpp"
#include "bimanual/sim_hal/world/config.hpp"
#include "bimanual/sim_hal/world/haptic_device.hpp"
#include "bimanual/sim_hal/world/script.hpp"

namespace bimanual::sim {

// Noise-free truth of one arm after the last step.
struct ArmTruth {
  JointVector q = JointVector::Zero();
  JointVector dq = JointVector::Zero();
  JointVector tau_applied = JointVector::Zero();  // actuator torque applied in the last step
  JointVector tau_ext = JointVector::Zero();      // contact forces mapped to the joints
  Vector6 F_ext_hand = Vector6::Zero();           // env on robot at the hand frame, hand axes
  SE3 X_W_hand;
};

class SimWorld {
 public:
  // Builds the world (never null). Throws std::runtime_error naming what is wrong ("sim: ..." for
  // the configuration, the file and line for an operator script).
  static std::unique_ptr<SimWorld> create(const SimConfig& config);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  void step() noexcept;
  double time() const noexcept;
  std::uint64_t steps() const noexcept;
  const SimConfig& config() const noexcept;
  // False once the simulation blew up (non-finite or absurd velocity); step() then does nothing.
  bool healthy() const noexcept;
  const char* fault() const noexcept;

  // ---- arms (PadMode::kArms) ----
  bool hasArms() const noexcept;
  // The controller's model of arm i (URDF, this arm's base pose; no mismatch, no armature).
  const model::ArmModel& nominalModel(int arm) const noexcept;
  // What the world does not simulate of its configuration (the URDF's collision geometry), in
  // words, for the program to say at start-up. Init-time.
  const std::vector<std::string>& notes() const noexcept;
  // What ODE simulates: mismatch applied; armature NOT in it (see plant.armature).
  const model::ArmModel& plantModel(int arm) const noexcept;
  int handFrame() const noexcept;  // index of config.hand_frame in the models
  // Total actuator torque (N*m) applied from the next step on (held until changed). The caller
  // (SimArm) adds gravity compensation and saturation; the world adds only plant friction.
  void setArmTorque(int arm, const JointVector& tau) noexcept;
  const ArmTruth& armTruth(int arm) const noexcept;
  // A push on arm i's hand (a person's hand on the robot): force in W at the hand frame's origin,
  // during the next step only. It shows in the arm's measured external wrench and joint torques
  // (ArmTruth::F_ext_hand, tau_ext), not in the pad's contact wrench. Non-finite forces are
  // ignored.
  void addHandForce(int arm, const Vector3& f_W) noexcept;
  // Teleports arm i to (q, dq), consistently for every body (init/tests).
  void setArmConfiguration(int arm, const JointVector& q, const JointVector& dq) noexcept;

  // ---- pads (both modes; pad i belongs to arm i) ----
  SE3 padContactPose(int pad) const noexcept;  // pose of the hand/contact frame in W
  // Contact wrench the environment exerts on pad i, about its contact-frame origin, in the
  // contact frame's axes, [torque; force], from the last step's contact-joint feedback.
  const Vector6& padContactWrench(int pad) const noexcept;
  int padContactCount(int pad) const noexcept;
  // kFreePads: applies a wrench at the pad body's CoM (W) during the next step only.
  void addPadWrench(int pad, const Vector3& f_W, const Vector3& tau_W) noexcept;
  // kFreePads: linear velocity of the pad body and its mass.
  Vector3 padVelocity(int pad) const noexcept;
  Vector3 padAngularVelocity(int pad) const noexcept;
  double padMass() const noexcept;
  // kFreePads: places pad i's contact frame at X_W_contact, at rest.
  void setPadPose(int pad, const SE3& X_W_contact) noexcept;

  // ---- box ----
  bool hasBox() const noexcept;
  SE3 boxPose() const noexcept;  // geometric centre and orientation in W
  Vector3 boxComPosition() const noexcept;
  Vector3 boxLinearVelocity() const noexcept;  // of the CoM
  Vector3 boxAngularVelocity() const noexcept;
  double boxMass() const noexcept;
  // Adds a wrench at the box CoM (W) during the next step only (the local operator adds its own).
  void addBoxWrench(const Vector3& f_W, const Vector3& tau_W) noexcept;
  void setBoxPose(const SE3& X_W_box) noexcept;  // at rest
  // SimConfig::extra_boxes, i in [0, extraBoxCount()): geometric centre and orientation, CoM.
  int extraBoxCount() const noexcept;
  SE3 extraBoxPose(int i) const noexcept;
  Vector3 extraBoxComPosition(int i) const noexcept;

  // ---- haptic devices and operators ----
  HapticDeviceSim& device(int i) noexcept;
  const RemoteOperatorScript* remoteScript() const noexcept;  // nullptr if none
  const LocalOperatorScript* localScript() const noexcept;
  // Replace the scripts (init-time).
  void setRemoteScript(RemoteOperatorScript script);
  void setLocalScript(LocalOperatorScript script);
  // What the local operator applied to the box in the last step (W, at CoM).
  const Vector3& localOperatorForce() const noexcept;

  // Hooks called at the end of every step() (backends book their per-cycle accounting there).
  // At most 8; init-time registration. Returns false when full.
  using StepHook = void (*)(void* context) noexcept;
  bool addStepHook(StepHook hook, void* context);
  void removeStepHook(void* context);

  // Contact joints created in the last step, and how many were dropped for lack of storage.
  int contactCount() const noexcept;
  std::uint64_t droppedContacts() const noexcept;

  struct Impl;

 private:
  SimWorld();
  std::unique_ptr<Impl> impl_;
};

}  // namespace bimanual::sim

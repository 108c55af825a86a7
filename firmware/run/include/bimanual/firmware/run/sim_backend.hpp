// The simulated backend of bimanual_fw (--backend sim): an ODE world with two arms, the object,
// two simulated Sigma.7 devices and the scripted operators, behind the HAL interfaces. The world
// is stepped in lockstep by the loop thread after each cycle's HAL write; that step stands in for
// the physical world and is excluded from the loop's allocation count.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "bimanual/control/pipeline/controller.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/sim_hal/devices/sim_arm.hpp"
#include "bimanual/sim_hal/devices/sim_haptic.hpp"
#include "bimanual/sim_hal/world/world.hpp"

namespace bimanual::firmware {

struct SimBackend {
  std::unique_ptr<sim::SimWorld> world;
  std::unique_ptr<sim::SimArm> arms[2];
  std::unique_ptr<sim::SimHaptic> haptics[2];

  LoopDevices devices() const;
  // Object truth for the summary: CoM position in W and whether it fell (below the table top or
  // more than `drop_distance` below its start height).
  // With a stack (extra boxes), the CoM of the whole stack.
  Vector3 objectPosition() const;
};

// Joint configurations of both arms with the pads on the two faces of an object at `centre` of
// width `width` (pad z into the object, pad x along W x), found by SEIKO as IK. Init-time.
// Throws std::runtime_error if the IK does not converge within 0.5 mm.
void graspConfiguration(const model::ArmModel& left, const model::ArmModel& right,
                        const char* hand_frame, const Vector3& centre, double width,
                        hal::JointVector& q_left, hal::JointVector& q_right);

// Hand poses of a grasp of an object at `centre` of width `width` (see graspConfiguration).
SE3 leftGraspPose(const Vector3& centre, double width);
SE3 rightGraspPose(const Vector3& centre, double width);

// Builds and starts everything for `scenario` with `config` (by default scenario.sim, the run's
// simulation as the scenario loader built it); only the arms' start configuration is set here
// (start_grasped, pregrasp). Throws std::runtime_error naming the problem (a robot placement
// the simulation cannot build among them).
SimBackend makeSimBackend(const Scenario& scenario, const model::ArmModel& left,
                          const model::ArmModel& right);
SimBackend makeSimBackend(const Scenario& scenario, sim::SimConfig config,
                          const model::ArmModel& left, const model::ArmModel& right);

// The controller for `scenario`, on any backend: the system's SEIKO, FIC and operator parts, the
// object model, and the CoM in the left hand frame of the start grasp. The caller sets
// backend_compensates_gravity from its arms.
pipeline::ControllerConfig controllerConfigFor(const Scenario& scenario, bool seiko_enabled);

// The controller's model of one arm (URDF chain base -> hand frame at X_W_base, side branches
// lumped as robot.lumped_joints says). Init-time; throws std::runtime_error with the loader's
// message; the loader's warnings go to `notes` when given.
model::ArmModel loadArmModel(const RobotConfig& robot, const SE3& X_W_base,
                             urdf::LoadNotes* notes = nullptr);

// Tracks the object's fate from the simulation's truth (not from the controller's estimate):
// dropped (any box more than 0.1 m below its start, or the simulation blew up), slip of every box
// relative to the left hand while `holding` (from the grasp on), the pads' real friction use and
// normal forces. observe() allocates nothing.
struct ObjectWatch {
  static constexpr std::size_t kBoxes = 1 + sim::kMaxExtraBoxes;
  Vector3 start = Vector3::Zero();
  double max_slip = 0.0;
  bool dropped = false;
  double max_friction_ratio = 0.0;
  // N, max over time and pads of the real contact normal force, low-passed (time constant
  // kNormalForceTimeConstant, as a force sensor of ~16 Hz bandwidth would read it).
  static constexpr double kNormalForceTimeConstant = 0.01;  // s
  double max_normal_force = 0.0;
  std::array<double, 2> normal_filtered{};
  double mu = 0.5;
  int boxes = 1;
  std::array<Vector3, kBoxes> start_W{}, p_L_start{};  // each box's CoM (0: the object)
  void begin(const sim::SimWorld& world);
  void observe(const sim::SimWorld& world, bool holding);
};

}  // namespace bimanual::firmware

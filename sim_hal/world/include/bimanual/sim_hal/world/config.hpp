// Parameters of the simulated world: plain structs (config/sim.yaml, read by firmware/config's
// loadSimConfig, firmware/config/include/bimanual/firmware/config/sim_config.hpp; every key
// documented there and in docs/sim_scripts.md). Defaults are the values measured to hold and slip
// as physics says (docs/sim_scripts.md, "World"; tests/sim_hal/world checks them).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/haptic.hpp"
#include "bimanual/sim_hal/world/script.hpp"

namespace bimanual::sim {

using hal::JointVector;

inline constexpr int kNumArms = 2;
inline constexpr int kMaxExtraBoxes = 8;  // 0 = left (world frame at its base), 1 = right
inline constexpr int kMaxFixtures = 16;

// Noise added to the "measured" signals (zero-mean Gaussian, standard deviations).
struct NoiseConfig {
  double q = 0.0;       // rad
  double dq = 0.0;      // rad/s
  double tau = 0.0;     // N*m
  double force = 0.0;   // N, each component of F_ext_hand's force
  double torque = 0.0;  // N*m, each component of F_ext_hand's torque
};

// Plant terms the controller's rigid-body model does not have.
struct JointPlantConfig {
  // Rotor inertia reflected through the gear, kg*m^2: the plant is M(q) + diag(armature)
  // (implemented implicitly with the hinge motor row; ODE has no armature, and explicit PD at
  // 1 ms needs it: ode.md).
  JointVector armature = JointVector::Constant(0.01);
  JointVector viscous = JointVector::Zero();  // N*m*s/rad, tau_friction = -viscous * dq (implicit)
  JointVector coulomb = JointVector::Zero();  // N*m, smoothed: -coulomb * tanh(dq / 0.01)
};

struct ArmSimConfig {
  // true: FCI-like, the sim adds the nominal model's G(q) to tau_d (ArmInterface docs).
  bool compensates_gravity = true;
  JointVector q_init = (JointVector() << 0.0, -0.785398163, 0.0, -2.35619449, 0.0, 1.57079633,
                        0.785398163)
                           .finished();  // rad ("ready" pose)
  NoiseConfig noise;
};

// A cylindrical pin under a box (a connector's), on the box's body: axis along the box's z, from
// the centre of its bottom face down `length` to the tip, with a hemispherical nose (an ODE
// capsule whose upper cap is buried in the box), the lead-in that centres it in a socket's mouth.
// Geometry only: the box's mass and inertia stand for the whole part.
struct PinConfig {
  double radius = 0.0;  // m, 0 = no pin
  double length = 0.0;  // m, from the box's bottom face to the tip (> radius)
};

struct BoxConfig {
  Eigen::Vector3d size{0.2, 0.2, 0.2};        // m, full edge lengths
  double mass = 3.0;                          // kg
  Eigen::Vector3d com_offset{0.0, 0.0, 0.0};  // m, CoM relative to the geometric centre (box axes)
  double mu = 0.5;                            // friction coefficient pad-box
  Eigen::Vector3d position{0.5, -0.3,
                           0.301};  // m, geometric centre in W at start (1 mm above the table)
  double yaw = 0.0;                 // rad, about W z at start
  PinConfig pin;                    // none by default
};

// A static box fixed in W (a part to assemble onto, a socket's wall): a geom without a body.
struct FixtureConfig {
  Eigen::Vector3d size{0.1, 0.1, 0.1};       // m, full edge lengths
  Eigen::Vector3d position{0.5, 0.0, 0.25};  // m, geometric centre in W
  double yaw = 0.0;                          // rad, about W z
  double mu = 0.3;                           // friction with the boxes and pads
};

struct TableConfig {
  bool enabled = true;
  Eigen::Vector3d size{0.6, 0.6, 0.02};        // m
  Eigen::Vector3d top_centre{0.5, -0.3, 0.2};  // m, centre of the top surface in W
  double mu = 0.3;                             // box-table friction coefficient
};

// ODE's solver. kDirect (dWorldStep, Dantzig LCP) is exact for joints and contacts and is what
// the physics tests were tuned on; kQuick (dWorldQuickStep, iterative) is faster with the grasp's
// ~110 constraint rows but leaves joint and contact errors of its iteration count: pair it with a
// contact spring (ode.md: soft_erp 0.091, soft_cfm 9.1e-4, i.e. 1e5 N/m and 1e3 N*s/m at 1 ms).
enum class Stepper : std::uint8_t { kDirect, kQuick };
struct StepperConfig {
  Stepper method = Stepper::kDirect;
  int iterations = 40;  // kQuick only
};

struct ContactConfig {
  double soft_erp = 0.2;
  double soft_cfm = 1e-5;
  int max_contacts_per_pair = 4;
};

struct MismatchConfig {
  bool enabled = false;
  double mass_fraction = 0.2;  // masses (and inertias) scaled by 1 + U(-f, f)
  double com_fraction = 0.2;   // each CoM coordinate scaled by 1 + U(-f, f)
};

// Simulated Sigma.7 and the operator's hand holding it.
struct HapticSimConfig {
  double mass = 0.3;                 // kg, effective translational mass of the handle
  double damping = 2.0;              // N*s/m, device viscous damping
  double inertia = 2e-4;             // kg*m^2, wrist
  double angular_damping = 5e-3;     // N*m*s/rad
  double gripper_inertia = 2e-5;     // kg*m^2
  double gripper_damping = 2e-3;     // N*m*s/rad
  double gripper_radius = 0.03;      // m, lever turning gripper force into torque
  double brake_damping = 40.0;       // N*s/m in brake mode (and 0.05 N*m*s/rad)
  double wall_stiffness = 2000.0;    // N/m beyond the workspace radius
  double hand_stiffness = 300.0;     // N/m, operator hand spring
  double hand_damping = 6.0;         // N*s/m
  double hand_rot_stiffness = 0.5;   // N*m/rad
  double hand_rot_damping = 0.01;    // N*m*s/rad
  double hand_grip_stiffness = 0.3;  // N*m/rad
  double hand_grip_damping = 0.005;  // N*m*s/rad
  // Transport delays between the device and the controller (teleoperation over a network): the
  // state the controller reads is command_delay old, and the force it writes reaches the handle
  // feedback_delay later. Multiples of dt, at most kMaxHapticDelaySteps * dt.
  double command_delay = 0.0;   // s, operator -> robot
  double feedback_delay = 0.0;  // s, robot -> operator
  hal::HapticLimits limits;
};
inline constexpr int kMaxHapticDelaySteps = 250;
// Empty when both delays fit the delay lines at step dt; else what is wrong. The loader checks
// sim.yaml's dt, SimWorld::create the dt it runs at (a scenario sets it to the loop period).
std::string hapticDelayError(const HapticSimConfig& haptic, double dt);

enum class PadMode : std::uint8_t {
  kArms,      // the pads are geoms on the arms' link7 bodies (the normal mode)
  kFreePads,  // no arms: two free pad bodies driven by applied wrenches (physics tests)
};

struct SimConfig {
  std::string urdf_path;  // absolute, or relative to the working directory
  std::string hand_frame = "panda_pad_contact";
  std::string base_link = "panda_link0";         // a run: robot.base_link
  std::vector<urdf::LumpedJoint> lumped_joints;  // a run: robot.lumped_joints (held fingers)
  // An arm body whose inertia no rigid body has (the triangle inequality violated): refused
  // (false), or replaced by the nearest consistent one (true; sim.yaml arm_inertia:
  // nearest_consistent; docs/robots.md). ODE needs a physical mass.
  bool nearest_consistent_inertia = false;
  double arm_spacing = 0.6;  // m, the right arm's base sits at (0, -spacing, 0) in W
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  double dt = 1e-3;  // s, one step()
  std::uint64_t seed = 1;
  PadMode pad_mode = PadMode::kArms;
  Eigen::Vector3d pad_size{0.10, 0.10, 0.01};  // m, as the URDF's pad collision box
  double pad_mass = 0.30;                      // kg, only for kFreePads (arms: in the URDF)
  std::array<ArmSimConfig, kNumArms> arms;
  JointPlantConfig plant;
  StepperConfig stepper;
  ContactConfig contact;
  bool box_enabled = true;
  BoxConfig box;
  // More boxes, each its own body (e.g. a stack on `box`; init-time only, not read from YAML), at
  // most kMaxExtraBoxes. Pad contacts use the box's mu, box-box contacts the smaller of the two.
  std::vector<BoxConfig> extra_boxes;
  TableConfig table;
  // Static boxes (init-time only, not read from YAML), at most kMaxFixtures.
  std::vector<FixtureConfig> fixtures;
  bool floor_enabled = true;  // plane z = 0
  MismatchConfig mismatch;
  HapticSimConfig haptic;
  std::string remote_script;  // path, empty = operator's hands stay at the origin
  std::string local_script;   // path, empty = no local operator
};

}  // namespace bimanual::sim

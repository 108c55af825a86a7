// The control pipeline of one cycle, between the HAL read and the HAL write:
//   state estimation -> operator mapping -> admittance -> SEIKO -> interaction controller.
// It knows the modes of the state machine but no device and no DDS: the loop (control_loop.hpp)
// feeds it plain values and applies safety on what it returns. Allocation-free after construction.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "bimanual/control/admittance/admittance.hpp"
#include "bimanual/control/admittance/state_estimator.hpp"
#include "bimanual/control/fic/interaction_controller.hpp"
#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/model/bimanual_system.hpp"
#include "bimanual/control/operator/operator_interface.hpp"
#include "bimanual/control/pipeline/mode.hpp"
#include "bimanual/control/seiko/seiko.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::pipeline {

inline constexpr int kLeft = 0, kRight = 1;

// What the controller's real-time calls return (the status shape of docs/architecture.md,
// "Errors"): ok, or the first update that was refused; the refused value is not applied and the
// old one is kept. A refusal means a non-finite or non-rigid value got past the loop's checks, so
// the loop faults on it (FaultCode::kRejectedUpdate, the code as the detail).
// clang-format off: clang-format 14 breaks an enum that carries an attribute
enum class [[nodiscard]] Status : std::uint8_t{
    kOk = 0,
    kStateRejected,     // SEIKO refused the measured joint state
    kTargetRejected,    // SEIKO refused a hand, object or posture target
    kGraspRejected,     // SEIKO refused the grasp taken from the hand poses
    kOperatorRejected,  // the operator mapping refused to re-anchor (op::Status)
};
// clang-format on
constexpr bool ok(Status status) noexcept { return status == Status::kOk; }
// In words, e.g. "SEIKO refused a hand, object or posture target". Static strings only.
const char* toString(Status status) noexcept;

struct ControllerConfig {
  seiko::SeikoConfig seiko;
  fic::FicParams fic;
  double dtau_max = 1000.0;                 // N*m/s, the FCI's torque-rate limit
  bool backend_compensates_gravity = true;  // the arms' HAL property (both arms alike)
  op::OperatorConfig op;                    // remote operator mapping and force feedback (eq. 6)
  admittance::AdmittanceConfig admittance;
  bool admittance_enabled = false;  // local-operator physical interaction on the object
  // --no-seiko, the paper's comparison: targets go to plain IK (no torque, equilibrium or contact
  // rows) and the hands feed forward a fixed squeeze plus half the object's weight each.
  bool seiko_enabled = true;
  double naive_squeeze_force = 40.0;  // N, --no-seiko normal force per hand
  Vector3 p_L_com = Vector3::Zero();  // object CoM in the left hand frame once grasped
  double object_mass = 3.0;           // kg (also SEIKO's object model)
  double release_opening = 0.03;      // m, each hand backs off along its z when releasing
  double period = 1e-3;               // s
};

// One cycle's inputs, copied by the loop from the HAL.
struct ControllerInputs {
  std::array<hal::ArmState, 2> arm;
  std::array<hal::HapticState, 2> haptic;
  std::array<bool, 2> backend_compensates_gravity{true, true};
  std::array<hal::JointVector, 2> tau_max;
  Mode mode = Mode::kIdle;
  double time = 0.0;  // s since start
};

struct ControllerOutputs {
  std::array<hal::JointVector, 2> tau;  // to write (limits applied)
  // What each joint delivers: tau plus the gravity a compensating backend adds (the limited value).
  std::array<hal::JointVector, 2> tau_total;
  std::array<hal::JointVector, 2> tau_hold_ff;  // damped-hold feed-forward, for safety
  std::array<std::uint32_t, 2> clamp_mask{};    // joints clamped (torque or rate)
  std::array<Vector3, 2> haptic_force;          // force feedback, device frames
  std::array<Vector3, 2> haptic_torque;
  SE3 X_W_O_commanded, X_W_O_adapted, X_W_O_measured;  // object poses
  // Each hand (0 left, 1 right): the operator's command in teleop (else where the hand is) and
  // SEIKO's adapted pose, the reference the interaction controller tracks.
  std::array<SE3, 2> X_W_H_commanded, X_W_H_adapted;
  Vector6 lambda_L = Vector6::Zero(), lambda_R = Vector6::Zero();  // SEIKO's, on the object
  Vector6 lambda_O_ext = Vector6::Zero();  // estimated external wrench on the object, O
  seiko::SeikoOutput seiko;
  bool seiko_ran = false;
  std::int64_t seiko_ns = 0;
  std::uint64_t torque_clamps = 0, rate_clamps = 0;  // cumulative
  Status status = Status::kOk;  // the first target this cycle refused (runSeiko)
};

class BimanualController {
 public:
  // Init-time: both models must carry the hand frame. Throws std::runtime_error with a message
  // naming what is wrong (construction is outside the real-time phase).
  BimanualController(const model::ArmModel& left, const model::ArmModel& right,
                     const ControllerConfig& config, const char* hand_frame);

  // Real-time from here on: nothing allocates or throws; a refused update is named in the Status
  // (every update is still attempted, each refused one keeps its old value).
  // Sets the desired state to the measured one (hold where the arms are): call once before the
  // first cycle and whenever the loop leaves a fault.
  Status resetToMeasured(const ControllerInputs& in) noexcept;
  // Called by the loop on every accepted mode change, before the cycle of the new mode.
  Status enterMode(Mode from, Mode to, const ControllerInputs& in) noexcept;
  // Before entering bimanual mode: can SEIKO hold the object with the grasp the hands make now
  // (seiko::Seiko::checkGrasp)? A grasp that cannot even be formed is left to enterMode.
  seiko::GraspVerdict checkGrasp() noexcept;
  // Operator-station targets (validated upstream). An object target cannot be refused here (SEIKO
  // checks it in the cycle); a hand target re-anchors the devices on it.
  void setObjectTarget(const SE3& X_W_O) noexcept;
  // A device's pose/twist modes (the paper's hybrid), switched without moving any target.
  void setCommandModes(int device, op::CommandMode rotation, op::CommandMode translation) noexcept;
  Status setHandTarget(int hand, const SE3& X_W_H) noexcept;

  void cycle(const ControllerInputs& in, ControllerOutputs& out) noexcept;

  const seiko::Seiko& seikoSolver() const { return *seiko_; }
  const model::ArmModel& model(int arm) const { return *model_[arm]; }
  const fic::InteractionOutput& interaction() const { return ic_out_; }
  const op::DeviceMapping& deviceMapping(int device) const { return op_.mapping(device); }
  int handFrame() const { return hand_frame_; }

 private:
  void estimateState(const ControllerInputs& in, ControllerOutputs& out);
  void mapOperator(const ControllerInputs& in, ControllerOutputs& out);
  void runAdmittance(const ControllerInputs& in, ControllerOutputs& out);
  void runSeiko(const ControllerInputs& in, ControllerOutputs& out);
  void runInteractionController(const ControllerInputs& in, ControllerOutputs& out);
  void naiveWrenches(Vector6& lambda_L, Vector6& lambda_R) const;
  void fillInteractionInput(const ControllerInputs& in);
  void resetInteraction(const ControllerInputs& in);

  ControllerConfig config_;
  const model::ArmModel* model_[2];
  model::ArmData data_[2];
  int hand_frame_ = -1;
  std::unique_ptr<seiko::Seiko> seiko_;
  model::BimanualSystem system_;
  fic::InteractionController ic_;
  fic::InteractionInput ic_in_;
  fic::InteractionOutput ic_out_;
  op::OperatorInterface op_;
  std::array<op::DeviceInput, 2> devices_;
  op::OperatorTargets op_targets_;
  std::array<op::DeviceForce, 2> op_forces_;
  admittance::Admittance admittance_;
  Mode mode_ = Mode::kIdle;

  // Measured, per cycle.
  std::array<SE3, 2> X_W_H_;
  // References: what the operator commands (before SEIKO) and the object target SEIKO adapts.
  SE3 X_W_O_command_;
  SE3 X_W_O_target_;
  std::array<SE3, 2> X_W_H_command_;
  std::array<hal::JointVector, 2> last_tau_;
  bool last_tau_valid_ = false;
};

}  // namespace bimanual::pipeline

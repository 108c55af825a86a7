#include "bimanual/control/pipeline/controller.hpp"

#include <stdexcept>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::pipeline {
namespace {

seiko::SeikoConfig seikoConfigFor(const ControllerConfig& c) {
  seiko::SeikoConfig s = c.seiko;
  s.dt = c.period;
  s.object.mass = c.object_mass;
  if (!c.seiko_enabled) {
    // The paper's comparison: the same targets through plain IK.
    s.torque_limits = false;
    s.object_equilibrium = false;
    s.torque_cost = false;
  }
  return s;
}

fic::InteractionConfig interactionConfigFor(const ControllerConfig& c, const char* hand_frame) {
  fic::InteractionConfig ic;
  ic.gains = c.fic;
  ic.backend_compensates_gravity = c.backend_compensates_gravity;
  // SEIKO plans within the configured limits (the paper: 0.9 on the shoulders, "to protect the
  // robots"); the commands are clamped at the actuators' own limits, which leaves the feedback
  // terms headroom above a plan that sits on its limit (clamping both at the plan's limit makes
  // an arm that holds a load at that limit sag under any tracking error, and sagging raises the
  // gravity torque further).
  ic.torque_limit_ratio[0] = fic::Vector7::Ones();
  ic.torque_limit_ratio[1] = fic::Vector7::Ones();
  ic.dtau_max = c.dtau_max;
  ic.dt = c.period;
  ic.hand_frame = hand_frame;
  return ic;
}

op::DeviceInput deviceInput(const hal::HapticState& s) {
  op::DeviceInput d;
  d.X_base_dev = SE3{s.rotation, s.position};
  d.twist << s.angular_velocity, s.linear_velocity;
  d.gripper = s.gripper_angle;
  d.clutch = (s.buttons & hal::kButtonClutch) != 0;
  return d;
}

// A component's refusal as the controller's Status; `first` keeps the first refusal of a sequence.
Status refused(seiko::Status s, Status as) { return s.ok() ? Status::kOk : as; }
Status refused(op::Status s) { return op::ok(s) ? Status::kOk : Status::kOperatorRejected; }
void keepFirst(Status& first, Status s) {
  if (ok(first)) first = s;
}

std::uint32_t changedMask(const fic::Vector7& a, const fic::Vector7& b) {
  std::uint32_t mask = 0;
  for (int j = 0; j < hal::kArmJoints; ++j) {
    if (a(j) != b(j)) mask |= 1u << j;
  }
  return mask;
}

}  // namespace

const char* toString(Status status) noexcept {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kStateRejected:
      return "SEIKO refused the measured joint state";
    case Status::kTargetRejected:
      return "SEIKO refused a hand, object or posture target";
    case Status::kGraspRejected:
      return "SEIKO refused the grasp taken from the hand poses";
    case Status::kOperatorRejected:
      return "the operator mapping refused to re-anchor on a non-finite target or device reading";
  }
  return "unknown";
}

BimanualController::BimanualController(const model::ArmModel& left, const model::ArmModel& right,
                                       const ControllerConfig& config, const char* hand_frame)
    : config_(config), model_{&left, &right}, system_{left, right} {
  hand_frame_ = left.frameIndex(hand_frame);
  if (hand_frame_ < 0 || right.frameIndex(hand_frame) != hand_frame_) {
    throw std::runtime_error(std::string("arm models lack the hand frame '") + hand_frame + "'");
  }
  // Each part throws naming its own bad field (its message starts with the part's name).
  seiko_ = std::make_unique<seiko::Seiko>(left, right, seikoConfigFor(config), hand_frame);
  ic_.init(system_, interactionConfigFor(config, hand_frame));
  config_.op.dt = config.period;
  config_.admittance.dt = config.period;
  op_.configure(config_.op);
  admittance_.init(config_.admittance, SE3::Identity());
}

Status BimanualController::resetToMeasured(const ControllerInputs& in) noexcept {
  seiko::Vector14 q;
  q << in.arm[0].q, in.arm[1].q;
  Status status =
      refused(seiko_->setState(q, Vector6::Zero(), Vector6::Zero()), Status::kStateRejected);
  keepFirst(status, refused(seiko_->setPostureTarget(q), Status::kTargetRejected));
  seiko_->setMode(seiko::Mode::kIndependent);
  seiko_->clearWrenchTarget(seiko::kLeft);
  seiko_->clearWrenchTarget(seiko::kRight);
  for (int h = 0; h < 2; ++h) {
    const seiko::Hand hand = h == 0 ? seiko::kLeft : seiko::kRight;
    X_W_H_command_[h] = seiko_->handPose(hand);
    keepFirst(status,
              refused(seiko_->setHandTarget(hand, X_W_H_command_[h]), Status::kTargetRejected));
    devices_[h] = deviceInput(in.haptic[h]);
  }
  keepFirst(status, refused(op_.reset(X_W_H_command_[0], X_W_H_command_[1], devices_)));
  mode_ = in.mode;
  resetInteraction(in);
  return status;
}

void BimanualController::resetInteraction(const ControllerInputs& in) {
  fillInteractionInput(in);
  std::array<fic::Vector7, 2> tau_now{in.arm[0].tau_J, in.arm[1].tau_J};
  if (last_tau_valid_) tau_now = last_tau_;
  ic_.reset(ic_in_, tau_now);
}

Status BimanualController::enterMode(Mode from, Mode to, const ControllerInputs& in) noexcept {
  (void)from;
  mode_ = to;
  const seiko::Hand hands[2] = {seiko::kLeft, seiko::kRight};
  for (int d = 0; d < 2; ++d) devices_[d] = deviceInput(in.haptic[d]);
  Status status = Status::kOk;
  if (to == Mode::kBimanual) {
    // The grasp: the right hand where it is now relative to the left one; the CoM where the object
    // model puts it between the pads.
    status = refused(seiko_->setGraspFromState(config_.p_L_com), Status::kGraspRejected);
    seiko_->setMode(seiko::Mode::kBimanual);
    X_W_O_command_ = seiko_->objectPose();
    X_W_O_target_ = X_W_O_command_;
    keepFirst(status, refused(seiko_->setObjectTarget(X_W_O_target_), Status::kTargetRejected));
    op_.setOperationMode(op::OperationMode::kBimanual, X_W_O_command_, devices_);
    admittance_.reset(X_W_O_target_);
  } else {
    seiko_->setMode(seiko::Mode::kIndependent);
    for (int h = 0; h < 2; ++h) {
      seiko_->clearWrenchTarget(hands[h]);
      X_W_H_command_[h] = seiko_->handPose(hands[h]);
      if (to == Mode::kRelease) {  // back off along the pad normal, away from the object
        X_W_H_command_[h].p -= config_.release_opening * X_W_H_command_[h].R.col(2);
      }
      keepFirst(status, refused(seiko_->setHandTarget(hands[h], X_W_H_command_[h]),
                                Status::kTargetRejected));
    }
    // Re-anchor both devices on the (new) hand targets: no jump, whatever the previous mode.
    keepFirst(status, refused(op_.reset(X_W_H_command_[0], X_W_H_command_[1], devices_)));
  }
  keepFirst(status, refused(seiko_->setPostureTarget(seiko_->q()), Status::kTargetRejected));
  resetInteraction(in);
  return status;
}

seiko::GraspVerdict BimanualController::checkGrasp() noexcept {
  if (!seiko_->setGraspFromState(config_.p_L_com).ok()) return {};
  return seiko_->checkGrasp();
}

void BimanualController::setObjectTarget(const SE3& X_W_O) noexcept {
  if (mode_ != Mode::kBimanual) return;
  X_W_O_command_ = X_W_O;
  op_.setObjectTarget(X_W_O, devices_);  // the device goes on from the station's target
}

void BimanualController::setCommandModes(int device, op::CommandMode rotation,
                                         op::CommandMode translation) noexcept {
  op_.setCommandModes(device, rotation, translation, devices_);
}

Status BimanualController::setHandTarget(int hand, const SE3& X_W_H) noexcept {
  if (mode_ != Mode::kTeleop) return Status::kOk;
  X_W_H_command_[hand] = X_W_H;
  return refused(op_.reset(X_W_H_command_[0], X_W_H_command_[1], devices_));
}

void BimanualController::cycle(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  estimateState(in, out);
  mapOperator(in, out);
  runAdmittance(in, out);
  runSeiko(in, out);
  runInteractionController(in, out);
}

void BimanualController::estimateState(const ControllerInputs& in, ControllerOutputs& out) {
  for (int a = 0; a < 2; ++a) {
    model::forwardKinematics(*model_[a], data_[a], in.arm[a].q);
    X_W_H_[a] = model::framePose(*model_[a], data_[a], hand_frame_);
    devices_[a] = deviceInput(in.haptic[a]);
  }
  // The measured object: the left hand and the grasp (O has L's axes, origin at the CoM).
  out.X_W_O_measured = SE3{X_W_H_[0].R, X_W_H_[0] * seiko_->grasp().p_L_com};
  // eq. 9's lambda_O^ext: what pushes the object besides the hands and its weight.
  const admittance::ObjectWrench w = admittance::estimateObjectWrench(
      out.X_W_O_measured, X_W_H_[0], in.arm[0].F_ext_hand, X_W_H_[1], in.arm[1].F_ext_hand,
      config_.object_mass, model_[0]->gravity_W);
  out.lambda_O_ext = w.lambda_OW;
}

void BimanualController::mapOperator(const ControllerInputs& in, ControllerOutputs& out) {
  (void)in;
  op::RobotFeedback robot;
  robot.X_W_O_adapted = seiko_->objectPose();
  robot.X_W_hand_adapted = {seiko_->handPose(seiko::kLeft), seiko_->handPose(seiko::kRight)};
  op_.step(devices_, robot, op_targets_, op_forces_);
  if (mode_ == Mode::kBimanual) {
    X_W_O_command_ = op_targets_.X_W_O;
  } else if (mode_ == Mode::kTeleop) {
    X_W_H_command_[0] = op_targets_.X_W_L;
    X_W_H_command_[1] = op_targets_.X_W_R;
  }
  for (int d = 0; d < 2; ++d) {
    // The force-feedback spring only means something while the operator drives the robot.
    const bool active = mode_ == Mode::kBimanual || mode_ == Mode::kTeleop;
    out.haptic_force[d] = active ? op_forces_[d].force : Vector3::Zero();
    out.haptic_torque[d] = active ? op_forces_[d].torque : Vector3::Zero();
  }
  out.X_W_O_commanded = mode_ == Mode::kBimanual ? X_W_O_command_ : out.X_W_O_measured;
  for (int h = 0; h < 2; ++h) {
    out.X_W_H_commanded[h] = mode_ == Mode::kTeleop ? X_W_H_command_[h] : X_W_H_[h];
  }
}

// With a local operator (admittance on) the measured push moves the object target; otherwise the
// target is the remote operator's command.
void BimanualController::runAdmittance(const ControllerInputs& in, ControllerOutputs& out) {
  (void)in;
  if (mode_ != Mode::kBimanual || !config_.admittance_enabled) {
    X_W_O_target_ = X_W_O_command_;
    return;
  }
  admittance::AdmittanceInput a;
  a.lambda_ext_OW = out.lambda_O_ext;
  a.X_W_O_desired = X_W_O_command_;
  a.X_W_O_adapted = seiko_->objectPose();
  X_W_O_target_ = admittance_.step(a);
}

void BimanualController::runSeiko(const ControllerInputs& in, ControllerOutputs& out) {
  (void)in;
  if (mode_ == Mode::kBimanual) {
    out.status = refused(seiko_->setObjectTarget(X_W_O_target_), Status::kTargetRejected);
  } else {
    out.status =
        refused(seiko_->setHandTarget(seiko::kLeft, X_W_H_command_[0]), Status::kTargetRejected);
    keepFirst(out.status, refused(seiko_->setHandTarget(seiko::kRight, X_W_H_command_[1]),
                                  Status::kTargetRejected));
  }
  const std::int64_t t0 = hal::monotonicNs();
  out.seiko = seiko_->step();
  out.seiko_ns = hal::monotonicNs() - t0;
  out.seiko_ran = true;
  out.X_W_O_adapted = mode_ == Mode::kBimanual ? out.seiko.X_W_O : out.X_W_O_measured;
  out.X_W_H_adapted = {seiko_->handPose(seiko::kLeft), seiko_->handPose(seiko::kRight)};
  out.lambda_L = seiko_->lambda(seiko::kLeft);
  out.lambda_R = seiko_->lambda(seiko::kRight);
  if (!config_.seiko_enabled && mode_ == Mode::kBimanual) naiveWrenches(out.lambda_L, out.lambda_R);
}

// --no-seiko: a fixed squeeze and half the weight per hand, the usual hand-tuned feed-forward.
void BimanualController::naiveWrenches(Vector6& lambda_L, Vector6& lambda_R) const {
  const Vector3 lift_W = -0.5 * config_.object_mass * model_[0]->gravity_W;
  Vector6* lambda[2] = {&lambda_L, &lambda_R};
  for (int h = 0; h < 2; ++h) {
    const SE3& X = seiko_->handPose(h == 0 ? seiko::kLeft : seiko::kRight);
    lambda[h]->setZero();
    lambda[h]->tail<3>() = X.R.transpose() * lift_W;
    (*lambda[h])(5) += config_.naive_squeeze_force;
  }
}

void BimanualController::fillInteractionInput(const ControllerInputs& in) {
  const seiko::Vector14& q_d = seiko_->q();
  for (int a = 0; a < 2; ++a) {
    ic_in_.arm[a].q = in.arm[a].q;
    ic_in_.arm[a].dq = in.arm[a].dq;
    ic_in_.q_d[a] = a == 0 ? q_d.head<hal::kArmJoints>() : q_d.tail<hal::kArmJoints>();
    ic_in_.X_W_hand_d[a] = seiko_->handPose(a == 0 ? seiko::kLeft : seiko::kRight);
  }
  // The relative PD holds the hands at SEIKO's desired relative pose, the grasp (SEIKO's closure
  // rows keep it), while an object is held; in the other modes the hands are independent.
  ic_in_.X_L_R_d = lie::relativePose(ic_in_.X_W_hand_d[0], ic_in_.X_W_hand_d[1]);
  ic_in_.relative_active = mode_ == Mode::kBimanual;
}

void BimanualController::runInteractionController(const ControllerInputs& in,
                                                  ControllerOutputs& out) {
  fillInteractionInput(in);
  ic_in_.lambda_hand_d[0] = out.lambda_L;
  ic_in_.lambda_hand_d[1] = out.lambda_R;
  ic_.step(ic_in_, ic_out_);
  std::uint64_t torque_clamps = 0, rate_clamps = 0;
  for (int a = 0; a < 2; ++a) {
    out.tau[a] = ic_out_.tau[a];
    out.tau_total[a] = ic_out_.tau_total[a];
    out.tau_hold_ff[a] = ic_out_.tau_gravity[a] + ic_out_.tau_feedforward[a];
    out.clamp_mask[a] = changedMask(ic_out_.tau[a], ic_out_.tau_request[a]);
    for (int j = 0; j < hal::kArmJoints; ++j) {
      torque_clamps += ic_out_.torque_clamp_count[a][j];
      rate_clamps += ic_out_.rate_clamp_count[a][j];
    }
    last_tau_[a] = out.tau[a];
  }
  last_tau_valid_ = true;
  out.torque_clamps = torque_clamps;
  out.rate_clamps = rate_clamps;
}

}  // namespace bimanual::pipeline

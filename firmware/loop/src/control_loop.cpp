#include "bimanual/firmware/loop/control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bimanual/firmware/loop/telemetry_events.hpp"
#include "bimanual/firmware/rt/periodic_clock.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {
namespace {

SE3 poseOf(const Command& c) {
  const Eigen::Quaterniond q(c.orientation_W[0], c.orientation_W[1], c.orientation_W[2],
                             c.orientation_W[3]);
  return SE3{q.normalized().toRotationMatrix(),
             Vector3(c.position_W[0], c.position_W[1], c.position_W[2])};
}

void copyPose(const SE3& X, std::array<double, 3>& p, std::array<double, 4>& q) {
  const Eigen::Quaterniond quat(X.R);
  p = {X.p.x(), X.p.y(), X.p.z()};
  q = {quat.w(), quat.x(), quat.y(), quat.z()};
}

}  // namespace

ControlLoop::ControlLoop(const LoopDevices& devices, pipeline::BimanualController& controller,
                         const SafetyConfig& safety, double period)
    : devices_(devices), controller_(controller), safety_(safety), period_(period) {
  for (int a = 0; a < 2; ++a) {
    in_.tau_max[a] = devices_.arms[a]->limits().tau_max;
    in_.backend_compensates_gravity[a] = devices_.arms[a]->compensatesGravity();
    hold_ff_[a].setZero();
    out_.tau[a].setZero();
    out_.tau_total[a].setZero();
    out_.tau_hold_ff[a].setZero();
    out_.haptic_force[a].setZero();
    out_.haptic_torque[a].setZero();
  }
}

void ControlLoop::addCommandSource(CommandRing* ring) {
  if (num_command_sources_ < static_cast<int>(command_sources_.size())) {
    command_sources_[static_cast<std::size_t>(num_command_sources_++)] = ring;
  }
}

void ControlLoop::boot() {
  readHals();
  for (int a = 0; a < 2; ++a) {
    if (!arm_status_[a].ok() || !finiteState(in_.arm[a])) {
      throw std::runtime_error(std::string("boot: ") + (arm_status_[a].ok()
                                                            ? "first arm state is not finite"
                                                            : arm_status_[a].reason()));
    }
    last_valid_arm_[a] = in_.arm[a];
  }
  in_.mode = Mode::kIdle;
  if (const pipeline::Status s = controller_.resetToMeasured(in_); !pipeline::ok(s)) {
    throw std::runtime_error(std::string("boot: ") + pipeline::toString(s));
  }
  sm_.bootComplete(0);
}

void ControlLoop::cycle(double time, bool overrun) noexcept {
  cycle_start_ns_ = hal::monotonicNs();
  time_ = time;
  readHals();
  applyCommands();
  runController();  // estimation, operator, admittance, SEIKO, interaction controller
  checkSafety(overrun);
  writeHals();
  accumulate();
  pushTelemetry();
}

void ControlLoop::readHals() noexcept {
  for (int a = 0; a < 2; ++a) {
    arm_status_[a] = devices_.arms[a]->read(in_.arm[a]);
    arm_fresh_[a].update(arm_status_[a].ok(), in_.arm[a].sequence);
    if (devices_.haptics[a] != nullptr) {
      haptic_status_[a] = devices_.haptics[a]->read(in_.haptic[a]);
      haptic_fresh_[a].update(haptic_status_[a].ok(), in_.haptic[a].sequence);
    }
  }
  in_.time = time_;
}

void ControlLoop::noteController(pipeline::Status status) noexcept {
  if (pipeline::ok(controller_status_)) controller_status_ = status;
}

void ControlLoop::applyCommands() noexcept {
  controller_status_ = pipeline::Status::kOk;
  Command c;
  for (int s = 0; s < num_command_sources_; ++s) {
    while (command_sources_[static_cast<std::size_t>(s)]->tryPop(c)) {
      ++stats_.commands_applied;
      if (c.kind == static_cast<std::uint8_t>(CommandKind::kObjectTarget)) {
        controller_.setObjectTarget(poseOf(c));
      } else if (c.kind == static_cast<std::uint8_t>(CommandKind::kCommandModes)) {
        const auto part = [&](std::uint8_t bit) {
          return (c.mode & bit) != 0 ? op::CommandMode::kTwist : op::CommandMode::kPose;
        };
        controller_.setCommandModes(c.hand, part(kRotationTwist), part(kTranslationTwist));
      } else if (c.kind == static_cast<std::uint8_t>(CommandKind::kHandTarget)) {
        noteController(
            controller_.setHandTarget(c.hand == 0 ? pipeline::kLeft : pipeline::kRight, poseOf(c)));
      } else {
        const Request r = toRequest(c).value_or(Request::kNone);
        if (r != Request::kNone) {
          pending_request_ = r;
          pending_seq_ = c.seq;
        }
      }
    }
  }
  if (pending_request_ != Request::kNone) {
    changeMode(pending_request_);
    pending_request_ = Request::kNone;
  }
}

void ControlLoop::changeMode(Request request) noexcept {
  const Mode from = sm_.mode();
  // A grasp SEIKO cannot hold is refused with the limit it breaks: the arms stay as they are.
  if (request == Request::kBimanual && sm_.allowed(request)) {
    const seiko::GraspVerdict grasp = controller_.checkGrasp();
    if (!grasp.holdable()) {
      sm_.refuse(request, grasp, stats_.cycles, pending_seq_);
      return;
    }
  }
  if (!sm_.request(request, stats_.cycles, pending_seq_)) return;
  in_.mode = sm_.mode();
  if (from == Mode::kFault) {
    noteController(controller_.resetToMeasured(in_));
    bool devices_reset = true;
    for (int a = 0; a < 2; ++a) {
      devices_reset = devices_.arms[a]->reset().ok() && devices_reset;
      arm_fresh_[a] = FreshnessTracker{};
      if (devices_.haptics[a] != nullptr) {
        devices_reset = devices_.haptics[a]->reset().ok() && devices_reset;
        haptic_fresh_[a] = FreshnessTracker{};
      }
    }
    stats_.consecutive_overruns = 0;
    // A device that refuses its reset keeps its fault: so does the loop.
    if (!devices_reset) {
      sm_.fault(FaultCode::kHalError, 300, stats_.cycles);
      return;
    }
  }
  noteController(controller_.enterMode(from, sm_.mode(), in_));
}

void ControlLoop::runController() noexcept {
  in_.mode = sm_.mode();
  if (sm_.faulted()) return;  // the hold below needs no controller
  controller_.cycle(in_, out_);
  noteController(out_.status);
}

// Checks in order of severity; the first failing check names the fault.
void ControlLoop::checkSafety(bool overrun) noexcept {
  verdict_ = SafetyVerdict{};
  stats_.consecutive_overruns = overrun ? stats_.consecutive_overruns + 1 : 0;
  for (int a = 0; a < 2 && verdict_.ok(); ++a) {
    const auto d = static_cast<std::uint16_t>(a);
    const hal::StatusCode code = arm_status_[a].code();
    if (code == hal::StatusCode::kFault || code == hal::StatusCode::kCommunication) {
      verdict_ = {FaultCode::kHalError, d};
    } else if (arm_fresh_[a].stale() >= safety_.stale_cycles) {
      verdict_ = {FaultCode::kStaleArmState, d};
    } else if (arm_status_[a].ok() && !finiteState(in_.arm[a])) {
      verdict_ = {FaultCode::kNonFinite, d};
    } else if (arm_status_[a].ok()) {
      const int j = jointLimitBreach(in_.arm[a], devices_.arms[a]->limits(), safety_);
      if (j >= 0) verdict_ = {FaultCode::kJointLimit, static_cast<std::uint16_t>(10 * a + j)};
    }
    if (verdict_.ok() && devices_.haptics[a] != nullptr && haptic_fresh_[a].seen()) {
      if (haptic_fresh_[a].stale() >= safety_.stale_cycles) {
        verdict_ = {FaultCode::kStaleHapticState, d};
      } else if (haptic_status_[a].ok() && !finiteState(in_.haptic[a])) {
        verdict_ = {FaultCode::kNonFinite, static_cast<std::uint16_t>(100 + a)};
      }
    }
  }
  if (verdict_.ok() && !sm_.faulted()) {
    for (int a = 0; a < 2; ++a) {
      if (!out_.tau[a].allFinite()) verdict_ = {FaultCode::kNonFinite, 200};
    }
    if (out_.seiko_ran && out_.seiko.consecutive_failures >= safety_.seiko_failure_cycles) {
      verdict_ = {FaultCode::kSeikoFailure, static_cast<std::uint16_t>(out_.seiko.qp_status)};
    }
    if (verdict_.ok() && !pipeline::ok(controller_status_)) {
      verdict_ = {FaultCode::kRejectedUpdate, static_cast<std::uint16_t>(controller_status_)};
    }
  }
  if (verdict_.ok() &&
      stats_.consecutive_overruns >= static_cast<std::uint64_t>(safety_.overrun_cycles)) {
    verdict_ = {FaultCode::kMissedDeadlines, 0};
  }
  if (!verdict_.ok()) sm_.fault(verdict_.fault, verdict_.detail, stats_.cycles);
  // Remember the last state and feed-forward that passed every check: the hold uses them.
  for (int a = 0; a < 2; ++a) {
    if (!sm_.faulted() && arm_status_[a].ok()) {
      last_valid_arm_[a] = in_.arm[a];
      if (out_.tau_hold_ff[a].allFinite()) hold_ff_[a] = out_.tau_hold_ff[a];
    }
  }
}

void ControlLoop::writeHals() noexcept {
  for (int a = 0; a < 2; ++a) {
    hal::ArmCommand cmd;
    if (sm_.faulted()) {
      const hal::JointVector& dq = finiteState(in_.arm[a]) ? in_.arm[a].dq : last_valid_arm_[a].dq;
      cmd.tau_d = dampedHold(hold_ff_[a], dq, safety_.hold_damping, in_.tau_max[a]);
      // Enter the hold at the torque rate the drives accept (the FCI rejects faster changes).
      const double step = devices_.arms[a]->limits().dtau_max * period_;
      for (int j = 0; j < hal::kArmJoints; ++j) {
        cmd.tau_d(j) = std::clamp(cmd.tau_d(j), out_.tau[a](j) - step, out_.tau[a](j) + step);
      }
      out_.tau[a] = cmd.tau_d;
    } else {
      cmd.tau_d = out_.tau[a];
    }
    cmd.sequence = in_.arm[a].sequence;
    if (!devices_.arms[a]->write(cmd).ok()) ++stats_.hal_write_failures;
    if (devices_.haptics[a] != nullptr) {
      hal::HapticCommand h;
      h.enable = !sm_.faulted();
      if (!sm_.faulted()) {
        h.force = out_.haptic_force[a];
        h.torque = out_.haptic_torque[a];
      }
      if (!devices_.haptics[a]->write(h).ok()) ++stats_.hal_write_failures;
    }
  }
}

void ControlLoop::accumulate() noexcept {
  ++stats_.cycles;
  for (int a = 0; a < 2; ++a) {
    const hal::JointVector& limit = in_.tau_max[a];
    // The joint delivers the command plus the gravity a compensating backend adds: the limits
    // (and so these ratios) are on that total. In a fault the hold command is what is sent.
    const hal::JointVector& tau = sm_.faulted() ? out_.tau[a] : out_.tau_total[a];
    const seiko::Vector14& configured = controller_.seikoSolver().config().torque_limit_ratio;
    for (int j = 0; j < hal::kArmJoints; ++j) {
      const double ratio = std::abs(tau(j)) / limit(j);
      stats_.max_torque_ratio = std::max(stats_.max_torque_ratio, ratio);
      stats_.max_configured_torque_ratio =
          std::max(stats_.max_configured_torque_ratio, ratio / configured(hal::kArmJoints * a + j));
    }
    stats_.max_shoulder_torque_ratio =
        std::max(stats_.max_shoulder_torque_ratio, std::abs(tau(kShoulder)) / shoulderLimit(a));
  }
  if (out_.seiko_ran) {
    stats_.seiko_us.add(1e-3 * static_cast<double>(out_.seiko_ns));
    if (!out_.seiko.success) ++stats_.seiko_failures;
    stats_.sqp_iterations.add(out_.seiko.sqp_iterations);
    if (out_.seiko.sqp_stop == seiko::SqpStop::kTimeBudget) ++stats_.seiko_budget_stops;
    if (out_.seiko.soft) ++stats_.seiko_soft_cycles;
    if (!out_.seiko.diagnosis.holdable()) stats_.seiko_diagnosis = out_.seiko.diagnosis;
    if (sm_.mode() == Mode::kBimanual) {
      stats_.max_equilibrium_residual =
          std::max(stats_.max_equilibrium_residual, out_.seiko.equilibrium_residual);
    }
  }
  stats_.cycle_us.add(1e-3 * static_cast<double>(hal::monotonicNs() - cycle_start_ns_));
}

double ControlLoop::shoulderLimit(int arm) const noexcept {
  const int j = hal::kArmJoints * arm + kShoulder;
  return controller_.seikoSolver().config().torque_limit_ratio(j) * in_.tau_max[arm](kShoulder);
}

void ControlLoop::pushTelemetry() noexcept {
  if (telemetry_ == nullptr) return;
  while (events_published_ < sm_.eventCount()) {
    const std::uint64_t i = std::max(events_published_, sm_.firstEvent());
    telemetry_->pushEvent(toEventSample(sm_.event(i), cycle_start_ns_));
    events_published_ = i + 1;
  }
  if (!telemetry_->wanted(stats_.cycles)) return;
  TelemetrySample s;
  fillTelemetry(s);
  if (!telemetry_->push(s)) ++stats_.telemetry_drops;
}

void ControlLoop::fillTelemetry(TelemetrySample& s) const noexcept {
  s.cycle = stats_.cycles;
  s.stamp_ns = cycle_start_ns_;
  s.mode = sm_.mode();
  for (int a = 0; a < 2; ++a) {
    ArmTelemetry& t = s.arms[static_cast<std::size_t>(a)];
    for (int j = 0; j < hal::kArmJoints; ++j) {
      const auto k = static_cast<std::size_t>(j);
      t.q[k] = in_.arm[a].q(j);
      t.dq[k] = in_.arm[a].dq(j);
      t.tau_measured[k] = in_.arm[a].tau_J(j);
      t.tau_commanded[k] = out_.tau[a](j);
      t.tau_limit[k] = in_.tau_max[a](j);
    }
    t.clamp_mask = out_.clamp_mask[a];
    t.clamps_total = out_.torque_clamps + out_.rate_clamps;
    copyPose(out_.X_W_H_commanded[a], t.position_hand_commanded_W, t.orientation_hand_commanded_W);
    copyPose(out_.X_W_H_adapted[a], t.position_hand_adapted_W, t.orientation_hand_adapted_W);
  }
  copyPose(out_.X_W_O_commanded, s.object.position_commanded_W, s.object.orientation_commanded_W);
  copyPose(out_.X_W_O_adapted, s.object.position_adapted_W, s.object.orientation_adapted_W);
  copyPose(out_.X_W_O_measured, s.object.position_measured_W, s.object.orientation_measured_W);
  for (int d = 0; d < 2; ++d) {
    const op::DeviceMapping& m = controller_.deviceMapping(d);
    s.object.command_modes[static_cast<std::size_t>(d)] = static_cast<std::uint8_t>(
        (m.rotation == op::CommandMode::kTwist ? kRotationTwist : 0) |
        (m.translation == op::CommandMode::kTwist ? kTranslationTwist : 0));
  }
  for (int i = 0; i < 6; ++i) {
    s.object.wrench_left_C[static_cast<std::size_t>(i)] = out_.lambda_L(i);
    s.object.wrench_right_C[static_cast<std::size_t>(i)] = out_.lambda_R(i);
  }
  s.object.friction_mu = controller_.seikoSolver().config().object.contact.mu;
  s.seiko.solve_time_us = 1e-3 * static_cast<double>(out_.seiko_ns);
  s.seiko.iterations = static_cast<std::uint32_t>(out_.seiko.qp_iterations);
  s.seiko.sqp_iterations = static_cast<std::uint32_t>(out_.seiko.sqp_iterations);
  s.seiko.sqp_stop = static_cast<std::uint8_t>(out_.seiko.sqp_stop);
  s.seiko.diagnosis[0] = '\0';
  if (!out_.seiko.diagnosis.holdable()) {
    seiko::describe(out_.seiko.diagnosis, s.seiko.diagnosis.data(), s.seiko.diagnosis.size());
  }
  s.seiko.active_constraints = static_cast<std::uint32_t>(out_.seiko.active_inequalities);
  s.seiko.equilibrium_residual = out_.seiko.equilibrium_residual;
  s.seiko.status = static_cast<std::int32_t>(out_.seiko.qp_status);
  s.seiko.consecutive_failures = static_cast<std::uint32_t>(out_.seiko.consecutive_failures);
  s.loop.cycle_time_us = stats_.cycle_us.count() > 0 ? stats_.cycle_us.quantile(1.0) : 0.0;
  s.loop.cycle_time_max_us = stats_.cycle_us.max();
  s.loop.overruns = stats_.consecutive_overruns;
  s.loop.commands_accepted = stats_.commands_applied;
}

}  // namespace bimanual::firmware

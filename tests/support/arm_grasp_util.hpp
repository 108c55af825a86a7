// Test/bench helper: both arms grasp the box with their pads using a joint PD around an IK pose,
// the sim's gravity compensation (FCI-like SimArm) and a squeeze force mapped with J^T. Not the
// project's controller: a minimal, independent driver for physics tests and the benchmark.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>

#include "bimanual/sim_hal/devices/sim_arm.hpp"
#include "bimanual/sim_hal/world/kinematics.hpp"
#include "bimanual/sim_hal/world/world.hpp"

namespace bimanual::sim::test {

class ArmGraspDriver {
 public:
  // Computes the grasp poses: pad contact frames on the box's +-y faces, `lift` m above the
  // start, pads `gap` m outside the faces (negative = pressed in).
  bool init(SimWorld& w, double squeeze_force, std::string& error) {
    world_ = &w;
    squeeze_ = squeeze_force;
    const SE3 box = w.boxPose();
    const double half = 0.5 * w.config().box.size.y();
    for (int i = 0; i < 2; ++i) {
      arms_[static_cast<std::size_t>(i)] = std::make_unique<SimArm>(w, i);
      SimArm& a = *arms_[static_cast<std::size_t>(i)];
      if (!a.open() || !a.configure() || !a.start()) {
        error = "arm start failed";
        return false;
      }
      const model::ArmModel& m = w.nominalModel(i);
      const double side = i == 0 ? 1.0 : -1.0;  // left arm takes the +y face
      const Vector3 z = -side * box.R.col(1);
      double best = 1e9;
      for (int cand = 0; cand < 4; ++cand) {
        const Vector3 x =
            Eigen::AngleAxisd(cand * M_PI / 2, z) * (box.R.col(2).cross(z)).normalized();
        SE3 target;
        target.R.col(0) = x;
        target.R.col(1) = z.cross(x);
        target.R.col(2) = z;
        target.p = box.p - z * half;
        JointVector q;
        const double res = solveFramePoseIk(m, w.handFrame(), target, w.armTruth(i).q, q, 2000);
        if (res < best) {
          best = res;
          q_grasp_[static_cast<std::size_t>(i)] = q;
          target_[static_cast<std::size_t>(i)] = target;
        }
      }
      if (best > 2e-4) {
        error = "no IK solution for arm " + std::to_string(i) + " (residual " +
                std::to_string(best) + ")";
        return false;
      }
      q_start_[static_cast<std::size_t>(i)] = w.armTruth(i).q;
    }
    return true;
  }

  // Lift target (metres above the grasp pose) for later; IK computed at init-time call.
  bool setLift(double lift, std::string& error) {
    for (int i = 0; i < 2; ++i) {
      SE3 t = target_[static_cast<std::size_t>(i)];
      t.p.z() += lift;
      JointVector q;
      const double res = solveFramePoseIk(world_->nominalModel(i), world_->handFrame(), t,
                                          q_grasp_[static_cast<std::size_t>(i)], q, 2000);
      if (res > 2e-4) {
        error = "no IK for the lifted pose";
        return false;
      }
      q_lift_[static_cast<std::size_t>(i)] = q;
    }
    return true;
  }

  // One control cycle at time t: approach [0, t_reach), squeeze from t_reach, lift over
  // [t_lift, t_lift + 1 s) when setLift was called.
  void cycle(double t, double t_reach, double t_lift) noexcept {
    for (int i = 0; i < 2; ++i) {
      const auto k = static_cast<std::size_t>(i);
      SimArm& a = *arms_[k];
      hal::ArmState s;
      if (!a.read(s)) continue;
      const double u = std::clamp(t / t_reach, 0.0, 1.0);
      JointVector qd = q_start_[k] + u * (q_grasp_[k] - q_start_[k]);
      if (has_lift_ && t > t_lift) {
        const double v = std::clamp(t - t_lift, 0.0, 1.0);
        qd = q_grasp_[k] + v * (q_lift_[k] - q_grasp_[k]);
      }
      JointVector kp, kd;
      kp << 300, 300, 300, 300, 60, 60, 30;
      kd << 25, 25, 25, 25, 4, 4, 2;
      hal::ArmCommand cmd;
      cmd.tau_d = kp.cwiseProduct(qd - s.q) - kd.cwiseProduct(s.dq);
      if (t >= t_reach) {
        const model::ArmModel& m = world_->nominalModel(i);
        JointFrames X;
        chainForwardKinematics(m, s.q, X);
        const SE3 H = chainFramePose(m, X, world_->handFrame());
        const auto J = chainPointJacobian(m, X, hal::kArmJoints - 1, H.p);
        Vector6 F = Vector6::Zero();
        const double ramp = std::clamp((t - t_reach) / 0.2, 0.0, 1.0);
        F.tail<3>() = ramp * squeeze_ * H.R.col(2);  // the pad pushes along its z
        // Carry half the box's weight as a feedforward once lifting.
        if (has_lift_ && t > t_lift) F.tail<3>() += Vector3(0, 0, 0.5 * world_->boxMass() * 9.81);
        cmd.tau_d += J.transpose() * F;
      }
      cmd.sequence = s.sequence;
      (void)a.write(cmd);
    }
  }
  void enableLift() { has_lift_ = true; }
  SimArm& arm(int i) { return *arms_[static_cast<std::size_t>(i)]; }

 private:
  SimWorld* world_ = nullptr;
  double squeeze_ = 0.0;
  bool has_lift_ = false;
  std::array<std::unique_ptr<SimArm>, 2> arms_;
  std::array<JointVector, 2> q_start_, q_grasp_, q_lift_;
  std::array<SE3, 2> target_;
};

}  // namespace bimanual::sim::test

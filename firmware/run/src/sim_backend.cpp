#include "bimanual/firmware/run/sim_backend.hpp"

#include <cmath>
#include <stdexcept>

#include "bimanual/control/urdf/urdf_loader.hpp"

namespace bimanual::firmware {
namespace {

// Elbows out, wrists turned towards the object between the arms: a start SEIKO's IK converges
// from for objects in front of and between the two bases (left base at W, right at -y).
hal::JointVector initialGuess(int arm) {
  hal::JointVector q;
  if (arm == pipeline::kLeft) {
    q << -0.3, -0.2, 0.0, -2.0, -1.5, 1.6, 0.0;
  } else {
    q << 0.3, -0.2, 0.0, -2.0, 1.5, 1.6, 0.0;
  }
  return q;
}

SE3 padFacing(const Vector3& position, const Vector3& z_into_object) {
  SE3 X;
  X.R.col(0) = Vector3::UnitX();
  X.R.col(2) = z_into_object;
  X.R.col(1) = X.R.col(2).cross(X.R.col(0));
  X.p = position;
  return X;
}

}  // namespace

// The left arm stands at W's origin and the right one at -y: the left pad sits on the object's
// +y face looking along -y, the right pad on the -y face looking along +y.
SE3 leftGraspPose(const Vector3& centre, double width) {
  return padFacing(centre + Vector3(0.0, 0.5 * width, 0.0), -Vector3::UnitY());
}
SE3 rightGraspPose(const Vector3& centre, double width) {
  return padFacing(centre - Vector3(0.0, 0.5 * width, 0.0), Vector3::UnitY());
}

void graspConfiguration(const model::ArmModel& left, const model::ArmModel& right,
                        const char* hand_frame, const Vector3& centre, double width,
                        hal::JointVector& q_left, hal::JointVector& q_right) {
  seiko::SeikoConfig ik;
  ik.dt = 0.01;              // large steps: this is an offline solve
  ik.weights.posture = 0.0;  // only the hand targets matter
  ik.torque_cost = false;
  seiko::Seiko solver(left, right, ik, hand_frame);
  seiko::Vector14 q0;
  q0 << initialGuess(pipeline::kLeft), initialGuess(pipeline::kRight);
  (void)solver.setMode(seiko::Mode::kIndependent);
  (void)solver.setState(q0, Vector6::Zero(), Vector6::Zero());
  (void)solver.setPostureTarget(q0);
  const SE3 X_W_L = leftGraspPose(centre, width), X_W_R = rightGraspPose(centre, width);
  (void)solver.setHandTarget(seiko::kLeft, X_W_L);
  (void)solver.setHandTarget(seiko::kRight, X_W_R);
  for (int i = 0; i < 4000; ++i) solver.step();
  const double err = std::max((solver.handPose(seiko::kLeft).p - X_W_L.p).norm(),
                              (solver.handPose(seiko::kRight).p - X_W_R.p).norm());
  if (!(err < 5e-4)) {
    throw std::runtime_error("no arm configuration reaches an object at (" +
                             std::to_string(centre.x()) + ", " + std::to_string(centre.y()) + ", " +
                             std::to_string(centre.z()) + ") of width " + std::to_string(width) +
                             " m (hand error " + std::to_string(err) +
                             " m): move the object closer to the arms");
  }
  q_left = solver.q().head<hal::kArmJoints>();
  q_right = solver.q().tail<hal::kArmJoints>();
}

Vector3 SimBackend::objectPosition() const {
  const sim::SimConfig& c = world->config();
  double mass = world->boxMass();
  Vector3 sum = mass * world->boxComPosition();
  for (int i = 0; i < world->extraBoxCount(); ++i) {
    const double m = c.extra_boxes[static_cast<std::size_t>(i)].mass;
    sum += m * world->extraBoxComPosition(i);
    mass += m;
  }
  return sum / mass;
}

LoopDevices SimBackend::devices() const {
  LoopDevices d;
  for (int i = 0; i < 2; ++i) {
    d.arms[static_cast<std::size_t>(i)] = arms[i].get();
    d.haptics[static_cast<std::size_t>(i)] = haptics[i].get();
  }
  return d;
}

namespace {

void check(const hal::Status& status, const char* device, const char* what) {
  if (!status.ok()) {
    throw std::runtime_error(std::string(device) + ": " + what + " failed: " + status.reason());
  }
}

// The simulation has the left base at W and the right one at (0, -arm_spacing, 0), both upright.
void checkPlacement(const SystemConfig& system) {
  const RobotConfig& robot = system.robot;
  if (!robot.X_W_base_left.isApprox(SE3::Identity(), 1e-12) ||
      !robot.X_W_base_right.R.isApprox(Matrix3::Identity(), 1e-12) ||
      robot.X_W_base_right.p.x() != 0.0 || robot.X_W_base_right.p.z() != 0.0) {
    throw std::runtime_error(system.source +
                             ": the simulation places the right base at (0, -spacing, 0) with the "
                             "left base at W; other placements are not simulated");
  }
}

}  // namespace

SimBackend makeSimBackend(const Scenario& scenario, const model::ArmModel& left,
                          const model::ArmModel& right) {
  return makeSimBackend(scenario, scenario.sim, left, right);
}

SimBackend makeSimBackend(const Scenario& scenario, sim::SimConfig config,
                          const model::ArmModel& left, const model::ArmModel& right) {
  checkPlacement(scenario.system);
  const char* hand_frame = scenario.system.robot.hand_frame.c_str();
  if (scenario.start_grasped) {
    graspConfiguration(left, right, hand_frame, scenario.graspCentre(), scenario.graspWidth(),
                       config.arms[0].q_init, config.arms[1].q_init);
  } else if (scenario.pregrasp.enabled) {
    const ScenarioPregrasp& p = scenario.pregrasp;
    graspConfiguration(left, right, hand_frame, scenario.graspCentre() + Vector3(0, 0, p.lift),
                       scenario.graspWidth() + 2.0 * p.opening, config.arms[0].q_init,
                       config.arms[1].q_init);
  }
  SimBackend b;
  try {
    b.world = sim::SimWorld::create(config);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("simulation: ") + e.what());
  }
  for (int i = 0; i < 2; ++i) {
    b.arms[i] = std::make_unique<sim::SimArm>(*b.world, i);
    b.haptics[i] = std::make_unique<sim::SimHaptic>(*b.world, i);
    for (hal::ArmInterface* a : {static_cast<hal::ArmInterface*>(b.arms[i].get())}) {
      check(a->open(), a->name(), "open");
      check(a->configure(), a->name(), "configure");
      check(a->start(), a->name(), "start");
    }
    hal::HapticInterface* h = b.haptics[i].get();
    check(h->open(), h->name(), "open");
    check(h->configure(), h->name(), "configure");
    check(h->start(), h->name(), "start");
  }
  return b;
}

model::ArmModel loadArmModel(const RobotConfig& robot, const SE3& X_W_base,
                             urdf::LoadNotes* notes) {
  urdf::ChainSpec spec;
  spec.urdf_path = robot.urdf_path;
  spec.base_link = robot.base_link;
  spec.tip_link = robot.hand_frame;
  spec.X_W_base = X_W_base;
  spec.gravity_W = robot.gravity_W;
  spec.lumped_joints = robot.lumped_joints;
  return urdf::loadArm(spec, notes);
}

namespace {
Vector3 boxCom(const sim::SimWorld& w, int i) {
  return i == 0 ? w.boxComPosition() : w.extraBoxComPosition(i - 1);
}
}  // namespace

void ObjectWatch::begin(const sim::SimWorld& world) {
  start = world.boxComPosition();
  boxes = 1 + world.extraBoxCount();
  const SE3 X_L_W = world.padContactPose(0).inverse();
  for (int i = 0; i < boxes; ++i) {
    start_W[static_cast<std::size_t>(i)] = boxCom(world, i);
    p_L_start[static_cast<std::size_t>(i)] = X_L_W * boxCom(world, i);
  }
}

void ObjectWatch::observe(const sim::SimWorld& world, bool holding) {
  const SE3 X_L_W = world.padContactPose(0).inverse();
  for (int i = 0; i < boxes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector3 p = boxCom(world, i);
    if (holding) {
      max_slip = std::max(max_slip, (X_L_W * p - p_L_start[k]).norm());
    } else {
      p_L_start[k] = X_L_W * p;  // slip counts from the grasp on
    }
    if (p.z() < start_W[k].z() - 0.1) dropped = true;
  }
  if (!world.healthy()) dropped = true;
  // The pads' real contact wrenches against the real friction coefficient (>= 1 is sliding),
  // while the object is held: an approach's first touch may slide by design.
  // The normal force counts all the time (an approach's push too).
  for (int pad = 0; pad < 2; ++pad) {
    const Vector6& w = world.padContactWrench(pad);  // object on pad, pad axes
    const double normal = -w(5);
    // One-step contact impulses (a new contact point) are not a squeeze: low-pass first.
    double& f = normal_filtered[static_cast<std::size_t>(pad)];
    f += world.config().dt / kNormalForceTimeConstant * (normal - f);
    max_normal_force = std::max(max_normal_force, f);
    if (holding && normal > 10.0) {  // a grasp, not the first touch
      const double tangential = std::hypot(w(3), w(4));
      max_friction_ratio = std::max(max_friction_ratio, tangential / (mu * normal));
    }
  }
}

pipeline::ControllerConfig controllerConfigFor(const Scenario& s, bool seiko_enabled) {
  pipeline::ControllerConfig c;
  c.seiko = s.system.seiko;
  c.fic = s.system.fic;
  c.seiko_enabled = seiko_enabled;
  c.admittance_enabled = s.admittance;
  c.object_mass = s.model.mass;
  c.admittance = s.admittance_config;
  c.period = s.system.loop.period;
  c.dtau_max = s.system.dtau_max;
  c.op = s.system.op;  // config/operator.yaml: twist mode, so the small workspace goes anywhere
  // CoM in the left hand frame of the start grasp (the object frame O has L's axes).
  const SE3 X_W_L = leftGraspPose(s.graspCentre(), s.graspWidth());
  c.p_L_com = X_W_L.inverse() * (s.object.position + s.model.com_offset);
  return c;
}

}  // namespace bimanual::firmware

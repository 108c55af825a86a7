// ODE world: arms from the URDF, pads, box, table, contacts, measured signals.
// Settings as docs/sim_scripts.md ("World") records them, measured on ODE 0.16 (parameters as in
// the ODE manual, http://ode.org/wiki/index.php/Manual): dWorldStep at 1 ms, world ERP 0.2 /
// CFM 1e-10, soft contacts (Approx1, soft_erp 0.2, soft_cfm 1e-5, 4 per pair), pads as geoms on
// the link7 body, bodies at their CoM, arms built at mid-range so that hinge stops stay within
// +-pi, contact-joint feedback read before the contact group is emptied.
#include "bimanual/sim_hal/world/world.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "bimanual/control/model/inertia.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/sim_hal/world/kinematics.hpp"

namespace bimanual::sim {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

// ODE needs a physical mass: a body whose principal moments violate the triangle inequality (the
// URDF loader accepts it with a warning) is refused, or replaced by the nearest consistent inertia
// when sim.yaml asks for it (docs/robots.md).
Matrix3 consistentInertia(const Matrix3& I, const std::string& joint, const SimConfig& cfg) {
  const Vector3 m = model::principalMoments(I);
  if (model::satisfiesTriangleInequality(m)) return I;
  if (!cfg.nearest_consistent_inertia) {
    fail("sim: the body moved by " + joint + " in " + cfg.urdf_path +
         " has an inertia that violates the triangle inequality (principal moments " +
         std::to_string(m(0)) + " + " + std::to_string(m(1)) + " < " + std::to_string(m(2)) +
         " kg m^2): ODE needs a physical mass; fix the URDF, or set arm_inertia: "
         "nearest_consistent in sim.yaml to simulate the nearest consistent inertia");
  }
  return model::nearestConsistentInertia(I);
}

constexpr int kMaxContactJoints = 128;
constexpr int kMaxContactsPerPair = 8;
constexpr double kMaxSaneVelocity = 1e3;  // m/s or rad/s: beyond this the sim has blown up

enum class GeomKind : std::uint8_t { kPad, kBox, kTable, kFloor, kFixture };
struct GeomTag {
  GeomKind kind = GeomKind::kFloor;
  int index = 0;
};

struct ContactRecord {
  dJointFeedback fb;
  dBodyID b1 = nullptr, b2 = nullptr;
  int pad1 = -1, pad2 = -1;
};

void toOde(const Matrix3& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0.0;
  }
}
Matrix3 fromOde(const dReal* R) {
  Matrix3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[4 * r + c];
  return M;
}
Vector3 vec(const dReal* v) { return Vector3(v[0], v[1], v[2]); }

SE3 bodyPose(dBodyID b) { return SE3{fromOde(dBodyGetRotation(b)), vec(dBodyGetPosition(b))}; }

void initOdeOnce() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
}

}  // namespace

struct SimWorld::Impl {
  SimConfig cfg;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;

  std::array<model::ArmModel, kNumArms> nominal, plant;
  int hand_frame = -1;
  std::vector<std::string> notes;  // what of the URDF is not simulated (SimWorld::notes)
  struct Arm {
    std::array<dBodyID, hal::kArmJoints> body{};
    std::array<dJointID, hal::kArmJoints> hinge{};
    std::array<dJointID, hal::kArmJoints>
        motor{};  // armature/friction rows (nullptr when both are 0)
    JointVector q_build = JointVector::Zero();
    JointVector tau_cmd = JointVector::Zero();
    ArmTruth truth;
  };
  std::array<Arm, kNumArms> arms;

  struct Pad {
    dBodyID body = nullptr;
    dGeomID geom = nullptr;
    SE3 X_body_contact;  // contact frame in the body frame (body origin = CoM)
    Vector6 wrench = Vector6::Zero();
    Vector6 wrench_W_at_contact = Vector6::Zero();  // W axes, about the contact origin
    int count = 0;
    Vector3 f_add = Vector3::Zero(), t_add = Vector3::Zero();
  };
  std::array<Pad, kNumArms> pads;

  dBodyID box = nullptr;
  dGeomID box_geom = nullptr;
  std::array<dBodyID, kMaxExtraBoxes> extra_box{};
  int extra_count = 0;
  Vector3 box_f_add = Vector3::Zero(), box_t_add = Vector3::Zero();
  // Pushes on the hands (kArms), applied at the hand frame's origin during the next step.
  std::array<Vector3, kNumArms> hand_f_add{Vector3::Zero(), Vector3::Zero()};
  std::array<Vector3, kNumArms> hand_f_applied{Vector3::Zero(), Vector3::Zero()};
  Vector3 local_force = Vector3::Zero();
  dGeomID table_geom = nullptr, floor_geom = nullptr;

  // pads, box, table, floor, extra boxes, fixtures
  std::array<GeomTag, 5 + kMaxExtraBoxes + kMaxFixtures> tags;
  std::array<ContactRecord, kMaxContactJoints> records;
  int num_records = 0;
  std::uint64_t dropped = 0;

  std::array<HapticDeviceSim, kNumDevices> devices;
  std::optional<RemoteOperatorScript> remote;
  std::optional<LocalOperatorScript> local;

  struct Hook {
    StepHook fn = nullptr;
    void* ctx = nullptr;
  };
  std::array<Hook, 8> hooks{};

  double t = 0.0;
  std::uint64_t steps = 0;
  bool healthy = true;
  const char* fault = "";

  ~Impl() {
    if (contact_group) dJointGroupDestroy(contact_group);
    if (space) dSpaceDestroy(space);  // destroys the geoms it holds
    if (world) dWorldDestroy(world);  // destroys bodies and joints
  }

  void build();  // throws std::runtime_error naming what is wrong
  void buildArm(int i);
  void noteGeometry(const urdf::LoadNotes& loaded);
  void buildFreePad(int i);
  dJointID configureJointPlant(dBodyID child, dBodyID parent, const Vector3& axis_W, int j);
  void updateJointPlant(dJointID motor, int j, double dq);
  void buildBoxAndTable();
  void buildFixtures();
  dBodyID buildBox(const BoxConfig& b, GeomTag& tag);
  static void checkPin(const BoxConfig& b, const char* which);
  double boxMu(int index) const {
    return index == 0 ? cfg.box.mu : cfg.extra_boxes[static_cast<std::size_t>(index - 1)].mu;
  }
  void setArmConfiguration(int i, const JointVector& q, const JointVector& dq);
  void readArm(int i);
  void collide();
  static void nearCallback(void* data, dGeomID o1, dGeomID o2);
  void addContact(const dContactGeom& cg, dBodyID b1, dBodyID b2, int pad1, int pad2, double mu);
  void accumulateWrenches();
  SE3 padContactPose(int i) const {
    return bodyPose(pads[static_cast<std::size_t>(i)].body) *
           pads[static_cast<std::size_t>(i)].X_body_contact;
  }
  bool checkHealth();
  void step();
};

// ------------------------------------------------------------------ build

void SimWorld::Impl::build() {
  if (cfg.stepper.iterations < 1 || cfg.stepper.iterations > 1000) {
    fail("sim: stepper.iterations must be within 1..1000");
  }
  if (!(cfg.dt > 0.0) || cfg.dt > 0.01) {
    fail("sim: dt must be in (0, 0.01] s");
  }
  if (const std::string e = hapticDelayError(cfg.haptic, cfg.dt); !e.empty()) {
    fail("sim: haptic.command_delay/feedback_delay: " + e);
  }
  if (cfg.contact.max_contacts_per_pair < 1 ||
      cfg.contact.max_contacts_per_pair > kMaxContactsPerPair) {
    fail("sim: contact.max_contacts_per_pair must be within 1..8");
  }
  if ((cfg.pad_size.array() <= 0.0).any()) {
    fail("sim: pad_size must be positive");
  }
  if (cfg.extra_boxes.size() > static_cast<std::size_t>(kMaxExtraBoxes)) {
    fail("sim: at most " + std::to_string(kMaxExtraBoxes) + " extra boxes");
  }
  for (const BoxConfig& b : cfg.extra_boxes) {
    if ((b.size.array() <= 0.0).any() || !(b.mass > 0.0) || !(b.mu >= 0.0)) {
      fail("sim: an extra box needs a positive size and mass and a mu >= 0");
    }
  }
  if (cfg.box_enabled) checkPin(cfg.box, "box");
  for (const BoxConfig& b : cfg.extra_boxes) checkPin(b, "an extra box");
  if (cfg.fixtures.size() > static_cast<std::size_t>(kMaxFixtures)) {
    fail("sim: at most " + std::to_string(kMaxFixtures) + " fixtures");
  }
  for (const FixtureConfig& f : cfg.fixtures) {
    if (!((f.size.array() > 0.0).all() && f.position.allFinite() && std::isfinite(f.yaw) &&
          f.mu >= 0.0)) {
      fail("sim: a fixture needs a positive size, a finite pose and a mu >= 0");
    }
  }
  initOdeOnce();
  world = dWorldCreate();
  dWorldSetGravity(world, cfg.gravity.x(), cfg.gravity.y(), cfg.gravity.z());
  dWorldSetERP(world, 0.2);
  dWorldSetCFM(world, 1e-10);
  dWorldSetQuickStepNumIterations(world, cfg.stepper.iterations);
  space = dSimpleSpaceCreate(nullptr);
  contact_group = dJointGroupCreate(0);

  if (cfg.pad_mode == PadMode::kArms) {
    for (int i = 0; i < kNumArms; ++i) {
      buildArm(i);
    }
  } else {
    for (int i = 0; i < kNumArms; ++i) buildFreePad(i);
  }
  buildBoxAndTable();
  for (auto& d : devices) d = HapticDeviceSim(cfg.haptic);
  if (!cfg.remote_script.empty()) {
    remote = RemoteOperatorScript::load(cfg.remote_script);
  }
  if (!cfg.local_script.empty()) {
    local = LocalOperatorScript::load(cfg.local_script);
  }
  for (int i = 0; i < kNumDevices; ++i) {
    HandPose start;
    if (remote) start = remote->at(i, 0.0).pose;
    devices[static_cast<std::size_t>(i)].reset(start);
  }
}

// What of the URDF the world does not simulate, said once: the arms' links carry no collision
// bodies, only the pads (sim.yaml pad_size boxes at the hand frame) touch the object.
void SimWorld::Impl::noteGeometry(const urdf::LoadNotes& loaded) {
  if (loaded.collisions == 0) return;
  const int n = loaded.collisions, meshes = loaded.collision_meshes;
  notes.push_back(
      "sim: the arms' links are not collision bodies: the URDF's <collision> geometry "
      "on them (" +
      std::to_string(n) + (n == 1 ? " element, " : " elements, ") + std::to_string(meshes) +
      (meshes == 1 ? " mesh" : " meshes") +
      ") is not used; the arms touch the object only through their pads (sim.yaml "
      "pad_size boxes at the hand frame)");
}

void SimWorld::Impl::buildArm(int i) {
  const auto ai = static_cast<std::size_t>(i);
  urdf::ChainSpec spec;
  spec.urdf_path = cfg.urdf_path;
  spec.base_link = cfg.base_link;
  spec.tip_link = cfg.hand_frame;
  spec.lumped_joints = cfg.lumped_joints;
  spec.gravity_W = cfg.gravity;
  spec.X_W_base = SE3::Identity();
  spec.X_W_base.p = Vector3(0.0, i == 0 ? 0.0 : -cfg.arm_spacing, 0.0);
  try {
    urdf::LoadNotes loaded;
    nominal[ai] = urdf::loadArm(spec, &loaded);
    if (i == 0) noteGeometry(loaded);
  } catch (const std::runtime_error& e) {
    fail(std::string("sim: cannot load arm model: ") + e.what());
  }
  hand_frame = nominal[ai].frameIndex(cfg.hand_frame);
  if (hand_frame < 0 || nominal[ai].frames[static_cast<std::size_t>(hand_frame)].parent_joint !=
                            hal::kArmJoints - 1) {
    fail("sim: hand_frame '" + cfg.hand_frame + "' is not a frame on link7 of " + cfg.urdf_path);
  }
  plant[ai] = nominal[ai];
  if (cfg.mismatch.enabled) {
    std::mt19937_64 rng(cfg.seed * 7919u + 17u + static_cast<std::uint64_t>(i));
    std::uniform_real_distribution<double> um(-cfg.mismatch.mass_fraction,
                                              cfg.mismatch.mass_fraction);
    std::uniform_real_distribution<double> uc(-cfg.mismatch.com_fraction,
                                              cfg.mismatch.com_fraction);
    for (auto& b : plant[ai].body) {
      const double s = 1.0 + um(rng);
      b.mass *= s;
      b.I_com *= s;
      for (int k = 0; k < 3; ++k) b.com(k) *= 1.0 + uc(rng);
    }
  }
  Arm& arm = arms[ai];
  const model::ArmModel& m = plant[ai];
  // Build at mid-range: hinge angles are measured from the build pose, wrap at +-pi, and stops
  // beyond +-pi do not work (joint 6 spans 3.77 rad).
  arm.q_build = 0.5 * (m.q_min + m.q_max);
  JointFrames X;
  chainForwardKinematics(m, arm.q_build, X);
  for (int j = 0; j < hal::kArmJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const model::BodyInertia& in = m.body[k];
    if (!(in.mass > 0.0)) {
      fail("sim: body of joint " + m.joint_names[k] + " has no mass");
    }
    const Matrix3 I = consistentInertia(in.I_com, m.joint_names[k], cfg);
    dMass mass;
    dMassSetParameters(&mass, in.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                       I(1, 2));
    if (!dMassCheck(&mass)) {
      fail("sim: inertia of the body of " + m.joint_names[k] + " is not physical");
    }
    dBodyID b = dBodyCreate(world);
    dBodySetMass(b, &mass);
    const Vector3 c = X[k] * in.com;
    dBodySetPosition(b, c.x(), c.y(), c.z());
    dMatrix3 R;
    toOde(X[k].R, R);
    dBodySetRotation(b, R);
    arm.body[k] = b;

    dJointID h = dJointCreateHinge(world, nullptr);
    // (child, parent): +torque drives the child positively and the angle is child-vs-parent.
    dJointAttach(h, b, j == 0 ? nullptr : arm.body[k - 1]);
    const Vector3 a = X[k].R * m.axis[k];
    dJointSetHingeAnchor(h, X[k].p.x(), X[k].p.y(), X[k].p.z());
    dJointSetHingeAxis(h, a.x(), a.y(), a.z());
    const double lo = m.q_min(j) - arm.q_build(j), hi = m.q_max(j) - arm.q_build(j);
    if (lo < -M_PI || hi > M_PI) {
      fail("sim: range of " + m.joint_names[k] + " exceeds 2*pi, ODE hinge stops cannot hold it");
    }
    dJointSetHingeParam(h, dParamLoStop, lo);
    dJointSetHingeParam(h, dParamHiStop, hi);
    arm.hinge[k] = h;
    arm.motor[k] = configureJointPlant(b, j == 0 ? nullptr : arm.body[k - 1], a, j);
  }
  // Pad: a box geom on the link7 body, its outer face on the hand/contact frame.
  Pad& pad = pads[ai];
  pad.body = arm.body[hal::kArmJoints - 1];
  const SE3& X_j_contact = m.frames[static_cast<std::size_t>(hand_frame)].X_joint_frame;
  const Vector3 com = m.body[hal::kArmJoints - 1].com;
  pad.X_body_contact = SE3{X_j_contact.R, X_j_contact.p - com};
  pad.geom = dCreateBox(space, cfg.pad_size.x(), cfg.pad_size.y(), cfg.pad_size.z());
  dGeomSetBody(pad.geom, pad.body);
  const Vector3 centre = X_j_contact * Vector3(0.0, 0.0, -0.5 * cfg.pad_size.z()) - com;
  dGeomSetOffsetPosition(pad.geom, centre.x(), centre.y(), centre.z());
  dMatrix3 Rp;
  toOde(X_j_contact.R, Rp);
  dGeomSetOffsetRotation(pad.geom, Rp);
  tags[ai] = GeomTag{GeomKind::kPad, i};
  dGeomSetData(pad.geom, &tags[ai]);

  setArmConfiguration(i, cfg.arms[ai].q_init.cwiseMax(m.q_min).cwiseMin(m.q_max),
                      JointVector::Zero());
}

// Armature a and viscous friction b as one implicit joint-space term, using a one-axis angular
// motor (its own joint, so that it does not interfere with the hinge's stop row) as a soft
// velocity constraint on the hinge rate: with CFM = 1/kd the motor row produces -kd (dq' - v_t)
// evaluated at the NEW velocity dq'. kd = a/h + b and v_t = (a/h) dq / kd give
//   -(a/h)(dq' - dq) - b dq'  =  -a * ddq - b * dq',
// i.e. a rotor inertia a on the joint's own axis (M + diag(a), the textbook armature) and
// implicit viscous damping. ODE has no rotor inertia; explicit PD at 1 ms needs it (ode.md).
// At an active joint stop the stop row takes over and the term is absent.
dJointID SimWorld::Impl::configureJointPlant(dBodyID child, dBodyID parent, const Vector3& axis_W,
                                             int j) {
  const double a = cfg.plant.armature(j), b = cfg.plant.viscous(j);
  if (a <= 0.0 && b <= 0.0) return nullptr;
  const double kd = a / cfg.dt + b;
  dJointID m = dJointCreateAMotor(world, nullptr);
  dJointAttach(m, child, parent);
  dJointSetAMotorMode(m, dAMotorUser);
  dJointSetAMotorNumAxes(m, 1);
  dJointSetAMotorAxis(m, 0, 1, axis_W.x(), axis_W.y(), axis_W.z());  // fixed in the child
  dJointSetAMotorParam(m, dParamCFM, 1.0 / kd);
  dJointSetAMotorParam(m, dParamFMax, 1e6);
  dJointSetAMotorParam(m, dParamVel, 0.0);
  return m;
}

void SimWorld::Impl::updateJointPlant(dJointID motor, int j, double dq) {
  if (!motor) return;
  const double a = cfg.plant.armature(j), b = cfg.plant.viscous(j);
  const double kd = a / cfg.dt + b;
  dJointSetAMotorParam(motor, dParamVel, (a / cfg.dt) * dq / kd);
}

void SimWorld::Impl::buildFreePad(int i) {
  const auto ai = static_cast<std::size_t>(i);
  Pad& pad = pads[ai];
  pad.body = dBodyCreate(world);
  dMass mass;
  dMassSetBoxTotal(&mass, cfg.pad_mass, cfg.pad_size.x(), cfg.pad_size.y(), cfg.pad_size.z());
  dBodySetMass(pad.body, &mass);
  pad.geom = dCreateBox(space, cfg.pad_size.x(), cfg.pad_size.y(), cfg.pad_size.z());
  dGeomSetBody(pad.geom, pad.body);
  pad.X_body_contact = SE3{Matrix3::Identity(), Vector3(0.0, 0.0, 0.5 * cfg.pad_size.z())};
  tags[ai] = GeomTag{GeomKind::kPad, i};
  dGeomSetData(pad.geom, &tags[ai]);
  // Default placement: facing each other across the box along y, 0.1 mm clear of it.
  SE3 X;
  const double half = 0.5 * cfg.box.size.y() + 1e-4;
  if (i == 0) {
    X.R.col(0) = Vector3::UnitX();
    X.R.col(1) = Vector3::UnitZ();
    X.R.col(2) = -Vector3::UnitY();
    X.p = cfg.box.position + Vector3(0.0, half, 0.0);
  } else {
    X.R.col(0) = Vector3::UnitX();
    X.R.col(1) = -Vector3::UnitZ();
    X.R.col(2) = Vector3::UnitY();
    X.p = cfg.box.position - Vector3(0.0, half, 0.0);
  }
  const SE3 X_W_body = X * pad.X_body_contact.inverse();
  dBodySetPosition(pad.body, X_W_body.p.x(), X_W_body.p.y(), X_W_body.p.z());
  dMatrix3 R;
  toOde(X_W_body.R, R);
  dBodySetRotation(pad.body, R);
}

void SimWorld::Impl::buildBoxAndTable() {
  if (cfg.box_enabled) {
    tags[2] = GeomTag{GeomKind::kBox, 0};
    box = buildBox(cfg.box, tags[2]);
    for (dGeomID g = dBodyGetFirstGeom(box); g; g = dBodyGetNextGeom(g)) {
      if (dGeomGetClass(g) == dBoxClass) box_geom = g;  // not its pin
    }
  }
  extra_count = static_cast<int>(cfg.extra_boxes.size());
  for (int i = 0; i < extra_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    tags[5 + k] = GeomTag{GeomKind::kBox, i + 1};
    extra_box[k] = buildBox(cfg.extra_boxes[k], tags[5 + k]);
  }
  if (cfg.table.enabled) {
    table_geom = dCreateBox(space, cfg.table.size.x(), cfg.table.size.y(), cfg.table.size.z());
    const Vector3 p = cfg.table.top_centre - Vector3(0.0, 0.0, 0.5 * cfg.table.size.z());
    dGeomSetPosition(table_geom, p.x(), p.y(), p.z());
    tags[3] = GeomTag{GeomKind::kTable, 0};
    dGeomSetData(table_geom, &tags[3]);
  }
  buildFixtures();
  if (cfg.floor_enabled) {
    floor_geom = dCreatePlane(space, 0.0, 0.0, 1.0, 0.0);
    tags[4] = GeomTag{GeomKind::kFloor, 0};
    dGeomSetData(floor_geom, &tags[4]);
  }
}

void SimWorld::Impl::buildFixtures() {
  for (std::size_t k = 0; k < cfg.fixtures.size(); ++k) {
    const FixtureConfig& f = cfg.fixtures[k];
    dGeomID g = dCreateBox(space, f.size.x(), f.size.y(), f.size.z());
    dGeomSetPosition(g, f.position.x(), f.position.y(), f.position.z());
    dMatrix3 R;
    toOde(Eigen::AngleAxisd(f.yaw, Vector3::UnitZ()).toRotationMatrix(), R);
    dGeomSetRotation(g, R);
    GeomTag& tag = tags[5 + kMaxExtraBoxes + k];
    tag = GeomTag{GeomKind::kFixture, static_cast<int>(k)};
    dGeomSetData(g, &tag);
  }
}

// A box body at its CoM with its geom offset so that the geometric centre sits at b.position.
dBodyID SimWorld::Impl::buildBox(const BoxConfig& b, GeomTag& tag) {
  dBodyID body = dBodyCreate(world);
  dMass mass;
  dMassSetBoxTotal(&mass, b.mass, b.size.x(), b.size.y(), b.size.z());
  dBodySetMass(body, &mass);  // inertia of the uniform box, taken about the (offset) CoM
  dGeomID geom = dCreateBox(space, b.size.x(), b.size.y(), b.size.z());
  dGeomSetBody(geom, body);
  const Vector3& c = b.com_offset;
  dGeomSetOffsetPosition(geom, -c.x(), -c.y(), -c.z());
  dGeomSetData(geom, &tag);
  if (b.pin.radius > 0.0) {
    // The capsule's cylinder runs from the bottom face down to the nose's centre; its upper cap
    // lies inside the box, where it never touches anything.
    const double r = b.pin.radius, cylinder = b.pin.length - r;
    dGeomID pin = dCreateCapsule(space, r, cylinder);
    dGeomSetBody(pin, body);
    const Vector3 centre = Vector3(0.0, 0.0, -0.5 * b.size.z() - 0.5 * cylinder) - c;
    dGeomSetOffsetPosition(pin, centre.x(), centre.y(), centre.z());
    dGeomSetData(pin, &tag);  // part of the box: the box's friction, contacts and wrenches
  }
  SE3 X;
  X.R = Eigen::AngleAxisd(b.yaw, Vector3::UnitZ()).toRotationMatrix();
  X.p = b.position;
  const Vector3 p = X * c;
  dBodySetPosition(body, p.x(), p.y(), p.z());
  dMatrix3 R;
  toOde(X.R, R);
  dBodySetRotation(body, R);
  return body;
}

void SimWorld::Impl::checkPin(const BoxConfig& b, const char* which) {
  const PinConfig& p = b.pin;
  if (p.radius == 0.0) return;
  const bool ok = std::isfinite(p.radius) && std::isfinite(p.length) && p.radius > 0.0 &&
                  p.length > p.radius && 2.0 * p.radius <= std::min(b.size.x(), b.size.y()) &&
                  p.radius <= 0.5 * b.size.z();
  if (!ok) {
    fail(std::string("sim: the pin of ") + which +
         " needs 0 < radius <= half the box's x, y and z edges and a length > radius");
  }
}

void SimWorld::Impl::setArmConfiguration(int i, const JointVector& q, const JointVector& dq) {
  const auto ai = static_cast<std::size_t>(i);
  const model::ArmModel& m = plant[ai];
  Arm& arm = arms[ai];
  JointFrames X;
  chainForwardKinematics(m, q, X);
  Vector3 omega = Vector3::Zero();
  std::array<Vector3, hal::kArmJoints> axis_W;
  for (int j = 0; j < hal::kArmJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    axis_W[k] = X[k].R * m.axis[k];
    omega += axis_W[k] * dq(j);
    const Vector3 c = X[k] * m.body[k].com;
    Vector3 v = Vector3::Zero();
    for (int l = 0; l <= j; ++l) {
      const auto kl = static_cast<std::size_t>(l);
      v += axis_W[kl].cross(c - X[kl].p) * dq(l);
    }
    dBodyID b = arm.body[k];
    dBodySetPosition(b, c.x(), c.y(), c.z());
    dMatrix3 R;
    toOde(X[k].R, R);
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
    dBodySetAngularVel(b, omega.x(), omega.y(), omega.z());
  }
  readArm(i);
}

// ------------------------------------------------------------------ stepping

void SimWorld::Impl::readArm(int i) {
  const auto ai = static_cast<std::size_t>(i);
  Arm& arm = arms[ai];
  for (int j = 0; j < hal::kArmJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    arm.truth.q(j) = arm.q_build(j) + dJointGetHingeAngle(arm.hinge[k]);
    arm.truth.dq(j) = dJointGetHingeAngleRate(arm.hinge[k]);
  }
  arm.truth.X_W_hand = padContactPose(i);
}

void SimWorld::Impl::addContact(const dContactGeom& cg, dBodyID b1, dBodyID b2, int pad1, int pad2,
                                double mu) {
  if (num_records >= kMaxContactJoints) {
    ++dropped;
    return;
  }
  dContact c{};
  c.geom = cg;
  c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  c.surface.mu = mu;
  c.surface.soft_erp = cfg.contact.soft_erp;
  c.surface.soft_cfm = cfg.contact.soft_cfm;
  // ODE's friction is a pyramid along fdir1 and n x fdir1. Align fdir1 with the sliding
  // direction, or at rest with the tangential part of gravity (the load a grasp carries), so the
  // pyramid's capacity along the load is mu*N like the cone's.
  const Vector3 n(cg.normal[0], cg.normal[1], cg.normal[2]);
  Vector3 v = Vector3::Zero();
  dVector3 pv;
  if (b1) {
    dBodyGetPointVel(b1, cg.pos[0], cg.pos[1], cg.pos[2], pv);
    v += vec(pv);
  }
  if (b2) {
    dBodyGetPointVel(b2, cg.pos[0], cg.pos[1], cg.pos[2], pv);
    v -= vec(pv);
  }
  Vector3 dir = v - n * n.dot(v);
  if (dir.norm() < 1e-5) dir = cfg.gravity - n * n.dot(cfg.gravity);
  if (dir.norm() > 1e-6) {
    dir.normalize();
    c.surface.mode |= dContactFDir1;
    c.fdir1[0] = dir.x();
    c.fdir1[1] = dir.y();
    c.fdir1[2] = dir.z();
  }
  ContactRecord& r = records[static_cast<std::size_t>(num_records++)];
  r.b1 = b1;
  r.b2 = b2;
  r.pad1 = pad1;
  r.pad2 = pad2;
  dJointID j = dJointCreateContact(world, contact_group, &c);
  dJointAttach(j, b1, b2);
  dJointSetFeedback(j, &r.fb);
}

void SimWorld::Impl::nearCallback(void* data, dGeomID o1, dGeomID o2) {
  Impl* w = static_cast<Impl*>(data);
  dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
  if (!b1 && !b2) return;
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;
  const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(o1));
  const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(o2));
  if (!t1 || !t2) return;
  const bool pad1 = t1->kind == GeomKind::kPad, pad2 = t2->kind == GeomKind::kPad;
  const bool box = t1->kind == GeomKind::kBox || t2->kind == GeomKind::kBox;
  double mu = w->cfg.table.mu;  // box-table, box-floor, pad-table
  const bool box1 = t1->kind == GeomKind::kBox, box2 = t2->kind == GeomKind::kBox;
  if (box && (pad1 || pad2)) mu = w->boxMu(box1 ? t1->index : t2->index);
  if (box1 && box2) mu = std::min(w->boxMu(t1->index), w->boxMu(t2->index));
  if (pad1 && pad2) mu = w->cfg.box.mu;
  for (const GeomTag* t : {t1, t2}) {  // a fixture's own friction, against anything
    if (t->kind == GeomKind::kFixture) mu = w->cfg.fixtures[static_cast<std::size_t>(t->index)].mu;
  }
  dContactGeom cg[kMaxContactsPerPair];
  const int n = dCollide(o1, o2, w->cfg.contact.max_contacts_per_pair, cg, sizeof(dContactGeom));
  for (int k = 0; k < n; ++k) {
    w->addContact(cg[k], b1, b2, pad1 ? t1->index : -1, pad2 ? t2->index : -1, mu);
  }
}

void SimWorld::Impl::collide() {
  num_records = 0;
  dSpaceCollide(space, this, &Impl::nearCallback);
}

void SimWorld::Impl::accumulateWrenches() {
  for (Pad& p : pads) {
    p.wrench_W_at_contact.setZero();
    p.count = 0;
  }
  std::array<Vector3, kNumArms> pH;
  for (int i = 0; i < kNumArms; ++i) {
    if (pads[static_cast<std::size_t>(i)].body)
      pH[static_cast<std::size_t>(i)] = padContactPose(i).p;
  }
  auto add = [&](int pad, dBodyID b, const dReal* f, const dReal* tq) {
    Pad& p = pads[static_cast<std::size_t>(pad)];
    const Vector3 F = vec(f);
    // Feedback torque is about the body's CoM; move it to the contact-frame origin.
    const Vector3 T =
        vec(tq) + (vec(dBodyGetPosition(b)) - pH[static_cast<std::size_t>(pad)]).cross(F);
    p.wrench_W_at_contact.head<3>() += T;
    p.wrench_W_at_contact.tail<3>() += F;
    ++p.count;
  };
  for (int k = 0; k < num_records; ++k) {
    const ContactRecord& r = records[static_cast<std::size_t>(k)];
    if (r.pad1 >= 0) add(r.pad1, r.b1, r.fb.f1, r.fb.t1);
    if (r.pad2 >= 0) add(r.pad2, r.b2, r.fb.f2, r.fb.t2);
  }
  for (int i = 0; i < kNumArms; ++i) {
    Pad& p = pads[static_cast<std::size_t>(i)];
    if (!p.body) continue;
    const Matrix3 R = padContactPose(i).R;
    p.wrench.head<3>() = R.transpose() * p.wrench_W_at_contact.head<3>();
    p.wrench.tail<3>() = R.transpose() * p.wrench_W_at_contact.tail<3>();
  }
}

bool SimWorld::Impl::checkHealth() {
  auto bad = [](dBodyID b) {
    if (!b) return false;
    const Vector3 v = vec(dBodyGetLinearVel(b)), w = vec(dBodyGetAngularVel(b));
    return !v.allFinite() || !w.allFinite() || v.norm() > kMaxSaneVelocity ||
           w.norm() > kMaxSaneVelocity;
  };
  for (const Arm& a : arms)
    for (dBodyID b : a.body)
      if (bad(b)) return false;
  for (const Pad& p : pads)
    if (bad(p.body)) return false;
  for (int i = 0; i < extra_count; ++i)
    if (bad(extra_box[static_cast<std::size_t>(i)])) return false;
  return !bad(box);
}

void SimWorld::Impl::step() {
  if (!healthy) return;
  const double dt = cfg.dt;
  // Operators.
  for (int i = 0; i < kNumDevices; ++i) {
    const HandSample hand = remote ? remote->at(i, t) : HandSample{};
    devices[static_cast<std::size_t>(i)].step(dt, hand);
  }
  if (box) {
    Vector3 f = box_f_add, tq = box_t_add;
    local_force.setZero();
    if (local) {
      const ObjectAction a = local->at(t);
      local_force = a.springForce(vec(dBodyGetPosition(box)), vec(dBodyGetLinearVel(box)));
      f += local_force;
      tq += a.torque_W;
    }
    dBodyAddForce(box, f.x(), f.y(), f.z());
    dBodyAddTorque(box, tq.x(), tq.y(), tq.z());
    box_f_add.setZero();
    box_t_add.setZero();
  }
  // Actuators and joint friction.
  if (cfg.pad_mode == PadMode::kArms) {
    for (int i = 0; i < kNumArms; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Vector3& f = hand_f_add[k];
      const Vector3 at = padContactPose(i).p;
      if (!f.isZero())
        dBodyAddForceAtPos(pads[k].body, f.x(), f.y(), f.z(), at.x(), at.y(), at.z());
      hand_f_applied[k] = f;
      hand_f_add[k].setZero();
    }
    for (Arm& arm : arms) {
      for (int j = 0; j < hal::kArmJoints; ++j) {
        const double dq = arm.truth.dq(j);
        dJointID h = arm.hinge[static_cast<std::size_t>(j)];
        updateJointPlant(arm.motor[static_cast<std::size_t>(j)], j, dq);  // armature + viscous
        const double coulomb = -cfg.plant.coulomb(j) * std::tanh(dq / 0.01);
        dJointAddHingeTorque(h, arm.tau_cmd(j) + coulomb);
      }
      arm.truth.tau_applied = arm.tau_cmd;
    }
  } else {
    for (Pad& p : pads) {
      dBodyAddForce(p.body, p.f_add.x(), p.f_add.y(), p.f_add.z());
      dBodyAddTorque(p.body, p.t_add.x(), p.t_add.y(), p.t_add.z());
      p.f_add.setZero();
      p.t_add.setZero();
    }
  }
  collide();
  if (cfg.stepper.method == Stepper::kQuick) {
    dWorldQuickStep(world, dt);
  } else {
    dWorldStep(world, dt);
  }
  accumulateWrenches();
  dJointGroupEmpty(contact_group);
  if (cfg.pad_mode == PadMode::kArms) {
    for (int i = 0; i < kNumArms; ++i) {
      readArm(i);
      Arm& arm = arms[static_cast<std::size_t>(i)];
      const Pad& p = pads[static_cast<std::size_t>(i)];
      // The measured external wrench: contacts plus a push on the hand (at the frame's origin).
      const Vector3& push = hand_f_applied[static_cast<std::size_t>(i)];
      arm.truth.F_ext_hand = p.wrench;
      arm.truth.F_ext_hand.tail<3>() += arm.truth.X_W_hand.R.transpose() * push;
      // tau_ext_j = axis_j . (torque about joint origin) of the external wrench.
      JointFrames X;
      chainForwardKinematics(plant[static_cast<std::size_t>(i)], arm.truth.q, X);
      const Vector3 f = p.wrench_W_at_contact.tail<3>() + push;
      const Vector3 T = p.wrench_W_at_contact.head<3>();
      for (int j = 0; j < hal::kArmJoints; ++j) {
        const auto k = static_cast<std::size_t>(j);
        const Vector3 a = X[k].R * plant[static_cast<std::size_t>(i)].axis[k];
        arm.truth.tau_ext(j) = a.dot(T + (arm.truth.X_W_hand.p - X[k].p).cross(f));
      }
    }
  }
  t += dt;
  ++steps;
  if (!checkHealth()) {
    healthy = false;
    fault = "simulation blew up: a body velocity is non-finite or above 1e3";
  }
}

// ------------------------------------------------------------------ public API

SimWorld::SimWorld() : impl_(std::make_unique<Impl>()) {}
SimWorld::~SimWorld() = default;

std::unique_ptr<SimWorld> SimWorld::create(const SimConfig& config) {
  std::unique_ptr<SimWorld> w(new SimWorld());
  w->impl_->cfg = config;
  w->impl_->build();
  return w;
}

void SimWorld::step() noexcept {
  impl_->step();
  for (const auto& h : impl_->hooks)
    if (h.fn) h.fn(h.ctx);
}
bool SimWorld::addStepHook(StepHook hook, void* context) {
  for (auto& h : impl_->hooks) {
    if (!h.fn) {
      h = Impl::Hook{hook, context};
      return true;
    }
  }
  return false;
}
void SimWorld::removeStepHook(void* context) {
  for (auto& h : impl_->hooks)
    if (h.ctx == context) h = Impl::Hook{};
}
double SimWorld::time() const noexcept { return impl_->t; }
std::uint64_t SimWorld::steps() const noexcept { return impl_->steps; }
const SimConfig& SimWorld::config() const noexcept { return impl_->cfg; }
bool SimWorld::healthy() const noexcept { return impl_->healthy; }
const char* SimWorld::fault() const noexcept { return impl_->fault; }

bool SimWorld::hasArms() const noexcept { return impl_->cfg.pad_mode == PadMode::kArms; }
const std::vector<std::string>& SimWorld::notes() const noexcept { return impl_->notes; }

const model::ArmModel& SimWorld::nominalModel(int arm) const noexcept {
  return impl_->nominal[static_cast<std::size_t>(arm)];
}
const model::ArmModel& SimWorld::plantModel(int arm) const noexcept {
  return impl_->plant[static_cast<std::size_t>(arm)];
}
int SimWorld::handFrame() const noexcept { return impl_->hand_frame; }
void SimWorld::setArmTorque(int arm, const JointVector& tau) noexcept {
  impl_->arms[static_cast<std::size_t>(arm)].tau_cmd = tau.allFinite() ? tau : JointVector::Zero();
}
const ArmTruth& SimWorld::armTruth(int arm) const noexcept {
  return impl_->arms[static_cast<std::size_t>(arm)].truth;
}
void SimWorld::setArmConfiguration(int arm, const JointVector& q, const JointVector& dq) noexcept {
  if (hasArms()) impl_->setArmConfiguration(arm, q, dq);
}

SE3 SimWorld::padContactPose(int pad) const noexcept { return impl_->padContactPose(pad); }
const Vector6& SimWorld::padContactWrench(int pad) const noexcept {
  return impl_->pads[static_cast<std::size_t>(pad)].wrench;
}
int SimWorld::padContactCount(int pad) const noexcept {
  return impl_->pads[static_cast<std::size_t>(pad)].count;
}
void SimWorld::addHandForce(int arm, const Vector3& f_W) noexcept {
  if (arm < 0 || arm >= kNumArms || !f_W.allFinite()) return;
  impl_->hand_f_add[static_cast<std::size_t>(arm)] += f_W;
}
void SimWorld::addPadWrench(int pad, const Vector3& f_W, const Vector3& tau_W) noexcept {
  auto& p = impl_->pads[static_cast<std::size_t>(pad)];
  p.f_add += f_W;
  p.t_add += tau_W;
}
Vector3 SimWorld::padVelocity(int pad) const noexcept {
  return vec(dBodyGetLinearVel(impl_->pads[static_cast<std::size_t>(pad)].body));
}
Vector3 SimWorld::padAngularVelocity(int pad) const noexcept {
  return vec(dBodyGetAngularVel(impl_->pads[static_cast<std::size_t>(pad)].body));
}
double SimWorld::padMass() const noexcept { return impl_->cfg.pad_mass; }
void SimWorld::setPadPose(int pad, const SE3& X_W_contact) noexcept {
  if (hasArms()) return;
  auto& p = impl_->pads[static_cast<std::size_t>(pad)];
  const SE3 X = X_W_contact * p.X_body_contact.inverse();
  dBodySetPosition(p.body, X.p.x(), X.p.y(), X.p.z());
  dMatrix3 R;
  toOde(X.R, R);
  dBodySetRotation(p.body, R);
  dBodySetLinearVel(p.body, 0, 0, 0);
  dBodySetAngularVel(p.body, 0, 0, 0);
}

bool SimWorld::hasBox() const noexcept { return impl_->box != nullptr; }
SE3 SimWorld::boxPose() const noexcept {
  const SE3 X = bodyPose(impl_->box);
  return SE3{X.R, X.p - X.R * impl_->cfg.box.com_offset};
}
Vector3 SimWorld::boxComPosition() const noexcept { return vec(dBodyGetPosition(impl_->box)); }
Vector3 SimWorld::boxLinearVelocity() const noexcept { return vec(dBodyGetLinearVel(impl_->box)); }
Vector3 SimWorld::boxAngularVelocity() const noexcept {
  return vec(dBodyGetAngularVel(impl_->box));
}
double SimWorld::boxMass() const noexcept { return impl_->cfg.box.mass; }
void SimWorld::addBoxWrench(const Vector3& f_W, const Vector3& tau_W) noexcept {
  impl_->box_f_add += f_W;
  impl_->box_t_add += tau_W;
}
void SimWorld::setBoxPose(const SE3& X_W_box) noexcept {
  dBodyID b = impl_->box;
  const Vector3 p = X_W_box * impl_->cfg.box.com_offset;
  dBodySetPosition(b, p.x(), p.y(), p.z());
  dMatrix3 R;
  toOde(X_W_box.R, R);
  dBodySetRotation(b, R);
  dBodySetLinearVel(b, 0, 0, 0);
  dBodySetAngularVel(b, 0, 0, 0);
}

int SimWorld::extraBoxCount() const noexcept { return impl_->extra_count; }
SE3 SimWorld::extraBoxPose(int i) const noexcept {
  const SE3 X = bodyPose(impl_->extra_box[static_cast<std::size_t>(i)]);
  return SE3{X.R, X.p - X.R * impl_->cfg.extra_boxes[static_cast<std::size_t>(i)].com_offset};
}
Vector3 SimWorld::extraBoxComPosition(int i) const noexcept {
  return vec(dBodyGetPosition(impl_->extra_box[static_cast<std::size_t>(i)]));
}

HapticDeviceSim& SimWorld::device(int i) noexcept {
  return impl_->devices[static_cast<std::size_t>(i)];
}
const RemoteOperatorScript* SimWorld::remoteScript() const noexcept {
  return impl_->remote ? &*impl_->remote : nullptr;
}
const LocalOperatorScript* SimWorld::localScript() const noexcept {
  return impl_->local ? &*impl_->local : nullptr;
}
void SimWorld::setRemoteScript(RemoteOperatorScript script) {
  impl_->remote = std::move(script);
  for (int i = 0; i < kNumDevices; ++i)
    impl_->devices[static_cast<std::size_t>(i)].reset(impl_->remote->at(i, impl_->t).pose);
}
void SimWorld::setLocalScript(LocalOperatorScript script) { impl_->local = std::move(script); }
const Vector3& SimWorld::localOperatorForce() const noexcept { return impl_->local_force; }
int SimWorld::contactCount() const noexcept { return impl_->num_records; }
std::uint64_t SimWorld::droppedContacts() const noexcept { return impl_->dropped; }

}  // namespace bimanual::sim

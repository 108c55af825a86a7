// libFuzzer target for the URDF loader (urdfdom's parser, then the project's checks and the
// tree's reduction to the fixed-size model), with the chain the system configuration names
// (panda_link0 -> panda_pad_contact), with the defaults (root -> deepest link), and with the
// Panda-with-hand's fingers held for lumping.
// Properties: the loader never crashes or hangs; an accepted model is one the algorithms can use
// (unit axes, positive masses, symmetric positive definite inertias, ordered limits, frames on
// the chain) and gives finite kinematics and dynamics; a body that violates the triangle
// inequality comes with a warning that says so; every warning and every refusal starts with
// "fuzz.urdf:".
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "fuzz_property.hpp"

namespace fz = bimanual::test::fuzz;
namespace model = bimanual::model;

namespace {

constexpr const char* kSource = "fuzz.urdf";

void checkInertia(const model::BodyInertia& b, bool warned_triangle) {
  fz::require(std::isfinite(b.mass) && b.mass > 0.0 && b.com.allFinite(), "a positive mass");
  const bimanual::Matrix3& I = b.I_com;
  fz::require(I.allFinite() && (I - I.transpose()).norm() <= 1e-12 * (1.0 + I.norm()),
              "a finite symmetric inertia");
  const bimanual::Vector3 m = Eigen::SelfAdjointEigenSolver<bimanual::Matrix3>(I).eigenvalues();
  const double tol = 1e-9 * (1.0 + m.cwiseAbs().maxCoeff());
  fz::require(m.minCoeff() > 0.0, "a positive definite inertia");
  fz::require(warned_triangle || m(0) + m(1) >= m(2) - tol,
              "an inertia within the triangle inequality, or a warning that it is not");
}

void checkModel(const model::ArmModel& m, const bimanual::urdf::LoadNotes& notes) {
  bool warned_triangle = false;
  for (const auto& w : notes.warnings) {
    fz::require(fz::startsWithSource(w, kSource), "a warning names the file", w.c_str());
    warned_triangle = warned_triangle || w.find("triangle inequality") != std::string::npos;
  }
  for (int i = 0; i < model::ArmModel::kDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    fz::require(std::abs(m.axis[k].norm() - 1.0) < 1e-9, "unit joint axes");
    fz::require(m.X_parent_joint[k].p.allFinite() && m.X_parent_joint[k].R.allFinite(),
                "finite joint origins");
    checkInertia(m.body[k], warned_triangle);
    fz::require(m.q_min(i) < m.q_max(i) && m.dq_max(i) > 0.0 && m.tau_max(i) > 0.0 &&
                    std::isfinite(m.dq_max(i)) && std::isfinite(m.tau_max(i)),
                "ordered position limits, positive velocity and torque limits");
  }
  fz::require(m.num_frames >= 0 && m.num_frames <= model::kMaxFrames, "at most kMaxFrames frames");
  for (int f = 0; f < m.num_frames; ++f) {
    const int j = m.frames[static_cast<std::size_t>(f)].parent_joint;
    fz::require(j >= 0 && j < model::ArmModel::kDof, "every frame rides on a joint of the chain");
  }
  model::ArmData data;
  model::ArmModel::VectorN q;
  for (int i = 0; i < model::ArmModel::kDof; ++i) {
    // Inside the limits even when they are huge (the midpoint of [-1e300, 1e300] is 0).
    q(i) = 0.5 * m.q_min(i) + 0.5 * m.q_max(i);
    if (!std::isfinite(q(i))) q(i) = 0.0;
  }
  model::forwardKinematics(m, data, q);
  model::ArmModel::VectorN G;
  model::gravity(m, data, q, G);
  fz::require(G.allFinite(), "finite gravity torques at the middle of the limits");
  for (int f = 0; f < m.num_frames; ++f) {
    fz::require(model::framePose(m, data, f).p.allFinite(), "finite frame poses");
  }
}

void loadWith(const std::string& xml, const char* base, const char* tip,
              std::vector<bimanual::urdf::LumpedJoint> lumped = {}) {
  bimanual::urdf::ChainSpec spec;
  spec.base_link = base;
  spec.tip_link = tip;
  spec.lumped_joints = std::move(lumped);
  fz::expectAcceptOrError(
      [&] {
        bimanual::urdf::LoadNotes notes;
        const model::ArmModel m = bimanual::urdf::loadArmFromString(xml, kSource, spec, &notes);
        checkModel(m, notes);
      },
      [&](const std::exception& e) {
        fz::require(fz::startsWithSource(e.what(), kSource), "an error names the file", e.what());
      });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml = fz::text(data, size);
  loadWith(xml, "panda_link0", "panda_pad_contact");
  loadWith(xml, "", "");
  loadWith(xml, "panda_link0", "panda_hand_tcp", {{"panda_finger_joint1", 0.02}});
  return 0;
}

// bimanual_model: evaluate the robot model of a serial 7-DoF URDF at one configuration.
//
//   bimanual_model --urdf FILE --q "q1 ... q7" [--tip LINK] [--gravity gx,gy,gz]
//
// Prints JSON: position (3), rotation (3x3 row-major), jacobian_linear and jacobian_angular
// (3x7, world = base frame, at the tip frame origin), gravity (7, torques that hold the arm),
// mass_matrix (7x7). Bad input: a message on stderr and exit status 2 (1 for a bad URDF).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/firmware/cli/values.hpp"

namespace {

using bimanual::Vector3;
constexpr int kJoints = bimanual::hal::kArmJoints;
using Vector7 = bimanual::hal::JointVector;

constexpr int kUsageError = 2;
constexpr int kModelError = 1;

const char* const kUsage =
    "usage: bimanual_model --urdf FILE --q \"q1 q2 q3 q4 q5 q6 q7\" [--tip LINK] "
    "[--gravity gx,gy,gz]\n"
    "  --urdf FILE        serial arm with exactly 7 revolute joints\n"
    "  --q \"...\"          7 joint angles in rad, separated by spaces or commas\n"
    "  --tip LINK         tip link (default: the deepest link of the chain)\n"
    "  --gravity gx,gy,gz gravity in the base frame, m/s^2 (default 0,0,-9.81)\n";

struct Options {
  std::string urdf;
  std::string q_text;
  std::string tip;
  std::string gravity_text = "0,0,-9.81";
};

int fail(const std::string& message, int code) {
  std::fprintf(stderr, "bimanual_model: %s\n", message.c_str());
  if (code == kUsageError) std::fputs(kUsage, stderr);
  return code;
}

void printNumber(double x) { std::printf("%.17g", x == 0.0 ? 0.0 : x); }

template <class Derived>
void printVector(const Eigen::MatrixBase<Derived>& v) {
  std::printf("[");
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) std::printf(", ");
    printNumber(v(i));
  }
  std::printf("]");
}

template <class Derived>
void printMatrix(const Eigen::MatrixBase<Derived>& m) {
  std::printf("[");
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r) std::printf(", ");
    printVector(m.row(r));
  }
  std::printf("]");
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg != "--urdf" && arg != "--q" && arg != "--tip" && arg != "--gravity") {
      return fail("unknown argument '" + arg + "'", kUsageError);
    }
    if (i + 1 >= argc) return fail(arg + " needs a value", kUsageError);
    const std::string value = argv[++i];
    if (arg == "--urdf") opt.urdf = value;
    if (arg == "--q") opt.q_text = value;
    if (arg == "--tip") opt.tip = value;
    if (arg == "--gravity") opt.gravity_text = value;
  }
  if (opt.urdf.empty()) return fail("--urdf FILE is required", kUsageError);
  if (opt.q_text.empty()) return fail("--q \"q1 ... q7\" is required", kUsageError);

  std::vector<double> q_values, g_values;
  try {
    q_values = bimanual::cli::numberList("--q", opt.q_text);
    if (q_values.size() != static_cast<std::size_t>(kJoints)) {
      throw std::runtime_error("--q needs " + std::to_string(kJoints) + " joint angles, got " +
                               std::to_string(q_values.size()));
    }
    g_values = bimanual::cli::numberList("--gravity", opt.gravity_text);
    if (g_values.size() != 3) {
      throw std::runtime_error("--gravity needs 3 components gx,gy,gz, got " +
                               std::to_string(g_values.size()));
    }
  } catch (const std::exception& e) {
    return fail(e.what(), kUsageError);
  }

  bimanual::urdf::ChainSpec spec;
  spec.urdf_path = opt.urdf;
  spec.tip_link = opt.tip;
  spec.gravity_W = Vector3(g_values[0], g_values[1], g_values[2]);
  bimanual::model::ArmModel model;
  try {
    model = bimanual::urdf::loadArm(spec);
  } catch (const std::runtime_error& e) {
    return fail(e.what(), kModelError);
  }
  // The tip is the chain's last link, hence the last operational frame.
  const int frame = model.num_frames - 1;

  Vector7 q;
  for (int i = 0; i < kJoints; ++i) q[i] = q_values[static_cast<std::size_t>(i)];
  for (int i = 0; i < kJoints; ++i) {
    if (q[i] < model.q_min[i] || q[i] > model.q_max[i]) {
      std::fprintf(stderr, "bimanual_model: warning: q%d = %g is outside [%g, %g] of %s\n", i + 1,
                   q[i], model.q_min[i], model.q_max[i],
                   model.joint_names[static_cast<std::size_t>(i)].c_str());
    }
  }

  bimanual::model::ArmData data;
  bimanual::model::forwardKinematics(model, data, q);
  const bimanual::SE3 X = bimanual::model::framePose(model, data, frame);
  bimanual::model::Matrix6N<kJoints> J;
  bimanual::model::frameJacobianWorld(model, data, frame, J);
  Vector7 G;
  bimanual::model::gravity(model, data, q, G);
  bimanual::model::MatrixNN<kJoints> M;
  bimanual::model::massMatrix(model, data, q, M);

  std::printf("{\n  \"urdf\": %s,\n  \"tip\": %s,\n  \"q\": ", jsonString(opt.urdf).c_str(),
              jsonString(model.frames[static_cast<std::size_t>(frame)].name).c_str());
  printVector(q);
  std::printf(",\n  \"position\": ");
  printVector(X.p);
  std::printf(",\n  \"rotation\": ");
  printMatrix(X.R);
  std::printf(",\n  \"jacobian_linear\": ");
  printMatrix(J.bottomRows<3>());
  std::printf(",\n  \"jacobian_angular\": ");
  printMatrix(J.topRows<3>());
  std::printf(",\n  \"gravity\": ");
  printVector(G);
  std::printf(",\n  \"mass_matrix\": ");
  printMatrix(M);
  std::printf("\n}\n");
  return 0;
}

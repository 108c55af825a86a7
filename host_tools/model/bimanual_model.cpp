// bimanual_model: evaluate the robot model of a serial 7-DoF URDF at one configuration.
//
//   bimanual_model --urdf FILE --q "q1 ... q7" [--tip LINK] [--gravity gx,gy,gz]
//
// Prints JSON: position (3), rotation (3x3 row-major), jacobian_linear and jacobian_angular
// (3x7, world = base frame, at the tip frame origin), gravity (7, torques that hold the arm),
// mass_matrix (7x7). Bad input: a message on stderr and exit status 2 (1 for a bad URDF).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/firmware/cli/args.hpp"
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
    "  --q \"...\"          7 joint angles in rad, each in [-2 pi, 2 pi], separated by spaces or\n"
    "                     commas\n"
    "  --tip LINK         tip link (default: the deepest link of the chain)\n"
    "  --gravity gx,gy,gz gravity in the base frame, m/s^2, each in [-100, 100] (default\n"
    "                     0,0,-9.81)\n";

constexpr double kTwoPi = 6.283185307179586;
constexpr double kMaxGravity = 100.0;  // m/s^2: ten g; more is a unit mistake

struct Options {
  std::string urdf;
  std::string q_text;
  std::string tip;
  std::string gravity_text = "0,0,-9.81";
  std::vector<double> q, gravity;  // the values of q_text and gravity_text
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

// Throws std::invalid_argument naming the flag; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(
      argc, argv, {{"--urdf", true}, {"--q", true}, {"--tip", true}, {"--gravity", true}});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  Options opt;
  opt.urdf = args.value("--urdf");
  opt.q_text = args.value("--q");
  opt.tip = args.value("--tip");
  opt.gravity_text = args.value("--gravity", opt.gravity_text);
  if (opt.urdf.empty()) throw std::invalid_argument("--urdf FILE is required");
  if (opt.q_text.empty()) throw std::invalid_argument("--q \"q1 ... q7\" is required");
  opt.q = bimanual::cli::numberListIn("--q", opt.q_text, -kTwoPi, kTwoPi);
  if (opt.q.size() != static_cast<std::size_t>(kJoints)) {
    throw std::invalid_argument("--q needs " + std::to_string(kJoints) + " joint angles, got " +
                                std::to_string(opt.q.size()));
  }
  opt.gravity =
      bimanual::cli::numberListIn("--gravity", opt.gravity_text, -kMaxGravity, kMaxGravity);
  if (opt.gravity.size() != 3) {
    throw std::invalid_argument("--gravity needs 3 components gx,gy,gz, got " +
                                std::to_string(opt.gravity.size()));
  }
  return opt;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    opt = parseOptions(argc, argv);
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), kUsageError);
  }
  const std::vector<double>& q_values = opt.q;
  const std::vector<double>& g_values = opt.gravity;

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

// bimanual_model: evaluate the robot model of a 7-DoF arm in a URDF tree at one configuration.
//
//   bimanual_model --urdf FILE --q "q1 ... q7" [--base LINK] [--tip LINK]
//                  [--lumped JOINT=VALUE,...] [--gravity gx,gy,gz]
//
// Prints JSON: position (3), rotation (3x3 row-major), jacobian_linear and jacobian_angular
// (3x7, world = base frame, at the tip frame origin), gravity (7, torques that hold the arm),
// mass_matrix (7x7), the model's frames and its total moving mass. The loader's warnings go to
// stderr. Bad input: a message on stderr and exit status 2 (1 for a bad URDF).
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
    "usage: bimanual_model --urdf FILE --q \"q1 q2 q3 q4 q5 q6 q7\" [--base LINK] [--tip LINK]\n"
    "                      [--lumped JOINT=VALUE,...] [--gravity gx,gy,gz]\n"
    "  --urdf FILE        a URDF tree whose chain base -> tip has exactly 7 revolute joints\n"
    "  --q \"...\"          7 joint angles in rad, each in [-2 pi, 2 pi], separated by spaces or\n"
    "                     commas\n"
    "  --base LINK        base link (default: the URDF's root link)\n"
    "  --tip LINK         tip link (default: the deepest link, if the chain does not branch)\n"
    "  --lumped J=V,...   hold side-branch joints (a gripper's fingers) at V (rad, or m for a\n"
    "                     prismatic joint) and lump their links into the arm\n"
    "  --gravity gx,gy,gz gravity in the base frame, m/s^2, each in [-100, 100] (default\n"
    "                     0,0,-9.81)\n";

constexpr double kTwoPi = 6.283185307179586;
constexpr double kMaxGravity = 100.0;  // m/s^2: ten g; more is a unit mistake

struct Options {
  std::string urdf;
  std::string q_text;
  std::string base;
  std::string tip;
  std::vector<bimanual::urdf::LumpedJoint> lumped;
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

// "J=V,J=V": the side-branch joints to hold; throws std::invalid_argument naming the flag.
std::vector<bimanual::urdf::LumpedJoint> parseLumped(const std::string& text) {
  std::vector<bimanual::urdf::LumpedJoint> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("--lumped: '" + item + "' is not JOINT=VALUE");
    }
    out.push_back(
        {item.substr(0, eq), bimanual::cli::numberIn("--lumped " + item.substr(0, eq),
                                                     item.substr(eq + 1), -kTwoPi, kTwoPi)});
  }
  return out;
}

// Throws std::invalid_argument naming the flag; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(argc, argv,
                                 {{"--urdf", true},
                                  {"--q", true},
                                  {"--base", true},
                                  {"--tip", true},
                                  {"--lumped", true},
                                  {"--gravity", true}});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  Options opt;
  opt.urdf = args.value("--urdf");
  opt.q_text = args.value("--q");
  opt.base = args.value("--base");
  opt.tip = args.value("--tip");
  opt.lumped = parseLumped(args.value("--lumped"));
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
  spec.base_link = opt.base;
  spec.tip_link = opt.tip;
  spec.lumped_joints = opt.lumped;
  spec.gravity_W = Vector3(g_values[0], g_values[1], g_values[2]);
  bimanual::model::ArmModel model;
  bimanual::urdf::LoadNotes notes;
  try {
    model = bimanual::urdf::loadArm(spec, &notes);
  } catch (const std::runtime_error& e) {
    return fail(e.what(), kModelError);
  }
  for (const auto& w : notes.warnings)
    std::fprintf(stderr, "bimanual_model: warning: %s\n", w.c_str());
  // The tip, or without one the chain's deepest link: the last frame, as nothing branches.
  const int frame = opt.tip.empty() ? model.num_frames - 1 : model.frameIndex(opt.tip);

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
  std::printf(",\n  \"frames\": [");
  for (int f = 0; f < model.num_frames; ++f) {
    std::printf("%s%s", f ? ", " : "",
                jsonString(model.frames[static_cast<std::size_t>(f)].name).c_str());
  }
  double mass = 0.0;
  for (const auto& b : model.body) mass += b.mass;
  std::printf("],\n  \"moving_mass\": ");
  printNumber(mass);
  std::printf("\n}\n");
  return 0;
}

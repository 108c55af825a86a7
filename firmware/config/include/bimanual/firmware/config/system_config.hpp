// The whole configuration of a run, assembled at init from config/bimanual.yaml and the part files
// it names (seiko.yaml, fic.yaml, sim.yaml), then from a scenario's overrides. Every error is a
// ConfigError naming the file, line and key.
#pragma once

#include <string>
#include <vector>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/math/spatial.hpp"
#include "bimanual/control/operator/operator_interface.hpp"
#include "bimanual/control/seiko/seiko_config.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/firmware/config/yaml_reader.hpp"
#include "bimanual/firmware/loop/safety.hpp"
#include "bimanual/firmware/remote/remote_haptic.hpp"

namespace bimanual::firmware {

struct RobotConfig {
  std::string urdf_path;  // absolute after loading
  std::string base_link = "panda_link0";
  std::string hand_frame = "panda_pad_contact";
  std::vector<urdf::LumpedJoint> lumped_joints;  // side-branch joints held and lumped (fingers)
  SE3 X_W_base_left, X_W_base_right;
  Vector3 gravity_W{0.0, 0.0, -9.81};
};

struct LoopConfig {
  double period = 1e-3;
  bool lock_memory = true;
  int fifo_priority = 80;
  int cpu = -1;
};

struct SystemConfig {
  std::string source;  // the file it came from
  RobotConfig robot;
  LoopConfig loop;
  SafetyConfig safety;
  seiko::SeikoConfig seiko;
  fic::FicParams fic;
  double dtau_max = 1000.0;     // N*m/s (fic.limits.dtau_max)
  op::OperatorConfig op;        // remote operator mapping and force feedback (operator.yaml)
  RemoteHapticConfig remote;    // devices reached over DDS (operator.yaml remote_devices)
  std::string sim_config_path;  // absolute
  std::string dds_config_path;  // absolute
  // DDS Security: a site's folder from toolchain/security.sh, absolute; empty = unsecured.
  std::string security_directory;
};

// Loads `path` (config/bimanual.yaml) and its parts. Throws ConfigError.
SystemConfig loadSystemConfig(const std::string& path);

// Only the `security` section of a system configuration (what the host tools need of it): the
// security folder, absolute, or empty when the system runs unsecured. Throws ConfigError.
std::string loadSecurityDirectory(const std::string& path);

// Readers of the part files' sections, exposed so that a scenario can override them.
void readSeikoConfig(const ConfigNode& node, seiko::SeikoConfig& config);
void readFicParams(const ConfigNode& node, fic::FicParams& params);
double readDtauMax(const ConfigNode& fic_node);
void readOperatorConfig(const ConfigNode& node, op::OperatorConfig& config);
void readRemoteConfig(const ConfigNode& node, RemoteHapticConfig& config);
SE3 readPose(const ConfigNode& node);  // {position: [3], rpy: [3]}
// The description keys of robot: (urdf, base_link, hand_frame, lumped_joints), each optional;
// paths relative to `file`. The system configuration's robot: and a scenario's robot: use it.
void readRobotDescription(const ConfigNode& node, const std::string& file, RobotConfig& robot);

// `relative` resolved against the folder of `file` (unchanged when absolute).
std::string resolvePath(const std::string& file, const std::string& relative);

}  // namespace bimanual::firmware

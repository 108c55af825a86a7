// Cyclone DDS plumbing shared by the firmware and the host tools: topic names, QoS, and a
// participant that stays on loopback unless the user names another configuration.
//
// Configuration precedence: an explicit config (--dds-config FILE or XML) > CYCLONEDDS_URI from
// the environment > the loopback-only configuration compiled in from
// config/cyclonedds-loopback.xml. The compiled-in default means a missing CYCLONEDDS_URI never
// falls back to a real interface. Security (dds_security.hpp) is on the participant's QoS, so it
// holds whichever configuration the transport comes from.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/telemetry/dds_security.hpp"

namespace bimanual::firmware {

namespace topics {
inline constexpr const char* kArmState = "rt/bimanual/arm_state";
inline constexpr const char* kObjectState = "rt/bimanual/object_state";
inline constexpr const char* kSeikoStatus = "rt/bimanual/seiko_status";
inline constexpr const char* kLoopStats = "rt/bimanual/loop_stats";
inline constexpr const char* kEvents = "rt/bimanual/events";
inline constexpr const char* kCommand = "rt/bimanual/command";
inline constexpr const char* kCommandStatus = "rt/bimanual/command_status";
inline constexpr const char* kRemoteDevice = "rt/bimanual/remote_device";
inline constexpr const char* kRemoteFeedback = "rt/bimanual/remote_feedback";
}  // namespace topics

// The loopback-only configuration (the text of config/cyclonedds-loopback.xml).
const char* loopbackConfigXml() noexcept;

struct DdsOptions {
  std::uint32_t domain_id = 0;
  // A file path, file:// URI or XML text; empty = CYCLONEDDS_URI if set, else loopback-only.
  std::string config;
  DdsSecurity security;  // directory empty: unsecured
};

// The DDS flags of every program on DDS, appended to its own (cli::withFlags): "--domain N"
// (0..230), "--dds-config FILE" (a file or XML), "--system FILE" (the system configuration's
// security folder), "--security DIR" (a site folder; not with --system), "--identity NAME".
inline constexpr cli::Flag kDdsFlags[] = {{"--domain", true},
                                          {"--dds-config", true},
                                          {"--system", true},
                                          {"--security", true},
                                          {"--identity", true}};

// Whether any of kDdsFlags is given.
bool hasDdsFlag(const cli::Args& args);

// `options` with the DDS flags of `args` applied. Throws std::invalid_argument (or the
// configuration's ConfigError for --system) naming the flag and a bad value.
DdsOptions ddsOptionsFrom(const cli::Args& args, DdsOptions options = {});

// One DDS participant on the configured domain. Init-time object: constructs and throws
// std::runtime_error naming the failing call.
class DdsParticipant {
 public:
  explicit DdsParticipant(const DdsOptions& options);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  dds_entity_t handle() const noexcept { return participant_; }
  std::uint32_t domainId() const noexcept { return domain_id_; }
  // "loopback (built-in)", "CYCLONEDDS_URI=...", or "--dds-config ...": for the startup log.
  const std::string& configSource() const noexcept { return config_source_; }
  // "unsecured", or "DDS Security as CN=...,O=...,C=... (certificate valid until ...)".
  const std::string& securitySource() const noexcept { return security_source_; }

 private:
  std::uint32_t domain_id_;
  dds_entity_t participant_ = 0;
  bool owns_domain_ = false;  // created the domain via dds_create_domain (registry entry)
  std::string config_source_;
  std::string security_source_ = "unsecured";
};

// QoS of the high-rate telemetry topics: reliable (ROS 2's default subscription matches), keep
// last few, and a short max blocking time so a stalled reader delays only the publisher thread.
dds_qos_t* makeTelemetryQos();
// Events: reliable, transient-local, deeper history so a late subscriber sees recent faults.
dds_qos_t* makeEventQos();
// Commands and command status: reliable, keep last 16.
dds_qos_t* makeCommandQos();

// Throws std::runtime_error "<what>: <dds_strretcode>" when rc < 0; returns rc otherwise.
dds_entity_t ddsCheck(dds_entity_t rc, const char* what);

// The thread of a reader's non-RT side (the command subscriber, the remote devices' link): it calls
// poll() again and again until stop(); poll() waits in wait(), which returns when the reader has
// data, when stop() wakes it, or after the timeout. Init-time construction throws
// std::runtime_error naming the failing call. Destroy it before the reader.
class ReaderThread {
 public:
  ReaderThread(dds_entity_t participant, dds_entity_t reader);
  ~ReaderThread();
  ReaderThread(const ReaderThread&) = delete;
  ReaderThread& operator=(const ReaderThread&) = delete;

  void wait(std::chrono::milliseconds timeout) noexcept;
  void start(std::function<void()> poll);  // no-op when running
  void stop();                             // wakes the wait and joins; no-op when stopped

 private:
  dds_entity_t waitset_ = 0, read_condition_ = 0, stop_condition_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

// Creates a topic for a descriptor on a participant (throws on failure).
dds_entity_t createTopic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                         const char* name);

}  // namespace bimanual::firmware

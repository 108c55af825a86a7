// What DDS Security refused, for the controller's report: Cyclone DDS 0.10 has no API for it, so
// the monitor reads the lines Cyclone writes to its log and discovery trace (a secured
// participant's domain traces the discovery category to these sinks, never to a file):
//   - "Non secure remote writer|reader <guid> is not allowed": an unsecured participant's endpoint;
//   - "SPDP ST0 <guid> ... (secure) NEW" then "handshake (... rguid=<guid>) succeeded": a secured
//     participant that authenticated; one that never does (another CA, a refused certificate,
//     or it left before its handshake ended) is counted as not authenticated;
//   - log lines with "handshake" and "failed" (a certificate refused, with Cyclone's reason).
// Cyclone's sinks are process-wide, so there is one monitor per process. Non-real-time: the sinks
// run on Cyclone's threads, and install() and report() take a mutex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace bimanual::firmware {

struct SecurityReport {
  std::size_t unsecured_participants = 0;  // refused: no security at all
  std::size_t unauthenticated = 0;         // secured participants discovered, never authenticated
  std::size_t authenticated = 0;           // remote participants that authenticated
  std::uint64_t handshake_failures = 0;    // handshakes that failed here (certificates refused)
  std::vector<std::string> refused;        // the last few refusals, in words
};

class SecurityMonitor {
 public:
  static SecurityMonitor& instance();

  // Routes Cyclone's log and trace to this monitor (warnings and errors still reach stderr).
  void install();
  // The discovery-trace fragment a secured domain's configuration gets (to this monitor only).
  static const char* traceConfigFragment() noexcept;

  SecurityReport report() const;
  // One of Cyclone's lines; `trace` for the discovery trace, else the log. Public for the tests.
  void consume(std::string_view line, bool trace);

 private:
  void remember(const std::string& text);
  mutable std::mutex mutex_;
  bool installed_ = false;
  std::set<std::string> unsecured_, secure_seen_, authenticated_;
  std::uint64_t handshake_failures_ = 0;
  std::deque<std::string> refused_;
};

}  // namespace bimanual::firmware

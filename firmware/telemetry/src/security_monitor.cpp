#include "bimanual/firmware/telemetry/security_monitor.hpp"

#include <dds/dds.h>

#include <cstdio>

namespace bimanual::firmware {
namespace {

constexpr std::size_t kKeptRefusals = 8;

// The participant part of a GUID "a:b:c:entity" (its first three words).
std::string participantOf(std::string_view guid) {
  std::size_t colons = 0;
  for (std::size_t i = 0; i < guid.size(); ++i) {
    if (guid[i] == ':' && ++colons == 3) return std::string(guid.substr(0, i));
  }
  return std::string(guid);
}

// The word after `marker` in `line` (up to a space, ')' or end).
std::string_view wordAfter(std::string_view line, std::string_view marker) {
  const std::size_t at = line.find(marker);
  if (at == std::string_view::npos) return {};
  const std::size_t from = at + marker.size();
  const std::size_t to = line.find_first_of(" )", from);
  return line.substr(from, to == std::string_view::npos ? std::string_view::npos : to - from);
}

void onLog(void* self, const dds_log_data_t* d) {
  const std::string_view line(d->message, d->size);
  static_cast<SecurityMonitor*>(self)->consume(line, false);
  if ((d->priority & (DDS_LC_FATAL | DDS_LC_ERROR | DDS_LC_WARNING)) != 0) {
    const bool newline = d->size > 0 && d->message[d->size - 1] == '\n';
    std::fprintf(stderr, "cyclonedds: %.*s%s", static_cast<int>(d->size), d->message,
                 newline ? "" : "\n");
  }
}

void onTrace(void* self, const dds_log_data_t* d) {
  static_cast<SecurityMonitor*>(self)->consume(std::string_view(d->message, d->size), true);
}

}  // namespace

SecurityMonitor& SecurityMonitor::instance() {
  static SecurityMonitor monitor;
  return monitor;
}

const char* SecurityMonitor::traceConfigFragment() noexcept {
  return "<CycloneDDS><Domain Id=\"any\"><Tracing><Category>discovery</Category>"
         "<OutputFile>/dev/null</OutputFile></Tracing></Domain></CycloneDDS>";
}

void SecurityMonitor::install() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (installed_) return;
  installed_ = true;
  dds_set_log_sink(onLog, this);
  dds_set_trace_sink(onTrace, this);
}

void SecurityMonitor::remember(const std::string& text) {
  refused_.push_back(text);
  if (refused_.size() > kKeptRefusals) refused_.pop_front();
}

void SecurityMonitor::consume(std::string_view line, bool trace) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!trace) {
    if (line.find("handshake") != std::string_view::npos &&
        line.find("failed") != std::string_view::npos) {
      ++handshake_failures_;
      std::string text(line);
      while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
      remember("authentication failed: " + text);
    }
    return;
  }
  for (const char* kind : {"Non secure remote writer ", "Non secure remote reader "}) {
    const std::string_view guid = wordAfter(line, kind);
    if (guid.empty()) continue;
    const std::string p = participantOf(guid);
    if (unsecured_.insert(p).second) {
      remember("participant " + p + " has no security: its endpoints were not matched");
    }
  }
  if (line.find("SPDP ST0 ") != std::string_view::npos &&
      line.find("(secure) NEW") != std::string_view::npos) {
    secure_seen_.insert(participantOf(wordAfter(line, "SPDP ST0 ")));
  }
  if (line.find("handshake (") != std::string_view::npos &&
      line.find(") succeeded") != std::string_view::npos) {
    authenticated_.insert(participantOf(wordAfter(line, "rguid=")));
  }
}

SecurityReport SecurityMonitor::report() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SecurityReport r;
  r.unsecured_participants = unsecured_.size();
  r.authenticated = authenticated_.size();
  r.handshake_failures = handshake_failures_;
  r.refused.assign(refused_.begin(), refused_.end());
  for (const std::string& p : secure_seen_) {
    if (authenticated_.count(p) != 0) continue;
    ++r.unauthenticated;
    r.refused.push_back("participant " + p +
                        " did not authenticate (another CA, a refused certificate, or it left "
                        "before its handshake ended)");
  }
  return r;
}

}  // namespace bimanual::firmware

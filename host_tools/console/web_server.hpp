// The console's HTTP and WebSocket server (Boost.Beast on one Asio thread): static files of the
// page and three.js, and /ws, where each page gets the scene once, then frames at the configured
// rate, and sends its actions (page_protocol.hpp). A page that reads slowly gets only the newest
// frame (frames are replaced, never queued), so one page cannot slow the others or the bridge.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"

namespace bimanual::console {

struct ServerOptions {
  std::string scenario;
  std::string bind = "127.0.0.1";  // beyond loopback only with TLS (checked)
  unsigned short port = 8080;      // 0: any free port
  double rate_hz = 30.0;           // frames per second to each page
  std::string web_dir;             // the page's files
  std::string three_dir = "/usr/share/javascript/three";
  double duration_s = 0.0;  // 0: until SIGINT or SIGTERM
  firmware::DdsOptions dds;
  // The credential a page's WebSocket must carry (/ws?token=...): access.hpp. Empty: a new
  // random token for this start.
  std::string credential;
  // HTTPS and WSS with this certificate chain and key (PEM); required beyond loopback.
  std::string tls_cert, tls_key;
};

// The listening options fit together: --bind is an IP address, beyond loopback only with TLS,
// and TLS has both --tls-cert and --tls-key. Throws std::invalid_argument naming the flag.
void checkListenOptions(const ServerOptions& options);

class Server {
 public:
  // Init-time: binds, joins DDS and loads the scene; throws std::runtime_error (or
  // std::invalid_argument for a bind address beyond loopback without TLS) naming what is wrong.
  Server(const ServerOptions& options, const firmware::Scenario& scenario);
  ~Server();

  void run();               // until stopped by a signal or the duration
  std::string url() const;  // with the credential: http://127.0.0.1:8080/?token=...
  std::uint32_t domainId() const;
  const std::string& ddsSource() const;
  const std::string& securitySource() const;
  std::string countsText() const;  // pages served, commands sent, refusals by reason

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bimanual::console

#include "web_server.hpp"

#include <openssl/err.h>
#include <openssl/x509.h>

#include <array>
#include <boost/asio.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast.hpp>
#include <boost/beast/ssl.hpp>
#include <chrono>
#include <csignal>
#include <deque>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bimanual/hal/clock.hpp"
#include "bimanual/host_tools/console/access.hpp"
#include "bimanual/host_tools/console/page_protocol.hpp"
#include "bimanual/host_tools/console/scene.hpp"
#include "bridge.hpp"

namespace bimanual::console {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

constexpr std::size_t kMaxQueued = 64;            // control messages per page (oldest dropped)
constexpr std::size_t kMaxPending = 256;          // commands awaiting the controller's verdict
constexpr std::size_t kMaxWsMessage = 64 * 1024;  // larger: the connection is closed
constexpr std::size_t kMaxRequest = 8 * 1024;     // HTTP header and body limits

const char* contentType(const std::string& path) {
  const auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "application/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".png")) return "image/png";
  return nullptr;
}

// Only plain relative names below a root: letters, digits, '.', '_', '-' and single '/'.
bool safeTarget(const std::string& t) {
  if (t.empty() || t[0] != '/' || t.find("..") != std::string::npos ||
      t.find("//") != std::string::npos) {
    return false;
  }
  for (const char c : t) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
          c == '/')) {
      return false;
    }
  }
  return true;
}

// The WebSocket's path, with or without a query (the token).
bool isWsTarget(std::string_view target) { return target == "/ws" || target.rfind("/ws?", 0) == 0; }

std::optional<std::string> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The server's TLS context (TLS 1.2 and later) from the configured certificate chain and key.
asio::ssl::context tlsContext(const ServerOptions& o) {
  if (o.tls_cert.empty() || o.tls_key.empty()) {
    throw std::invalid_argument("TLS needs both --tls-cert FILE and --tls-key FILE");
  }
  asio::ssl::context ctx(asio::ssl::context::tls_server);
  ctx.set_options(asio::ssl::context::default_workarounds | asio::ssl::context::no_sslv2 |
                  asio::ssl::context::no_sslv3 | asio::ssl::context::no_tlsv1 |
                  asio::ssl::context::no_tlsv1_1);
  beast::error_code ec;
  ctx.use_certificate_chain_file(o.tls_cert, ec);
  if (ec) throw std::runtime_error("--tls-cert " + o.tls_cert + ": " + ec.message());
  // OpenSSL checks the key against the certificate as it loads it (asio's code is OpenSSL's).
  ctx.use_private_key_file(o.tls_key, asio::ssl::context::pem, ec);
  if (ec && ERR_GET_REASON(static_cast<unsigned long>(ec.value())) == X509_R_KEY_VALUES_MISMATCH) {
    throw std::runtime_error("--tls-key " + o.tls_key + ": not the key of the certificate " +
                             o.tls_cert);
  }
  if (ec) throw std::runtime_error("--tls-key " + o.tls_key + ": " + ec.message());
  return ctx;
}

}  // namespace

struct Page;

struct Server::Impl {
  Impl(const ServerOptions& o, const firmware::Scenario& scenario)
      : options(o), scene(scenario), bridge(o.dds) {}

  ServerOptions options;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer timer{io};
  asio::signal_set signals{io, SIGINT, SIGTERM};
  Scene scene;
  Bridge bridge;
  PageProtocol protocol;
  Snapshot snapshot;
  std::set<std::shared_ptr<Page>> sessions;
  std::map<std::uint32_t, std::pair<std::weak_ptr<Page>, std::string>> pending;
  std::uint32_t next_seq = static_cast<std::uint32_t>(hal::monotonicNs() / 1000);
  std::uint64_t pages_opened = 0, http_served = 0, http_refused = 0, ws_closed_oversized = 0;
  std::uint64_t ws_unauthenticated = 0, commands_sent = 0, frames_sent = 0, device_states_sent = 0;
  std::uint64_t refused_watching = 0, tls_refused = 0;
  std::optional<asio::ssl::context> tls;  // set: HTTPS and WSS only
  // The one page that controls the robot: the first that asks for control, sends a command or a
  // device state while nobody controls, until it closes; the others watch.
  std::weak_ptr<Page> controller;
  std::string credential;
  std::array<std::uint64_t, 2> device_seq{};
  std::int64_t stop_at_ns = 0;
  std::string host_port;  // "127.0.0.1:8080": the Host header and Origin a page must send

  void accept();
  void tick();
  void onMessage(const std::shared_ptr<Page>& s, const std::string& text);
  void onDevice(const std::shared_ptr<Page>& s, PageVerdict v);
  bool claimControl(const std::shared_ptr<Page>& s);
  void releaseControl(const Page* s);
  void announceControl();
  std::string controlJson(const std::shared_ptr<Page>& s) const;
  void dispatchVerdicts();
  std::string bridgeJson() const;
  bool hostAllowed(const http::request<http::string_body>& req) const;
  bool authenticated(const http::request<http::string_body>& req) const;
  http::response<http::string_body> serve(const http::request<http::string_body>& req);
};

// One connected page, whatever carries it (TCP, or TLS over TCP): what the server pushes to it.
// Control messages queue (oldest dropped beyond kMaxQueued); frames replace one not yet sent.
struct Page : std::enable_shared_from_this<Page> {
  explicit Page(Server::Impl& owner) : server(owner) {}
  virtual ~Page() = default;
  Server::Impl& server;
  std::deque<std::string> queue;
  std::string frame_pending, out;
  bool have_frame = false, writing = false, closed = false;

  void push(std::string m) {
    if (queue.size() >= kMaxQueued) queue.pop_front();
    queue.push_back(std::move(m));
    write();
  }
  void frame(const std::string& f) {
    frame_pending = f;
    have_frame = true;
    write();
  }
  // The next message to send, if any and not already sending.
  bool next() {
    if (writing || closed) return false;
    if (!queue.empty()) {
      out = std::move(queue.front());
      queue.pop_front();
    } else if (have_frame) {
      out = std::move(frame_pending);
      have_frame = false;
      ++server.frames_sent;
    } else {
      return false;
    }
    writing = true;
    return true;
  }
  virtual void write() = 0;
  void close() {
    if (closed) return;
    closed = true;
    server.sessions.erase(shared_from_this());
    server.releaseControl(this);
  }
};

template <class Stream>
struct WsSession : Page {
  WsSession(Stream&& stream, Server::Impl& owner) : Page(owner), ws(std::move(stream)) {}

  websocket::stream<Stream> ws;
  beast::flat_buffer in;

  std::shared_ptr<WsSession> self() {
    return std::static_pointer_cast<WsSession>(shared_from_this());
  }
  void start(http::request<http::string_body> req) {
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.read_message_max(kMaxWsMessage);
    ws.async_accept(req, [self = self()](beast::error_code ec) {
      if (ec) return;
      self->server.sessions.insert(self);
      ++self->server.pages_opened;
      self->push(self->server.scene.sceneJson());
      self->push(self->server.controlJson(self));
      self->read();
    });
  }
  void read() {
    ws.async_read(in, [self = self()](beast::error_code ec, std::size_t) {
      if (ec) {
        if (ec == websocket::error::message_too_big) ++self->server.ws_closed_oversized;
        self->close();
        return;
      }
      const std::string text = beast::buffers_to_string(self->in.data());
      self->in.consume(self->in.size());
      self->server.onMessage(self, text);
      self->read();
    });
  }
  void write() override {
    if (!next()) return;
    ws.text(true);
    ws.async_write(asio::buffer(out), [self = self()](beast::error_code ec, std::size_t) {
      self->writing = false;
      if (ec) {
        self->close();
        return;
      }
      self->write();
    });
  }
};

using PlainStream = beast::tcp_stream;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;

// One HTTP request (TLS first when the console serves it): a file, a refusal, or the upgrade of
// an authenticated page to its WebSocket.
template <class Stream>
struct HttpSession : std::enable_shared_from_this<HttpSession<Stream>> {
  static constexpr bool kTls = std::is_same_v<Stream, TlsStream>;
  template <class... Args>
  HttpSession(Server::Impl& owner, Args&&... args)
      : stream(std::forward<Args>(args)...), server(owner) {}

  Stream stream;
  Server::Impl& server;
  beast::flat_buffer buffer;
  std::optional<http::request_parser<http::string_body>> parser;
  http::response<http::string_body> response;

  void start() {
    beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(10));
    if constexpr (kTls) {
      stream.async_handshake(asio::ssl::stream_base::server,
                             [self = this->shared_from_this()](beast::error_code ec) {
                               if (ec) {
                                 ++self->server.tls_refused;
                                 return;
                               }
                               self->readRequest();
                             });
    } else {
      readRequest();
    }
  }
  void readRequest() {
    parser.emplace();
    parser->header_limit(kMaxRequest);
    parser->body_limit(kMaxRequest);
    http::async_read(stream, buffer, *parser,
                     [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) {
                         ++self->server.http_refused;
                         return;
                       }
                       self->onRequest(self->parser->release());
                     });
  }
  void onRequest(http::request<http::string_body> req) {
    if (websocket::is_upgrade(req) &&
        isWsTarget(std::string_view(req.target().data(), req.target().size())) &&
        server.hostAllowed(req)) {
      if (!server.authenticated(req)) return refuseUnauthenticated(req);
      beast::get_lowest_layer(stream).expires_never();
      std::make_shared<WsSession<Stream>>(std::move(stream), server)->start(std::move(req));
      return;
    }
    response = server.serve(req);
    send();
  }
  void refuseUnauthenticated(const http::request<http::string_body>& req) {
    ++server.ws_unauthenticated;
    response = {http::status::unauthorized, req.version()};
    response.set(http::field::content_type, "text/plain; charset=utf-8");
    response.keep_alive(false);
    response.body() =
        "no or wrong token: open the URL bimanual_console printed at start (with ?token=...)\n";
    response.prepare_payload();
    send();
  }
  void send() {
    http::async_write(stream, response,
                      [self = this->shared_from_this()](beast::error_code, std::size_t) {
                        if constexpr (kTls) {
                          self->stream.async_shutdown([self](beast::error_code) {});
                        } else {
                          beast::error_code ignored;
                          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
                        }
                      });
  }
};

bool Server::Impl::authenticated(const http::request<http::string_body>& req) const {
  const auto token = tokenOf(std::string_view(req.target().data(), req.target().size()));
  return token && sameCredential(*token, credential);
}

bool Server::Impl::hostAllowed(const http::request<http::string_body>& req) const {
  // A page from elsewhere must not reach the robot through the operator's browser: the Host
  // (DNS rebinding) and a browser's Origin (cross-site WebSocket) must name this console.
  const std::string host(req[http::field::host]);
  const std::string port = host_port.substr(host_port.rfind(':'));
  const bool host_ok = host == host_port || host == "localhost" + port;
  const auto origin = req.find(http::field::origin);
  if (origin == req.end()) return host_ok;  // not a browser (tests, scripts)
  const std::string o(origin->value());
  const std::string scheme = tls ? "https://" : "http://";
  return host_ok && (o == scheme + host_port || o == scheme + "localhost" + port);
}

http::response<http::string_body> Server::Impl::serve(const http::request<http::string_body>& req) {
  auto reply = [&](http::status status, std::string body, const char* type) {
    http::response<http::string_body> r{status, req.version()};
    r.set(http::field::server, "bimanual_console");
    r.set(http::field::content_type, type);
    r.set(http::field::cache_control, "no-store");
    r.set("X-Content-Type-Options", "nosniff");
    r.set("Content-Security-Policy",
          "default-src 'self'; connect-src 'self'; style-src 'self'; img-src 'self' data:");
    r.keep_alive(false);
    r.body() = std::move(body);
    r.prepare_payload();
    return r;
  };
  const auto refuse = [&](http::status status, const std::string& why) {
    ++http_refused;
    return reply(status, why + "\n", "text/plain; charset=utf-8");
  };
  if (!hostAllowed(req)) return refuse(http::status::forbidden, "Host or Origin not allowed");
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    return refuse(http::status::method_not_allowed, "only GET");
  }
  std::string target(req.target());
  if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
  if (!safeTarget(target)) return refuse(http::status::not_found, "not found");
  std::string path;
  if (target == "/") {
    path = options.web_dir + "/index.html";
  } else if (target.rfind("/three/", 0) == 0) {
    path = options.three_dir + target.substr(6);
  } else {
    path = options.web_dir + target;
  }
  const char* type = contentType(path);
  const auto body = type ? readFile(path) : std::nullopt;
  if (!body) return refuse(http::status::not_found, "not found");
  ++http_served;
  return reply(http::status::ok, req.method() == http::verb::head ? "" : *body, type);
}

void Server::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!ec && tls) {
      std::make_shared<HttpSession<TlsStream>>(*this, std::move(socket), *tls)->start();
    } else if (!ec) {
      std::make_shared<HttpSession<PlainStream>>(*this, std::move(socket))->start();
    }
    if (acceptor.is_open()) accept();
  });
}

std::string Server::Impl::bridgeJson() const {
  const PageCounters& c = protocol.counters();
  json refused = json::object();
  for (std::size_t r = 1; r < kRefusalCount; ++r) {
    refused[refusalName(static_cast<Refusal>(r))] = c.refused[r];
  }
  return json{{"pages", sessions.size()},
              {"accepted", c.accepted},
              {"device_states_sent", device_states_sent},
              {"refused", refused},
              {"refused_total", c.refusedTotal()},
              {"closed_oversized", ws_closed_oversized},
              {"unauthenticated", ws_unauthenticated},
              {"refused_watching", refused_watching}}
      .dump();
}

// A device state: forwarded as it came (the controller watches its age), numbered per hand here;
// answered only when refused.
void Server::Impl::onDevice(const std::shared_ptr<Page>& s, PageVerdict v) {
  std::string error;
  v.device.sequence = ++device_seq[static_cast<std::size_t>(v.hand)];
  v.device.time_ns = static_cast<std::uint64_t>(hal::monotonicNs());
  if (!bridge.sendDevice(v.device, v.hand, error)) {
    s->push(json{{"type", "refused"}, {"kind", "dds"}, {"reason", error}}.dump());
    return;
  }
  ++device_states_sent;
}

void Server::Impl::onMessage(const std::shared_ptr<Page>& s, const std::string& text) {
  const std::uint32_t seq = next_seq++;
  PageVerdict v = protocol.parse(text, seq, hal::monotonicNs());
  if (v.refusal == Refusal::kNone && !claimControl(s)) {
    ++refused_watching;
    s->push(json{{"type", "refused"},
                 {"id", v.client_id},
                 {"kind", "watching"},
                 {"reason", "this page watches: another page controls the robot"}}
                .dump());
    return;
  }
  if (v.is_control_request) return;  // claimControl announced it
  if (v.is_device && v.refusal == Refusal::kNone) return onDevice(s, std::move(v));
  json reply{{"id", v.client_id}};
  std::string error;
  if (v.refusal != Refusal::kNone) {
    reply.update({{"type", "refused"}, {"kind", refusalName(v.refusal)}, {"reason", v.reason}});
  } else if (!bridge.send(v.command, error)) {
    reply.update({{"type", "refused"}, {"kind", "dds"}, {"reason", error}});
  } else {
    ++commands_sent;
    pending[seq] = {s, v.client_id};
    if (pending.size() > kMaxPending) pending.erase(pending.begin());
    reply.update({{"type", "sent"}, {"seq", seq}});
  }
  s->push(reply.dump());
}

bool Server::Impl::claimControl(const std::shared_ptr<Page>& s) {
  const auto c = controller.lock();
  if (c) return c == s;
  controller = s;
  announceControl();
  return true;
}

void Server::Impl::releaseControl(const Page* s) {
  const auto c = controller.lock();
  if (c && c.get() != s) return;
  controller.reset();
  announceControl();
}

// What one page is: "yours" (it controls), "watching" (another page does) or "free".
std::string Server::Impl::controlJson(const std::shared_ptr<Page>& s) const {
  const auto c = controller.lock();
  const char* state = !c ? "free" : c == s ? "yours" : "watching";
  return json{{"type", "control"}, {"state", state}}.dump();
}

void Server::Impl::announceControl() {
  for (const auto& s : std::set<std::shared_ptr<Page>>(sessions)) s->push(controlJson(s));
}

void Server::Impl::dispatchVerdicts() {
  bridge.verdicts([this](const bimanual_msgs_msg_dds__CommandStatus_& v) {
    const auto it = pending.find(v.seq);
    if (it == pending.end()) return;  // another sender's command
    if (const auto s = it->second.first.lock()) {
      s->push(json{{"type", "verdict"},
                   {"id", it->second.second},
                   {"seq", v.seq},
                   {"accepted", v.accepted},
                   {"text", std::string(v.text, strnlen(v.text, sizeof v.text))}}
                  .dump());
    }
    pending.erase(it);
  });
}

void Server::Impl::tick() {
  bridge.poll(snapshot);
  dispatchVerdicts();
  if (!sessions.empty()) {
    const std::string frame = scene.frameJson(snapshot, bridgeJson());
    for (const auto& s : std::set<std::shared_ptr<Page>>(sessions)) s->frame(frame);
  }
  if (stop_at_ns > 0 && hal::monotonicNs() >= stop_at_ns) {
    io.stop();
    return;
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / options.rate_hz));
  timer.expires_at(timer.expiry() + period);
  timer.async_wait([this](beast::error_code ec) {
    if (!ec) tick();
  });
}

void checkListenOptions(const ServerOptions& options) {
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.bind, ec);
  if (ec) throw std::invalid_argument("--bind '" + options.bind + "' is not an IP address");
  const bool tls = !options.tls_cert.empty() || !options.tls_key.empty();
  if (!address.is_loopback() && !tls) {
    throw std::invalid_argument("--bind " + options.bind +
                                " is not loopback: beyond loopback the console serves TLS only "
                                "(--tls-cert FILE --tls-key FILE)");
  }
  if (tls && (options.tls_cert.empty() || options.tls_key.empty())) {
    throw std::invalid_argument("TLS needs both --tls-cert FILE and --tls-key FILE");
  }
}

Server::Server(const ServerOptions& options, const firmware::Scenario& scenario) {
  checkListenOptions(options);  // before Impl joins DDS: a refused command line opens nothing
  impl_ = std::make_unique<Impl>(options, scenario);
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.bind, ec);
  const bool tls = !options.tls_cert.empty() || !options.tls_key.empty();
  Impl& i = *impl_;
  i.credential = options.credential.empty() ? newToken() : options.credential;
  if (tls) i.tls.emplace(tlsContext(options));
  const tcp::endpoint endpoint(address, options.port);
  i.acceptor.open(endpoint.protocol());
  i.acceptor.set_option(asio::socket_base::reuse_address(true));
  i.acceptor.bind(endpoint, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + options.bind + ":" +
                             std::to_string(options.port) + ": " + ec.message());
  i.acceptor.listen();
  const std::string host = address.is_v6() ? "[" + options.bind + "]" : options.bind;
  i.host_port = host + ":" + std::to_string(i.acceptor.local_endpoint().port());
  if (!readFile(options.web_dir + "/index.html")) {
    throw std::runtime_error("no page at " + options.web_dir + "/index.html (--web DIR)");
  }
  if (!readFile(options.three_dir + "/three.min.js")) {
    throw std::runtime_error("no three.js at " + options.three_dir +
                             "/three.min.js (Debian package libjs-three, or --three DIR)");
  }
}

Server::~Server() = default;

void Server::run() {
  Impl& i = *impl_;
  if (i.options.duration_s > 0.0) {
    i.stop_at_ns = hal::monotonicNs() + static_cast<std::int64_t>(i.options.duration_s * 1e9);
  }
  i.signals.async_wait([&i](beast::error_code, int) { i.io.stop(); });
  i.accept();
  i.timer.expires_after(std::chrono::milliseconds(0));
  i.timer.async_wait([&i](beast::error_code ec) {
    if (!ec) i.tick();
  });
  i.io.run();
}

std::string Server::url() const {
  return (impl_->tls ? "https://" : "http://") + impl_->host_port + "/?token=" + impl_->credential;
}
std::uint32_t Server::domainId() const { return impl_->bridge.domainId(); }
const std::string& Server::ddsSource() const { return impl_->bridge.configSource(); }
const std::string& Server::securitySource() const { return impl_->bridge.securitySource(); }

std::string Server::countsText() const {
  const Impl& i = *impl_;
  return "pages " + std::to_string(i.pages_opened) + ", files " + std::to_string(i.http_served) +
         ", HTTP refused " + std::to_string(i.http_refused) + ", TLS handshakes refused " +
         std::to_string(i.tls_refused) + ", frames " + std::to_string(i.frames_sent) +
         ", commands sent " + std::to_string(i.commands_sent) + ", page messages refused " +
         std::to_string(i.protocol.counters().refusedTotal()) + " " + i.bridgeJson();
}

}  // namespace bimanual::console

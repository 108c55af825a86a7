// bimanual_console: the remote operator's station in a browser (docs/console.md). Serves the page
// (web/ and three.js from Debian's libjs-three) over HTTP and bridges it and the controller's DDS
// topics over a WebSocket: telemetry goes to the page decimated to --rate, the page's actions come
// back as the controller's validated commands. HTTP and WebSocket: Boost.Beast on one Asio thread.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual/host_tools/console/access.hpp"
#include "web_server.hpp"

namespace {

using namespace bimanual;

constexpr const char* kUsage =
    "usage: bimanual_console --scenario FILE [--bind ADDR] [--port N] [--rate HZ]\n"
    "                        [--web DIR] [--three DIR] [--duration S] [--domain N]\n"
    "                        [--dds-config FILE] [--system FILE | --security DIR]\n"
    "                        [--identity NAME]\n"
    "                        [--credential-file FILE] [--tls-cert FILE --tls-key FILE]\n"
    "  --scenario FILE  the scenario the firmware runs (robot, table, fixtures, object)\n"
    "  --bind ADDR      listening address (default 127.0.0.1; beyond loopback only with TLS)\n"
    "  --port N         TCP port, 0..65535 (default 8080; 0 = any free port, printed)\n"
    "  --rate HZ        telemetry frames per second to the page (default 30, 1..60)\n"
    "  --web DIR        the page's files (default: the installed ones)\n"
    "  --three DIR      three.js (default /usr/share/javascript/three, Debian's libjs-three)\n"
    "  --duration S     stop after S seconds, 0..1e7 (default and 0: run until SIGINT or\n"
    "                   SIGTERM)\n"
    "  --domain N       the DDS domain, 0..230 (default 0); --dds-config FILE: a Cyclone file\n"
    "                   or XML (default: CYCLONEDDS_URI, else loopback only)\n"
    "  --credential-file FILE  the credential a browser must present (first line, >= 16 of\n"
    "                   [A-Za-z0-9._~-], the file readable by its owner only); default: a new\n"
    "                   random token at each start, in the URL printed below\n"
    "  --tls-cert FILE --tls-key FILE  serve HTTPS and WSS with this certificate chain and\n"
    "                   private key (PEM); required for a --bind beyond loopback\n"
    "  --security DIR   DDS Security from this site folder instead of the scenario's system\n"
    "                   configuration (security.directory); --system FILE: that of another\n"
    "                   system configuration; --identity NAME: default station\n";

// <prefix>/share/bimanual/console beside an installed <prefix>/bin/bimanual_console, else the
// source tree's (a build).
std::string defaultWebDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/bimanual/console";
    if (std::filesystem::exists(installed / "index.html", ec)) return installed.string();
  }
  return BIMANUAL_CONSOLE_SOURCE_WEB_DIR;
}

const std::vector<cli::Flag> kFlags = cli::withFlags({{"--scenario", true},
                                                      {"--bind", true},
                                                      {"--port", true},
                                                      {"--rate", true},
                                                      {"--web", true},
                                                      {"--three", true},
                                                      {"--duration", true},
                                                      {"--tls-cert", true},
                                                      {"--tls-key", true},
                                                      {"--credential-file", true}},
                                                     firmware::kDdsFlags);

// Throws std::invalid_argument naming the flag (std::runtime_error for the credential file, a
// ConfigError for --system); exits 0 after --help.
console::ServerOptions parse(int argc, char** argv) {
  const cli::Args args(argc, argv, kFlags);
  if (args.help()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  console::ServerOptions o;
  o.dds = firmware::ddsOptionsFrom(args, o.dds);
  o.scenario = args.value("--scenario");
  if (o.scenario.empty()) throw std::invalid_argument("--scenario FILE is required");
  o.bind = args.value("--bind", o.bind);
  if (args.has("--port")) {
    o.port = static_cast<unsigned short>(cli::integer("--port", args.value("--port"), 0, 65535));
  }
  if (args.has("--rate")) o.rate_hz = cli::numberIn("--rate", args.value("--rate"), 1.0, 60.0);
  o.web_dir = args.value("--web", defaultWebDir());
  o.three_dir = args.value("--three", o.three_dir);
  if (args.has("--duration")) {
    o.duration_s = cli::numberIn("--duration", args.value("--duration"), 0.0, 1e7);
  }
  o.tls_cert = args.value("--tls-cert");
  o.tls_key = args.value("--tls-key");
  if (args.has("--credential-file")) {
    o.credential = console::readCredentialFile(args.value("--credential-file"));
  }
  console::checkListenOptions(o);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  console::ServerOptions options;
  try {
    options = parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bimanual_console: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::runtime_error& e) {  // the credential file
    std::fprintf(stderr, "bimanual_console: %s\n", e.what());
    return 2;
  }
  try {
    const firmware::Scenario scenario = firmware::loadScenario(options.scenario);
    firmware::DdsSecurity& security = options.dds.security;
    if (security.directory.empty()) security.directory = scenario.system.security_directory;
    if (security.identity.empty()) security.identity = "station";
    console::Server server(options, scenario);
    std::printf("bimanual_console: open %s in a browser (scenario %s, DDS domain %u, %s, %s)\n",
                server.url().c_str(), scenario.name.c_str(), server.domainId(),
                server.ddsSource().c_str(), server.securitySource().c_str());
    std::fflush(stdout);
    server.run();
    std::printf("bimanual_console: %s\n", server.countsText().c_str());
    return 0;
  } catch (const std::invalid_argument& e) {  // the options do not fit together (--bind, TLS)
    std::fprintf(stderr, "bimanual_console: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bimanual_console: error: %s\n", e.what());
    return 1;
  }
}

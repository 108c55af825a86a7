// bimanual_console: the remote operator's station in a browser (docs/console.md). Serves the page
// (web/ and three.js from Debian's libjs-three) over HTTP and bridges it and the controller's DDS
// topics over a WebSocket: telemetry goes to the page decimated to --rate, the page's actions come
// back as the controller's validated commands. HTTP and WebSocket: Boost.Beast on one Asio thread.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/host_tools/console/access.hpp"
#include "web_server.hpp"

namespace {

using namespace bimanual;

constexpr const char* kUsage =
    "usage: bimanual_console --scenario FILE [--bind ADDR] [--port N] [--rate HZ]\n"
    "                        [--web DIR] [--three DIR] [--duration S] [--domain N]\n"
    "                        [--dds-config FILE] [--security DIR] [--identity NAME]\n"
    "                        [--credential-file FILE] [--tls-cert FILE --tls-key FILE]\n"
    "  --scenario FILE  the scenario the firmware runs (robot, table, fixtures, object)\n"
    "  --bind ADDR      listening address (default 127.0.0.1; beyond loopback only with TLS)\n"
    "  --port N         TCP port (default 8080; 0 = any free port, printed)\n"
    "  --rate HZ        telemetry frames per second to the page (default 30, 1..60)\n"
    "  --web DIR        the page's files (default: the installed ones)\n"
    "  --three DIR      three.js (default /usr/share/javascript/three, Debian's libjs-three)\n"
    "  --duration S     stop after S seconds (default: run until SIGINT or SIGTERM)\n"
    "  --credential-file FILE  the credential a browser must present (first line, >= 16 of\n"
    "                   [A-Za-z0-9._~-], the file readable by its owner only); default: a new\n"
    "                   random token at each start, in the URL printed below\n"
    "  --tls-cert FILE --tls-key FILE  serve HTTPS and WSS with this certificate chain and\n"
    "                   private key (PEM); required for a --bind beyond loopback\n"
    "  --security DIR   DDS Security from this site folder instead of the scenario's system\n"
    "                   configuration (security.directory); --identity NAME: default station\n";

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

console::ServerOptions parse(int argc, char** argv) {
  console::ServerOptions o;
  o.web_dir = defaultWebDir();
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (!seen.insert(a).second) throw std::invalid_argument(a + " is given twice");
    if (firmware::parseDdsOption(argc, argv, i, o.dds)) continue;
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--scenario") {
      o.scenario = value();
    } else if (a == "--bind") {
      o.bind = value();
    } else if (a == "--port") {
      o.port = static_cast<unsigned short>(cli::integer(a, value(), 0, 65535));
    } else if (a == "--rate") {
      o.rate_hz = cli::numberIn(a, value(), 1.0, 60.0);
    } else if (a == "--web") {
      o.web_dir = value();
    } else if (a == "--three") {
      o.three_dir = value();
    } else if (a == "--duration") {
      o.duration_s = cli::numberIn(a, value(), 0.0, 1e7);
    } else if (a == "--tls-cert") {
      o.tls_cert = value();
    } else if (a == "--tls-key") {
      o.tls_key = value();
    } else if (a == "--credential-file") {
      o.credential = console::readCredentialFile(value());
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
  if (o.scenario.empty()) throw std::invalid_argument("--scenario FILE is required");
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

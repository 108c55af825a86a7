#include "bimanual/host_tools/console/access.hpp"

#include <sys/random.h>
#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace bimanual::console {
namespace {

bool urlSafe(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '~' || c == '-';
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("--credential-file " + path + ": " + what);
}

}  // namespace

std::string newToken() {
  std::array<unsigned char, 16> bytes{};
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = getrandom(bytes.data() + got, bytes.size() - got, 0);
    if (n < 0 && errno != EINTR)
      throw std::runtime_error("getrandom: " + std::string(std::strerror(errno)));
    if (n > 0) got += static_cast<std::size_t>(n);
  }
  static const char* hex = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token += hex[b >> 4];
    token += hex[b & 0xf];
  }
  return token;
}

std::string readCredentialFile(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    fail(path, std::string("cannot read it (") + std::strerror(errno) + ")");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    fail(path, "group or others may read it: chmod 600 it (it is the key to the robot)");
  }
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) fail(path, "cannot read its first line");
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  if (line.size() < 16) fail(path, "the credential must be at least 16 characters");
  for (const char c : line) {
    if (!urlSafe(c)) fail(path, "the credential may hold only letters, digits and . _ ~ -");
  }
  return line;
}

std::optional<std::string> tokenOf(std::string_view target) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return std::nullopt;
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (pair.rfind("token=", 0) == 0) return std::string(pair.substr(6));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

bool sameCredential(std::string_view given, std::string_view expected) noexcept {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= static_cast<unsigned char>(g ^ static_cast<unsigned char>(expected[i]));
  }
  return diff == 0;
}

}  // namespace bimanual::console

// Other processes for the tests: peers spawned with their output captured to a file (posix_spawn),
// commands run for their stdout (popen), and reading what they wrote (stats lines, CSV rows).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_paths.hpp"

extern char** environ;

namespace bimanual::test {

// Starts argv[0] with argv, stdout and stderr to out_path. Throws if it cannot start.
inline pid_t spawnProcess(const std::vector<std::string>& argv, const std::string& out_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  return pid;
}

// Runs `cmd` through the shell (the caller writes any redirection) and waits for it; `output` gets
// what it wrote to stdout. Returns its exit status, -1 if it did not exit normally.
inline int runCommand(const std::string& cmd, std::string& output) {
  output.clear();
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits for the process; returns its exit status (or 128 + signal).
inline int waitProcess(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// The exit status (as waitProcess) once the process has ended, else nullopt; never blocks.
inline std::optional<int> pollProcess(pid_t pid) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == 0) return std::nullopt;
  if (r != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Parses "key=value" tokens of the line starting with prefix (e.g. "stats").
inline std::map<std::string, double> parseStats(const std::string& text,
                                                const std::string& prefix) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix + " ", 0) != 0) continue;
    std::istringstream tokens(line.substr(prefix.size()));
    for (std::string tok; tokens >> tok;) {
      const auto eq = tok.find('=');
      if (eq != std::string::npos) out[tok.substr(0, eq)] = std::stod(tok.substr(eq + 1));
    }
  }
  return out;
}

// Data rows of a CSV file (lines after the header).
inline std::vector<std::string> csvRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (!line.empty()) rows.push_back(line);
  }
  return rows;
}

// The n-th (0-based) comma-separated field of a CSV row.
inline std::string csvField(const std::string& row, std::size_t n) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    start = row.find(',', start);
    if (start == std::string::npos) return "";
    ++start;
  }
  return row.substr(start, row.find(',', start) - start);
}

}  // namespace bimanual::test

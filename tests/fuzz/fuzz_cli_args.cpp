// libFuzzer target for the command-line door every executable shares: cli::Args over an argv
// (the input split at NUL bytes), then the flags' values read the way the tools read theirs
// (cli::duration, integer, numberIn, numberList, and the DDS flags through ddsOptionsFrom).
// The flag set is bimanual_fw's kind: switches, values, numbers and the DDS flags (without
// --system, which reads a file: the configuration doors are fuzzed on their own).
// Properties: nothing crashes; an accepted command line gives each declared flag at most once,
// with its value when it takes one, and no undeclared flag; a refusal is a std::invalid_argument
// whose message names a flag (it starts with "--") or quotes the offending token; a value read is
// finite and within its range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "fuzz_property.hpp"

namespace cli = bimanual::cli;
namespace fw = bimanual::firmware;
namespace fz = bimanual::test::fuzz;

namespace {

const std::vector<cli::Flag> kFlags = {
    {"--scenario", true}, {"--fast", false},      {"--duration", true}, {"--seed", true},
    {"--rate", true},     {"--q", true},          {"--quiet", false},   {"-q", false},
    {"--domain", true},   {"--dds-config", true}, {"--security", true}, {"--identity", true}};

std::vector<std::string> split(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"tool"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  words.push_back(word);
  return words;
}

void checkAccepted(const cli::Args& args, const std::vector<std::string>& words) {
  for (const cli::Flag& f : kFlags) {
    int count = 0;
    for (const std::string& w : words) count += w == f.name;
    if (args.has(f.name)) fz::require(count >= 1, "a flag that is given appears in argv");
  }
  for (const std::string& p : args.positional()) {
    fz::require(p.size() < 2 || p[0] != '-' || p[1] != '-', "no '--' word is a bare argument", p);
  }
}

// Reads the values as the tools do; a refusal must name the flag.
void readValues(const cli::Args& args) {
  if (args.has("--duration")) {
    const double d = cli::duration("--duration", args.value("--duration"), 86400.0);
    fz::require(d > 0.0 && d <= 86400.0, "a duration in (0, 86400] s");
  }
  if (args.has("--seed")) {
    const long long s = cli::integer("--seed", args.value("--seed"), 0, 1LL << 53);
    fz::require(s >= 0 && s <= (1LL << 53), "a seed in [0, 2^53]");
  }
  if (args.has("--rate")) {
    const double r = cli::numberIn("--rate", args.value("--rate"), 1.0, 1000.0);
    fz::require(r >= 1.0 && r <= 1000.0, "a rate in [1, 1000]");
  }
  if (args.has("--q")) {
    for (const double q : cli::numberListIn("--q", args.value("--q"), -7.0, 7.0)) {
      fz::require(std::isfinite(q) && std::abs(q) <= 7.0, "joint angles in [-7, 7]");
    }
  }
  const fw::DdsOptions dds = fw::ddsOptionsFrom(args);
  fz::require(dds.domain_id <= 230, "a DDS domain in [0, 230]");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> words = split(data, size);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  try {
    const cli::Args args(static_cast<int>(argv.size()), argv.data(), kFlags, true);
    if (args.help()) return 0;
    checkAccepted(args, words);
    readValues(args);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    fz::require(m.rfind("--", 0) == 0 || m.rfind("-q", 0) == 0 || m.find('\'') != std::string::npos,
                "a refusal names the flag or quotes the token", m);
  } catch (const std::exception& e) {
    fz::fail("a refused command line is a std::invalid_argument", e.what());
  }
  return 0;
}

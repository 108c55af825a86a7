// bimanual_fw refuses a bad command line before it loads anything: exit status 2, the usage text,
// and a first line that names the flag and says why.
#include <gtest/gtest.h>

#include <string>

#include "process_helpers.hpp"
#include "test_paths.hpp"

namespace bimanual::test {
namespace {

struct Case {
  std::string args;
  std::string says;
};

TEST(FwOptions, BadFlagsAreRefusedNamingTheFlag) {
  const std::string scenario = " --scenario " + sourcePath("config/scenarios/box_translation.yaml");
  const Case cases[] = {
      {scenario + " --duration -1", "bimanual_fw: --duration: '-1' must be > 0 s"},
      {scenario + " --duration 5s", "bimanual_fw: --duration: '5s' is not a number"},
      {scenario + " --duration nan", "bimanual_fw: --duration: 'nan' is not finite"},
      {scenario + " --seed -3", "bimanual_fw: --seed: '-3' must be a whole number in [0, "},
      {scenario + " --seed 1.5", "bimanual_fw: --seed: '1.5' is not a whole number"},
      {scenario + " --overrun-cycles 0", "bimanual_fw: --overrun-cycles: '0' must be a whole"},
      {scenario + " --domain 231",
       "bimanual_fw: --domain: '231' must be a whole number in [0, 230]"},
      {scenario + " --fast --fast", "bimanual_fw: --fast is given twice"},
      {scenario + " --speed 2", "bimanual_fw: unknown option '--speed'"},
      {scenario + " --summary", "bimanual_fw: --summary needs a value"},
      {" --backend sim", "bimanual_fw: --scenario FILE is required"},
      {scenario + " --haptic sigma", "bimanual_fw: --haptic: 'sigma' is neither local nor dds"},
      {scenario + " --haptic dds", "bimanual_fw: --haptic dds needs --dds"},
      {scenario + " --haptic dds --dds --fast", "bimanual_fw: --haptic dds runs in real time"},
      {scenario + " --security", "bimanual_fw: --security needs a value"},
      {scenario + " --identity ''", "bimanual_fw: --identity needs a non-empty value"},
      {scenario + " --system x.yaml", "bimanual_fw: --system: bimanual_fw takes the system"},
  };
  for (const Case& c : cases) {
    std::string out;
    const int rc = runCommand(std::string(BIMANUAL_FW) + c.args + " 2>&1", out);
    EXPECT_EQ(rc, 2) << c.args << "\n" << out;
    EXPECT_EQ(out.rfind(c.says, 0), 0u) << c.args << "\n" << out;
    EXPECT_NE(out.find("usage: bimanual_fw"), std::string::npos) << c.args;
  }
}

}  // namespace
}  // namespace bimanual::test

// The shared command-line parser: the flags a tool declares, each at most once, each value present;
// anything else is refused naming the flag and why.
#include "bimanual/firmware/cli/args.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "error_of.hpp"

namespace bimanual::cli {
namespace {

const std::vector<Flag> kFlags = {{"--duration", true}, {"--fast", false}, {"-q", false}};

Args parse(const std::vector<std::string>& words, bool takes_positional = false) {
  std::vector<const char*> argv = {"tool"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  return Args(static_cast<int>(argv.size()), argv.data(), kFlags, takes_positional);
}

// what() of the std::invalid_argument parsing `words` throws ("" and a failure when none).
std::string refusal(std::vector<std::string> words, bool takes_positional = false) {
  return test::errorOf<std::invalid_argument>([&] { parse(std::move(words), takes_positional); });
}

TEST(CliArgs, FlagsAndTheirValues) {
  const Args a = parse({"--duration", "-1", "-q"});
  EXPECT_FALSE(a.help());
  EXPECT_TRUE(a.has("--duration"));
  EXPECT_EQ(a.value("--duration"), "-1");  // a negative number is a value, not a flag
  EXPECT_TRUE(a.has("-q"));
  EXPECT_FALSE(a.has("--fast"));
  EXPECT_TRUE(a.positional().empty());
  EXPECT_EQ(parse({}).value("--duration", "10"), "10");
  EXPECT_EQ(parse({"--duration", ""}).value("--duration", "10"), "");  // given, though empty
}

TEST(CliArgs, UnknownFlagsAreRefused) {
  EXPECT_EQ(refusal({"--speed", "2"}), "unknown option '--speed'");
  EXPECT_EQ(refusal({"-x"}), "unknown option '-x'");
  EXPECT_EQ(refusal({"--"}), "unknown option '--'");
}

TEST(CliArgs, RepeatedFlagsAreRefused) {
  EXPECT_EQ(refusal({"--fast", "--fast"}), "--fast is given twice");
  EXPECT_EQ(refusal({"--duration", "1", "--duration", "1"}), "--duration is given twice");
}

TEST(CliArgs, MissingValuesAreRefused) {
  EXPECT_EQ(refusal({"--duration"}), "--duration needs a value");
  EXPECT_EQ(refusal({"--duration", "--fast"}), "--duration needs a value");
}

TEST(CliArgs, BareArgumentsOnlyWhenTheToolTakesThem) {
  EXPECT_EQ(refusal({"file.log"}), "unexpected argument 'file.log'");
  EXPECT_EQ(refusal({"--fast", "-"}), "unexpected argument '-'");
  const Args a = parse({"target", "-0.5", "--fast", "-inf", "-", "nan"}, true);
  EXPECT_EQ(a.positional(), (std::vector<std::string>{"target", "-0.5", "-inf", "-", "nan"}));
  EXPECT_TRUE(a.has("--fast"));
  EXPECT_EQ(refusal({"target", "--speed"}, true), "unknown option '--speed'");
}

TEST(CliArgs, HelpWinsOverEverythingElse) {
  EXPECT_TRUE(parse({"-h"}).help());
  EXPECT_TRUE(parse({"--speed", "--fast", "--fast", "--help"}).help());
  EXPECT_TRUE(parse({"--duration", "--help"}).help());
  EXPECT_FALSE(parse({"--help"}).has("--help"));
}

TEST(CliArgs, ValueOfAnUndeclaredFlagIsAProgrammingError) {
  EXPECT_THROW(parse({}).value("--speed"), std::logic_error);
  EXPECT_THROW(parse({}).value("--fast"), std::logic_error);
}

TEST(CliArgs, SharedFlagsAreAppended) {
  const Flag more[] = {{"--domain", true}};
  const std::vector<Flag> all = withFlags({{"--fast", false}}, more);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_STREQ(all[1].name, "--domain");
}

}  // namespace
}  // namespace bimanual::cli

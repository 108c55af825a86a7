#include "bimanual/firmware/config/yaml_reader.hpp"

#include <gtest/gtest.h>

namespace bimanual::firmware {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kDoc =
    "object:\n"
    "  mass: 3.0\n"
    "  friction: abc\n"
    "  com_L: [0.0, 0.1, 0.0]\n"
    "  size: [0.2, 0.2]\n"
    "  name: box\n";

TEST(YamlReader, ReadsValuesWithinRange) {
  const ConfigNode object = ConfigNode::loadString(kDoc, "test.yaml").child("object");
  EXPECT_DOUBLE_EQ(object.number("mass", 0.0, 50.0), 3.0);
  EXPECT_EQ(object.vector<3>("com_L")(1), 0.1);
  EXPECT_EQ(object.string("name"), "box");
  EXPECT_DOUBLE_EQ(object.numberOr("absent", 7.0), 7.0);
}

TEST(YamlReader, ErrorsNameFileLineAndKeyPath) {
  const ConfigNode object = ConfigNode::loadString(kDoc, "test.yaml").child("object");
  const std::string bad_number = errorOf([&] { object.number("friction"); });
  EXPECT_NE(bad_number.find("test.yaml:3:"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("object.friction"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("'abc'"), std::string::npos) << bad_number;

  const std::string out_of_range = errorOf([&] { object.number("mass", 0.0, 1.0); });
  EXPECT_NE(out_of_range.find("outside [0, 1]"), std::string::npos) << out_of_range;

  const std::string wrong_length = errorOf([&] { object.vector<3>("size"); });
  EXPECT_NE(wrong_length.find("list of 3 numbers, got 2 entries"), std::string::npos)
      << wrong_length;

  const std::string missing = errorOf([&] { object.number("height"); });
  EXPECT_NE(missing.find("missing key 'height'"), std::string::npos) << missing;
}

TEST(YamlReader, UnknownKeysAreRejected) {
  const ConfigNode object = ConfigNode::loadString(kDoc, "test.yaml").child("object");
  const std::string typo = errorOf([&] {
    object.rejectUnknownKeys({"mass", "friction", "com_L", "name"});
  });
  EXPECT_NE(typo.find("unknown key 'size'"), std::string::npos) << typo;
}

TEST(YamlReader, SyntaxErrorsNameTheLine) {
  const std::string syntax =
      errorOf([] { ConfigNode::loadString("a: 1\nb: [1, 2\nc: 3\n", "broken.yaml"); });
  EXPECT_NE(syntax.find("broken.yaml:"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
  const std::string missing_file = errorOf([] { ConfigNode::loadFile("/nonexistent/x.yaml"); });
  EXPECT_NE(missing_file.find("cannot open"), std::string::npos) << missing_file;
  // A directory (a scenario's `system: .`, found by fuzz_config_scenario:
  // tests/fuzz/corpus/config_scenario/regression_system_is_a_directory.yaml).
  EXPECT_EQ(errorOf([] { ConfigNode::loadFile(BIMANUAL_SOURCE_DIR "/config"); }),
            BIMANUAL_SOURCE_DIR "/config: is a directory, not a configuration file");
}

// A key written twice in one mapping: yaml-cpp would keep the first and ignore the second.
TEST(YamlReader, ANulByteIsRefusedAtItsLineAndColumn) {
  // yaml-cpp kept it in the scalar, and a path holding it was cut in the error message (found by
  // fuzz_config_system: tests/fuzz/corpus/config_system/regression_nul_in_path.yaml).
  const std::string yaml("parts:\n  seiko: seiko.yaml\0 x\n", 30);
  try {
    (void)ConfigNode::loadString(yaml, "nul.yaml");
    ADD_FAILURE() << "a NUL byte was accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "nul.yaml:2:20: a NUL byte: a configuration file is YAML text");
  }
}

TEST(YamlReader, AKeyGivenTwiceIsRefusedNamingBothLines) {
  const std::string twice = errorOf([] {
    ConfigNode::loadString("seiko:\n  contact: {mu: 0.3}\n  object_mass: 2\n  contact: {mu: 0.5}\n",
                           "twice.yaml");
  });
  EXPECT_EQ(twice, "twice.yaml:4:3: seiko.contact: key given twice (first at line 2)");
  const std::string in_list = errorOf(
      [] { ConfigNode::loadString("commands:\n  - {t: 1, mode: teleop, t: 2}\n", "list.yaml"); });
  EXPECT_NE(in_list.find("list.yaml:2:"), std::string::npos) << in_list;
  EXPECT_NE(in_list.find("commands.t: key given twice"), std::string::npos) << in_list;
}

}  // namespace
}  // namespace bimanual::firmware

// Command-line values: the whole token is the value, and a refusal names the flag and the token.
#include "bimanual/firmware/cli/values.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "error_of.hpp"

namespace bimanual::cli {
namespace {

// what() of the std::invalid_argument f() throws ("" and a failure when none).
template <class F>
std::string refusal(F&& f) {
  return test::errorOf<std::invalid_argument>(std::forward<F>(f));
}

TEST(CliValues, NumbersAreWholeTokens) {
  EXPECT_EQ(number("--x", "1.5"), 1.5);
  EXPECT_EQ(number("--x", "-2e-3"), -2e-3);
  EXPECT_EQ(refusal([] { number("--x", "1.5s"); }), "--x: '1.5s' is not a number");
  EXPECT_EQ(refusal([] { number("--x", ""); }), "--x: '' is not a number");
  EXPECT_EQ(refusal([] { number("--x", " 1"); }), "--x: ' 1' is not a number");
  EXPECT_EQ(refusal([] { number("--x", "nan"); }), "--x: 'nan' is not finite");
  EXPECT_EQ(refusal([] { number("--x", "1e999"); }), "--x: '1e999' is not finite");
}

TEST(CliValues, RangesAreInclusiveAndNamed) {
  EXPECT_EQ(numberIn("--d", "0", 0.0, 10.0), 0.0);
  EXPECT_EQ(refusal([] { numberIn("--d", "-1", 0.0, 10.0); }), "--d: '-1' must be in [0, 10]");
  EXPECT_EQ(integer("--n", "12", 1, 12), 12);
  EXPECT_EQ(refusal([] { integer("--n", "12.5", 1, 20); }), "--n: '12.5' is not a whole number");
  EXPECT_EQ(refusal([] { integer("--n", "0", 1, 20); }),
            "--n: '0' must be a whole number in [1, 20]");
  EXPECT_EQ(refusal([] { integer("--n", "99999999999999999999", 1, 20); }),
            "--n: '99999999999999999999' must be a whole number in [1, 20]");
}

TEST(CliValues, DurationsArePositiveAndBounded) {
  EXPECT_EQ(duration("--duration", "2.5", 86400.0), 2.5);
  EXPECT_EQ(duration("--duration", "86400", 86400.0), 86400.0);
  EXPECT_EQ(refusal([] { duration("--duration", "-1", 86400.0); }),
            "--duration: '-1' must be > 0 s");
  EXPECT_EQ(refusal([] { duration("--duration", "0", 86400.0); }), "--duration: '0' must be > 0 s");
  EXPECT_EQ(refusal([] { duration("--duration", "1e6", 86400.0); }),
            "--duration: '1e6' must be <= 86400 s");
  EXPECT_EQ(refusal([] { duration("--duration", "abc", 86400.0); }),
            "--duration: 'abc' is not a number");
}

TEST(CliValues, IdentifiersMayBeHexadecimal) {
  EXPECT_EQ(integerOrHex("--id", "0x111", 0, 0x7FF), 0x111);
  EXPECT_EQ(integerOrHex("--id", "0X7ff", 0, 0x7FF), 0x7FF);
  EXPECT_EQ(integerOrHex("--id", "273", 0, 0x7FF), 273);
  EXPECT_EQ(refusal([] { integerOrHex("--id", "0x800", 0, 0x7FF); }),
            "--id: '0x800' must be a whole number in [0, 2047]");
  EXPECT_EQ(refusal([] { integerOrHex("--id", "0x", 0, 0x7FF); }),
            "--id: '0x' is not a whole number");
  EXPECT_EQ(refusal([] { integerOrHex("--id", "0x-1", 0, 0x7FF); }),
            "--id: '0x-1' is not a whole number");
  EXPECT_EQ(refusal([] { integerOrHex("--id", "0x1g", 0, 0x7FF); }),
            "--id: '0x1g' is not a whole number");
}

TEST(CliValues, AnyNumberLetsNonFiniteValuesThrough) {
  EXPECT_TRUE(std::isnan(anyNumber("qw", "nan")));
  EXPECT_TRUE(std::isinf(anyNumber("qw", "-inf")));
  EXPECT_EQ(refusal([] { anyNumber("qw", "one"); }), "qw: 'one' is not a number");
}

TEST(CliValues, ListsSplitOnSpacesAndCommas) {
  EXPECT_EQ(numberList("--q", "0 0.1,-0.2"), (std::vector<double>{0.0, 0.1, -0.2}));
  EXPECT_TRUE(numberList("--q", "").empty());
  EXPECT_EQ(refusal([] { numberList("--q", "0,x"); }), "--q: 'x' is not a number");
}

TEST(CliValues, ListRangesNameTheTokenOutside) {
  EXPECT_EQ(numberListIn("--g", "0,0,-9.81", -100.0, 100.0), (std::vector<double>{0, 0, -9.81}));
  EXPECT_EQ(refusal([] { numberListIn("--g", "0 1e3 0", -100.0, 100.0); }),
            "--g: '1e3' must be in [-100, 100]");
}

}  // namespace
}  // namespace bimanual::cli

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

}  // namespace
}  // namespace bimanual::cli

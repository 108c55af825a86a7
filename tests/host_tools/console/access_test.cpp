// The console's door: the token in a request target, the comparison, new tokens.
#include "bimanual/host_tools/console/access.hpp"

#include <gtest/gtest.h>

#include <set>

namespace bimanual::console {
namespace {

TEST(ConsoleAccess, TheTokenIsReadFromTheQuery) {
  EXPECT_EQ(tokenOf("/ws?token=abc123"), "abc123");
  EXPECT_EQ(tokenOf("/ws?x=1&token=abc&y=2"), "abc");
  EXPECT_EQ(tokenOf("/ws?token="), "");
  EXPECT_FALSE(tokenOf("/ws"));
  EXPECT_FALSE(tokenOf("/ws?tokens=abc"));
  EXPECT_FALSE(tokenOf("/ws?xtoken=abc"));
}

TEST(ConsoleAccess, OnlyTheSameCredentialMatches) {
  EXPECT_TRUE(sameCredential("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(sameCredential("0123456789abcdee", "0123456789abcdef"));
  EXPECT_FALSE(sameCredential("0123456789abcde", "0123456789abcdef"));
  EXPECT_FALSE(sameCredential("0123456789abcdef0", "0123456789abcdef"));
  EXPECT_FALSE(sameCredential("", "0123456789abcdef"));
}

TEST(ConsoleAccess, NewTokensAre32HexDigitsAndDiffer) {
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) {
    const std::string t = newToken();
    ASSERT_EQ(t.size(), 32u);
    EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos) << t;
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 100u);
}

}  // namespace
}  // namespace bimanual::console

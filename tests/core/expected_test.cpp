// The one result type: a value or its Error, and Expected<void> for a check.
#include "core/expected.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace rimu {
namespace {

Expected<int> half(int n) {
  if (n % 2 != 0) return Error{ErrorKind::invalid, "/n", "must be even"};
  return n / 2;
}

Expected<void> check_even(int n) {
  if (n % 2 != 0) return Error::at(nullptr, "/n", "must be even");
  return {};
}

TEST(Expected, HoldsTheValueOrTheError) {
  const Expected<int> ok = half(8);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 4);
  const Expected<int> bad = half(7);
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().kind, ErrorKind::invalid);
  EXPECT_EQ(bad.error().text(), "/n: must be even");
}

TEST(Expected, TakesAMoveOnlyValue) {
  Expected<std::unique_ptr<int>> p = std::make_unique<int>(3);
  ASSERT_TRUE(p);
  std::unique_ptr<int> taken = std::move(*p);
  EXPECT_EQ(*taken, 3);
}

TEST(ExpectedVoid, NothingOrTheError) {
  const Expected<void> ok = check_even(2);
  EXPECT_TRUE(ok);
  EXPECT_TRUE(ok.has_value());
  EXPECT_TRUE(Expected<void>{});
  const Expected<void> bad = check_even(3);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/n");
  EXPECT_EQ(bad.error().message, "must be even");
  EXPECT_EQ(bad.error().text(), "/n: must be even");
  Expected<void> reassigned = bad;  // checks are chained by assignment (transport_options)
  EXPECT_FALSE(reassigned);
  reassigned = ok;
  EXPECT_TRUE(reassigned);
}

TEST(Error, AtNamesTheMemberAndWithinItsParent) {
  struct Options {
    int baud = 0;
  } o;
  const Error e = Error::at(&o.baud, "/baud", "12345 is not a rate");
  EXPECT_EQ(e.kind, ErrorKind::invalid);
  EXPECT_EQ(e.member, &o.baud);
  const Error up = e.within("serial").within("link");
  EXPECT_EQ(up.pointer, "/link/serial/baud");
  EXPECT_EQ(up.text(), "/link/serial/baud: 12345 is not a rate");
  EXPECT_EQ(up.member, &o.baud);  // still the same member: a loader finds its key by it
  EXPECT_EQ((Error{ErrorKind::unreadable, "", "cannot read x"}).text(), "cannot read x");
}

}  // namespace
}  // namespace rimu

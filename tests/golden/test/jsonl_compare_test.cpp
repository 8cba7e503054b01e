// The golden comparator itself: what it lets through (host_time, round-off far below 1e-9,
// integral doubles printed without a fraction) and what it catches, with file, line and path.
#include "tests/golden/compare/jsonl_compare.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace rimu::golden {
namespace {

const std::string expected_text =
    R"({"type":"imu","v":1,"seq":7,"t":429081.3764,"acc":[0.0279695878,0.018956735,9.78313749],"rm":true,"host_time":1797152400.123})"
    "\n"
    R"({"type":"status","state":"rotating","counters":{"frames":3081,"resyncs":0},"magnets":[0.0,1.5760053205509486]})"
    "\n";

Comparison compare_to(const std::string& actual) { return compare_jsonl(expected_text, actual); }

/// `expected_text` with the first occurrence of `from` replaced by `to`.
std::string with(const std::string& from, const std::string& to) {
  std::string s = expected_text;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(JsonlCompare, TheSameTextIsTheSame) {
  const Comparison c = compare_to(expected_text);
  EXPECT_TRUE(c.same()) << describe(c, "f");
  EXPECT_EQ(c.lines, 2u);
}

/// `x` · (1 + r), printed with every digit.
std::string scaled(double x, double r) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x * (1 + r));
  return buf;
}

TEST(JsonlCompare, PassesOnRelativeNoiseOf1e12) {
  std::string noisy = with("429081.3764", scaled(429081.3764, 1e-12));
  noisy.replace(noisy.find("9.78313749"), 10, scaled(9.78313749, -1e-12));
  noisy.replace(noisy.find("1.5760053205509486"), 18, scaled(1.5760053205509486, 1e-12));
  ASSERT_NE(noisy, expected_text);
  const Comparison c = compare_to(noisy);
  EXPECT_TRUE(c.same()) << describe(c, "f");
}

TEST(JsonlCompare, FailsOnANumberChangedBeyond1e9Relative) {
  // 9.78313749 · (1 + 2e-9) = 9.7831375095662...
  const Comparison c = compare_to(with("9.78313749", "9.7831375096"));
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].line, 1u);
  EXPECT_EQ(c.differences[0].path, "/acc/2");
  EXPECT_EQ(describe(c.differences[0], "x.replay.jsonl").rfind("x.replay.jsonl:1: /acc/2: expected 9.78313749, got 9.7831375096", 0), 0u)
      << describe(c.differences[0], "x.replay.jsonl");
}

TEST(JsonlCompare, JustInsideTheToleranceIsTheSame) {
  const Comparison c = compare_to(with("429081.3764", "429081.3765"));  // 2.3e-10 relative
  EXPECT_TRUE(c.same()) << describe(c, "f");
  const Comparison d = compare_to(with("429081.3764", "429081.3772"));  // 1.9e-9 relative
  EXPECT_EQ(d.total, 1u) << describe(d, "f");
}

TEST(JsonlCompare, AbsoluteFloorNearZero) {
  EXPECT_TRUE(compare_to(with("[0.0,1.576", "[1e-16,1.576")).same());
  EXPECT_TRUE(compare_to(with("[0.0,1.576", "[-9e-16,1.576")).same());
  const Comparison c = compare_to(with("[0.0,1.576", "[1e-13,1.576"));
  ASSERT_EQ(c.total, 1u);
  EXPECT_EQ(c.differences[0].line, 2u);
  EXPECT_EQ(c.differences[0].path, "/magnets/0");
  EXPECT_NE(c.differences[0].what.find("(difference 1e-13, relative 1, allowed 1e-15)"), std::string::npos)
      << c.differences[0].what;
}

TEST(JsonlCompare, FailsOnAMissingMember) {
  const Comparison c = compare_to(with(R"("rm":true,)", ""));
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].line, 1u);
  EXPECT_EQ(c.differences[0].path, "/rm");
  EXPECT_NE(c.differences[0].what.find("missing member"), std::string::npos);
}

TEST(JsonlCompare, FailsOnAMissingNestedMember) {
  const Comparison c = compare_to(with(R"(,"resyncs":0)", ""));
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].line, 2u);
  EXPECT_EQ(c.differences[0].path, "/counters/resyncs");
}

TEST(JsonlCompare, FailsOnAnExtraMember) {
  const Comparison c = compare_to(with(R"("rm":true)", R"("rm":true,"cp":2)"));
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].path, "/cp");
  EXPECT_NE(c.differences[0].what.find("extra member 2"), std::string::npos) << c.differences[0].what;
}

TEST(JsonlCompare, FailsOnAnExtraLine) {
  const Comparison c = compare_to(expected_text + R"({"type":"event","event":"rm_active"})" + "\n");
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].line, 3u);
  EXPECT_NE(c.differences[0].what.find("expected 2 lines, got 3"), std::string::npos) << c.differences[0].what;
  EXPECT_NE(c.differences[0].what.find("rm_active"), std::string::npos) << "shows the extra line";
}

TEST(JsonlCompare, FailsOnAMissingLine) {
  const std::string first_only = expected_text.substr(0, expected_text.find('\n') + 1);
  const Comparison c = compare_to(first_only);
  ASSERT_EQ(c.total, 1u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].line, 2u);
  EXPECT_NE(c.differences[0].what.find("expected 2 lines, got 1"), std::string::npos) << c.differences[0].what;
}

TEST(JsonlCompare, PassesOnHostTimeDifferences) {
  EXPECT_TRUE(compare_to(with("1797152400.123", "1797152999.5")).same()) << "another value";
  EXPECT_TRUE(compare_to(with(R"(,"host_time":1797152400.123)", "")).same()) << "absent";
  EXPECT_TRUE(compare_to(with(R"("frames":3081)", R"("frames":3081,"host_time":"x")")).same()) << "nested, extra";
}

TEST(JsonlCompare, FailsOnATypeChange) {
  const Comparison c = compare_to(with(R"("seq":7)", R"("seq":"7")"));
  ASSERT_EQ(c.total, 1u);
  EXPECT_EQ(c.differences[0].path, "/seq");
  EXPECT_NE(c.differences[0].what.find("expected number 7, got string \"7\""), std::string::npos)
      << c.differences[0].what;
  EXPECT_EQ(compare_to(with(R"("rm":true)", R"("rm":1)")).total, 1u);
  EXPECT_EQ(compare_to(with(R"("counters":{"frames":3081,"resyncs":0})", R"("counters":[3081,0])")).total, 1u);
  EXPECT_EQ(compare_to(with(R"("state":"rotating")", R"("state":null)")).total, 1u);
}

TEST(JsonlCompare, AnIntegralDoublePrintedWithoutAFractionIsANumberLikeAnother) {
  // rimud prints doubles with %.9g: 0.0 comes out as "0", which JSON readers call an integer.
  EXPECT_TRUE(compare_to(with("[0.0,1.576", "[0,1.576")).same());
}

TEST(JsonlCompare, IntegersOnBothSidesAgreeExactly) {
  // 3081 → 3082 is 3e-4 relative anyway; a large counter off by one would be inside 1e-9.
  const std::string big = R"({"offset":18446744073709551615,"n":-4000000000000})";
  EXPECT_TRUE(compare_jsonl(big, big).same());
  EXPECT_EQ(compare_jsonl(big, R"({"offset":18446744073709551614,"n":-4000000000000})").total, 1u);
  EXPECT_EQ(compare_jsonl(big, R"({"offset":18446744073709551615,"n":-4000000000001})").total, 1u);
  EXPECT_EQ(compare_jsonl(R"({"n":5})", R"({"n":-5})").total, 1u);
}

TEST(JsonlCompare, FailsOnAnArrayOfAnotherLength) {
  const Comparison c = compare_to(with("[0.0279695878,0.018956735,9.78313749]", "[0.0279695878,0.018956735]"));
  ASSERT_EQ(c.total, 1u);
  EXPECT_EQ(c.differences[0].path, "/acc");
  EXPECT_NE(c.differences[0].what.find("array of 3 elements, got 2"), std::string::npos) << c.differences[0].what;
}

TEST(JsonlCompare, FailsOnALineThatIsNotJson) {
  const Comparison c = compare_to(with(R"({"type":"status")", R"({"type":"status)"));
  ASSERT_EQ(c.total, 1u);
  EXPECT_EQ(c.differences[0].line, 2u);
  EXPECT_NE(c.differences[0].what.find("actual line is not JSON"), std::string::npos);
  EXPECT_EQ(compare_jsonl("{}\n\n{}\n", "{}\n\n{}\n").total, 2u) << "an empty line inside is not JSON, on either side";
}

TEST(JsonlCompare, ATrailingNewlineIsNotALine) {
  EXPECT_TRUE(compare_jsonl("{\"a\":1}\n{\"b\":2}\n", "{\"a\":1}\n{\"b\":2}").same());
  EXPECT_TRUE(compare_jsonl("", "").same());
  EXPECT_EQ(compare_jsonl("", "{}\n").total, 1u);
}

TEST(JsonlCompare, KeyOrderIsNotCompared) {
  EXPECT_TRUE(compare_jsonl(R"({"a":1,"b":[true,"x"]})", R"({"b":[true,"x"],"a":1})").same());
}

TEST(JsonlCompare, ListsAtMostMaxDifferencesButCountsAll) {
  std::string e, a;
  for (int i = 0; i < 30; ++i) {
    e += "{\"x\":" + std::to_string(i) + "}\n";
    a += "{\"x\":" + std::to_string(i + 100) + "}\n";
  }
  CompareOptions o;
  o.max_differences = 5;
  const Comparison c = compare_jsonl(e, a, o);
  EXPECT_EQ(c.total, 30u);
  ASSERT_EQ(c.differences.size(), 5u);
  EXPECT_EQ(c.differences[4].line, 5u);
  const std::string text = describe(c, "g.decode.jsonl");
  EXPECT_NE(text.find("g.decode.jsonl:1: /x: expected 0, got 100"), std::string::npos) << text;
  EXPECT_NE(text.find("g.decode.jsonl: 30 differences in all (5 shown)"), std::string::npos) << text;
  o.max_differences = 0;
  EXPECT_EQ(compare_jsonl(e, a, o).differences.size(), 30u);
}

TEST(JsonlCompare, PathsAreJsonPointers) {
  const Comparison c = compare_jsonl(R"({"fields":{"0x1234":"ab","a/b~c":[1,{"d":2}]}})",
                                     R"({"fields":{"0x1234":"ac","a/b~c":[1,{"d":3}]}})");
  ASSERT_EQ(c.total, 2u) << describe(c, "f");
  EXPECT_EQ(c.differences[0].path, "/fields/0x1234");
  EXPECT_EQ(c.differences[1].path, "/fields/a~1b~0c/1/d");
  EXPECT_EQ(describe(Difference{4, "", "x"}, "f"), "f:4: (line): x");
}

}  // namespace
}  // namespace rimu::golden

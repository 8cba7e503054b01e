// config/json_reader: comments, type-checked keys with JSON-pointer errors, unknown keys, --set.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <functional>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"

namespace rimu::config {
namespace {

using nlohmann::json;

/// The ConfigError a statement throws (fails the test when it does not throw one).
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "");
}

enum class Mode { paper, increment, continuous };

TEST(ParseJsonWithComments, LineCommentsOutsideStringsAreIgnored) {
  const json j = parse_json_with_comments(R"({
    // a comment line
    "a": 1,  // trailing comment
    "url": "http://example.org//not-a-comment",
    /* block */ "b": [1, 2]
  })",
                                          "test.json");
  EXPECT_EQ(j["a"], 1);
  EXPECT_EQ(j["url"], "http://example.org//not-a-comment");
  EXPECT_EQ(j["b"].size(), 2u);
}

TEST(ParseJsonWithComments, SyntaxErrorsGiveSourceLineAndColumn) {
  const ConfigError e = error_of([] { parse_json_with_comments("{\n  \"a\": 1,\n  \"b\": x\n}", "my.json"); });
  EXPECT_EQ(e.pointer, "");
  EXPECT_EQ(e.kind, ErrorKind::syntax);
  EXPECT_EQ(std::string(e.what()).rfind("my.json:3:", 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find("syntax error"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
  const ConfigError empty = error_of([] { parse_json_with_comments("", "e.json"); });
  EXPECT_EQ(std::string(empty.what()).rfind("e.json:1:", 0), 0u) << empty.what();
}

TEST(ConfigError, MessageIsPointerColonText) {
  const ConfigError e("/reed/gpio/line", "expected unsigned integer, got \"7\"");
  EXPECT_STREQ(e.what(), "/reed/gpio/line: expected unsigned integer, got \"7\"");
  EXPECT_EQ(e.pointer, "/reed/gpio/line");
  EXPECT_EQ(e.message, "expected unsigned integer, got \"7\"");
  EXPECT_EQ(e.kind, ErrorKind::invalid);
  EXPECT_EQ(e.text(), e.what());  // the project's Error, as thrown
}

// What a program chooses its exit status by: the kind, never the text.
TEST(ConfigError, AFileThatCannotBeReadIsUnreadable) {
  const ConfigError e = error_of([] { (void)load_daemon_config_file("/nonexistent/rimud.json"); });
  EXPECT_EQ(e.kind, ErrorKind::unreadable);
  EXPECT_EQ(e.pointer, "");
  EXPECT_STREQ(e.what(), "cannot read /nonexistent/rimud.json");
}

TEST(ObjectReader, ReadsEveryTypeAndKeepsDefaultsForAbsentKeys) {
  const json j = json::parse(R"({"flag": true, "name": "x", "n": -3, "u": 7, "f": 2.5, "i": 4.0,
                                 "mode": "paper", "v": [1, 2.5], "a3": [1, 2, 3], "s": 9, "list": ["p", "q"]})");
  ObjectReader r(j, "");
  bool flag = false, absent_flag = true;
  std::string name, absent_name = "keep";
  int n = 0, i = 0;
  unsigned u = 0;
  double f = 0, absent_f = 1.25;
  Mode mode = Mode::increment;
  std::vector<double> v;
  std::array<double, 3> a3{}, s{};
  std::vector<std::string> list;
  r.read("flag", flag);
  r.read("no_flag", absent_flag);
  r.read("name", name);
  r.read("no_name", absent_name);
  r.read_integer("n", n, -10, 10);
  r.read_integer("i", i);  // 4.0 is an integer
  r.read_unsigned("u", u, 10u);
  r.read_number("f", f, NumberRange::closed(0, 3));
  r.read_number("no_f", absent_f);
  r.read_enum("mode", mode, {{"paper", Mode::paper}, {"increment", Mode::increment}, {"continuous", Mode::continuous}});
  r.read_numbers("v", v, 1, 4);
  r.read_numbers("a3", a3);
  r.read_numbers("s", s, NumberRange::any(), true);  // one number for all three
  r.read_strings("list", list);
  r.finish();
  EXPECT_TRUE(flag);
  EXPECT_TRUE(absent_flag);
  EXPECT_EQ(name, "x");
  EXPECT_EQ(absent_name, "keep");
  EXPECT_EQ(n, -3);
  EXPECT_EQ(i, 4);
  EXPECT_EQ(u, 7u);
  EXPECT_EQ(f, 2.5);
  EXPECT_EQ(absent_f, 1.25);
  EXPECT_EQ(mode, Mode::paper);
  EXPECT_EQ(v, (std::vector<double>{1, 2.5}));
  EXPECT_EQ(a3, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(s, (std::array<double, 3>{9, 9, 9}));
  EXPECT_EQ(list, (std::vector<std::string>{"p", "q"}));
}

TEST(ObjectReader, WrongTypesNameThePointerAndTheValue) {
  const json j = json::parse(R"({"reed": {"gpio": {"line": "7", "on": 1, "x": "a", "n": 1.5, "m": "fast",
                                 "neg": -1, "arr": 3, "el": [1, "b"], "obj": [1]}}})");
  auto in_gpio = [&](const std::function<void(ObjectReader&)>& fn) {
    return error_of([&] {
      ObjectReader t(j, "");
      t.read_object("reed", [&](ObjectReader& r) { r.read_object("gpio", fn); });
    });
  };
  unsigned line = 0;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_unsigned("line", line); }).what(),
               R"(/reed/gpio/line: expected unsigned integer, got "7")");
  bool on = false;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read("on", on); }).what(), "/reed/gpio/on: expected boolean, got 1");
  double x = 0;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_number("x", x); }).what(),
               R"(/reed/gpio/x: expected number, got "a")");
  int n = 0;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_integer("n", n); }).what(),
               "/reed/gpio/n: expected integer, got 1.5");
  Mode m = Mode::paper;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) {
                 g.read_enum("m", m, {{"paper", Mode::paper}, {"increment", Mode::increment}});
               }).what(),
               R"(/reed/gpio/m: expected one of "paper", "increment", got "fast")");
  unsigned neg = 0;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_unsigned("neg", neg); }).what(),
               "/reed/gpio/neg: expected unsigned integer, got -1");
  std::vector<double> arr;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_numbers("arr", arr, 0, 9); }).what(),
               "/reed/gpio/arr: expected array of numbers, got 3");
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_numbers("el", arr, 0, 9); }).what(),
               R"(/reed/gpio/el/1: expected number, got "b")");
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_object("obj", [](ObjectReader&) {}); }).what(),
               "/reed/gpio/obj: expected object, got [1]");
  std::vector<std::string> strings;
  EXPECT_STREQ(in_gpio([&](ObjectReader& g) { g.read_strings("el", strings); }).what(),
               "/reed/gpio/el/0: expected string, got 1");
  EXPECT_EQ(error_of([] { ObjectReader r(json(3), ""); }).message, "top level: expected object, got 3");
}

TEST(ObjectReader, RangesAndLengths) {
  const json j = json::parse(R"({"rate": 3000, "p": 0, "k": 17, "big": 70000, "v": [1, 2], "w": [1, 2, 3, 4]})");
  ObjectReader r(j, "/platform");
  double rate = 0, p = 1;
  EXPECT_STREQ(error_of([&] { r.read_number("rate", rate, NumberRange::closed(-2000, 2000)); }).what(),
               "/platform/rate: 3000 is out of range [-2000, 2000]");
  EXPECT_STREQ(error_of([&] { r.read_number("p", p, NumberRange::positive()); }).what(),
               "/platform/p: 0 is out of range (0, inf)");
  EXPECT_EQ(p, 1.0);  // untouched on error
  int k = 0;
  EXPECT_STREQ(error_of([&] { r.read_integer("k", k, 1, 16); }).what(), "/platform/k: 17 is out of range [1, 16]");
  std::uint16_t big = 0;
  EXPECT_STREQ(error_of([&] { r.read_unsigned("big", big); }).what(), "/platform/big: 70000 is out of range [0, 65535]");
  std::array<double, 3> a{};
  EXPECT_STREQ(error_of([&] { r.read_numbers("v", a); }).what(), "/platform/v: expected 3 numbers, got 2");
  std::vector<double> vv;
  EXPECT_STREQ(error_of([&] { r.read_numbers("w", vv, 1, 3); }).what(), "/platform/w: expected 1 to 3 numbers, got 4");
  EXPECT_STREQ(error_of([&] { r.read_numbers("v", vv, 0, 3, NumberRange::closed(0, 1.5)); }).what(),
               "/platform/v/1: 2 is out of range [0, 1.5]");
  EXPECT_TRUE(NumberRange::closed(0, 1).contains(1.0));
  EXPECT_FALSE(NumberRange::positive().contains(0.0));
  EXPECT_FALSE(NumberRange::any().contains(std::nan("")));
  EXPECT_EQ((NumberRange{0, 90, false, true}).to_string(), "[0, 90)");
}

TEST(ObjectReader, UnknownKeysAreReportedWithTheKnownOnes) {
  const json j = json::parse(R"({"rm": {"mode": "paper", "moed": 1, "points": 4}})");
  const ConfigError e = error_of([&] {
    ObjectReader top(j, "");
    top.read_object("rm", [](ObjectReader& r) {
      std::string mode;
      int points = 0;
      r.read("mode", mode);
      r.read_integer("points", points);
      r.has("bias");
    });
  });
  EXPECT_STREQ(e.what(), "/rm/moed: unknown key (known: mode, points, bias)");
  EXPECT_EQ(e.pointer, "/rm/moed");
  // At the top level too, after the nested objects were read.
  const json k = json::parse(R"({"rm": {}, "extra": 1})");
  ObjectReader top(k, "");
  top.read_object("rm", [](ObjectReader&) {});
  EXPECT_STREQ(error_of([&] { top.finish(); }).what(), "/extra: unknown key (known: rm)");
  // An absent nested object reads as empty: its defaults stay.
  const json none = json::object();
  ObjectReader t(none, "");
  int x = 5;
  t.read_object("rm", [&](ObjectReader& r) { r.read_integer("points", x); });
  t.finish();
  EXPECT_EQ(x, 5);
}

TEST(ObjectReader, ListsOfObjects) {
  struct Item {
    double at = 0;
    double rate = 1;
  };
  const json j = json::parse(R"({"changes": [{"at": 1}, {"at": 2, "rate": 3}], "bad": [{"at": 1, "oops": 0}]})");
  ObjectReader r(j, "/platform");
  std::vector<Item> items{{9, 9}};
  auto read_item = [](ObjectReader& o, Item& it) {
    o.read_number("at", it.at);
    o.read_number("rate", it.rate);
  };
  r.read_list("changes", items, read_item);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].at, 1);
  EXPECT_EQ(items[0].rate, 1);  // the element's default
  EXPECT_EQ(items[1].rate, 3);
  EXPECT_STREQ(error_of([&] { r.read_list("bad", items, read_item); }).what(),
               "/platform/bad/0/oops: unknown key (known: at, rate)");
  std::vector<Item> absent{{7, 7}};
  r.read_list("none", absent, read_item);
  EXPECT_EQ(absent.size(), 1u);
}

TEST(JsonPointer, KeysAreEscaped) {
  EXPECT_EQ(pointer_append("", "a"), "/a");
  EXPECT_EQ(pointer_append("/x", "a/b~c"), "/x/a~1b~0c");
  const json j = json::parse(R"({"a/b": "s"})");
  ObjectReader r(j, "");
  int v = 0;
  EXPECT_EQ(error_of([&] { r.read_integer("a/b", v); }).pointer, "/a~1b");
}

TEST(Describe, ShortensLongValues) {
  EXPECT_EQ(describe(json("7")), "\"7\"");
  EXPECT_EQ(describe(json(1.5)), "1.5");
  const std::string s = describe(json(std::string(100, 'x')));
  EXPECT_EQ(s.size(), 40u);
  EXPECT_EQ(s.substr(37), "...");
}

TEST(ApplySet, DottedPathsAndValueParsing) {
  json doc = json::parse(R"({"platform": {"rate_dps": 150}, "reed": {"angle_error_deg": [0, 0, 0, 0]}})");
  ASSERT_TRUE(apply_set(doc, "platform.rate_dps=100"));
  ASSERT_TRUE(apply_set(doc, "sensor.rate_hz=40"));  // creates the missing object
  ASSERT_TRUE(apply_set(doc, "output.precision=float64"));  // not JSON: a string
  ASSERT_TRUE(apply_set(doc, "output.bridge_edges=false"));
  ASSERT_TRUE(apply_set(doc, "output.items=[\"Acceleration\",\"RateOfTurn\"]"));
  ASSERT_TRUE(apply_set(doc, "reed.angle_error_deg.2=0.5"));
  ASSERT_TRUE(apply_set(doc, "name=\"quoted\""));
  ASSERT_TRUE(apply_set(doc, "empty="));
  ASSERT_TRUE(apply_set(doc, "expr=a=b"));  // only the first '=' splits
  EXPECT_EQ(doc["platform"]["rate_dps"], 100);
  EXPECT_EQ(doc["sensor"]["rate_hz"], 40);
  EXPECT_EQ(doc["output"]["precision"], "float64");
  EXPECT_EQ(doc["output"]["bridge_edges"], false);
  EXPECT_EQ(doc["output"]["items"].size(), 2u);
  EXPECT_EQ(doc["reed"]["angle_error_deg"][2], 0.5);
  EXPECT_EQ(doc["name"], "quoted");
  EXPECT_EQ(doc["empty"], "");
  EXPECT_EQ(doc["expr"], "a=b");
  json null_doc;
  ASSERT_TRUE(apply_set(null_doc, "a.b=1"));
  EXPECT_EQ(null_doc["a"]["b"], 1);
}

TEST(ApplySet, BadOverrides) {
  json doc = json::parse(R"({"platform": {"rate_dps": 150}, "list": [1]})");
  const json before = doc;
  // Not KEY=VALUE: a command-line mistake (kind syntax, no pointer).
  for (const char* bad : {"platform.rate_dps", "=5", "platform..rate=5"}) {
    const Expected<void> set = apply_set(doc, bad);
    ASSERT_FALSE(set) << bad;
    EXPECT_EQ(set.error().kind, ErrorKind::syntax) << bad;
    EXPECT_EQ(set.error().pointer, "") << bad;
  }
  EXPECT_EQ(apply_set(doc, "platform.rate_dps").error().message, "--set expects KEY=VALUE, got \"platform.rate_dps\"");
  EXPECT_EQ(apply_set(doc, "platform..rate=5").error().message, "--set: empty segment in key \"platform..rate\"");
  // A path the document does not hold so: kind invalid, the pointer where it stops.
  const Expected<void> inside = apply_set(doc, "platform.rate_dps.x=1");
  ASSERT_FALSE(inside);
  EXPECT_EQ(inside.error().kind, ErrorKind::invalid);
  EXPECT_EQ(inside.error().pointer, "/platform/rate_dps");
  EXPECT_EQ(inside.error().text(), "/platform/rate_dps: cannot set \"x\" inside a number (150)");
  EXPECT_EQ(apply_set(doc, "list.3=1").error().text(), "/list: no element \"3\" in this array of 1");
  EXPECT_EQ(doc, before);
}

TEST(ReadTextFile, MissingFileIsNullopt) {
  EXPECT_FALSE(read_text_file("/nonexistent/rimu/config.json").has_value());
  const std::string path = ::testing::TempDir() + "json_reader_test.json";
  {
    std::ofstream f(path);
    f << "{\"a\": 1}";
  }
  EXPECT_EQ(read_text_file(path).value(), "{\"a\": 1}");
}

}  // namespace
}  // namespace rimu::config

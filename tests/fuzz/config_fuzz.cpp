// libFuzzer target for the config loaders: JSON text (// comments allowed) into
// parse_json_with_comments, then into rimud's loader (load_daemon_config) and rimu-sim's
// (load_sim_options); the same document goes to both, so rimu-sim examples and rimud
// configs are equally good seeds.
//
// Invariants checked (a violation aborts, which libFuzzer reports as a crash):
//  - every rejection is a ConfigError (any other exception escapes and is reported);
//  - a ConfigError has a message and a pointer that is "" or a JSON pointer ("/…") that
//    nlohmann accepts; a syntax error has the pointer "" and a "fuzz.json:L:C: " prefix;
//  - an accepted rimud config prints (daemon_config_to_json, what --check-config shows) as
//    a document the loader accepts again, giving the same effective config (numbers
//    within 1e-9 relative: unit conversions such as ms → s may move the last bit), and a
//    config needs no restart to become itself (restart_required_changes is empty);
//  - the same for rimu-sim: load_sim_options(sim_options_to_json(o)) gives o back.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "config/sim_config.hpp"

namespace {

using nlohmann::json;
using rimu::config::ConfigError;

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "config_fuzz invariant violated: %s %s\n", what, detail.c_str());
  std::abort();
}

void check(bool ok, const char* what, const std::string& detail = {}) {
  if (!ok) fail(what, detail);
}

void check_error(const ConfigError& e) {
  check(!e.message.empty(), "ConfigError without a message", e.what());
  if (e.pointer.empty()) return;
  check(e.pointer.front() == '/', "ConfigError pointer does not start with /", e.pointer);
  try {
    (void)json::json_pointer(e.pointer);
  } catch (const json::exception&) {
    fail("ConfigError pointer is not a valid JSON pointer", e.pointer);
  }
}

/// Same structure, same strings and booleans, numbers within 1e-9 relative.
bool approx_equal(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (x == y) return true;
    return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  }
  if (a.type() != b.type()) return false;
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      const auto jt = b.find(it.key());
      if (jt == b.end() || !approx_equal(*it, *jt)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!approx_equal(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

void fuzz_daemon(const json& doc) {
  rimu::config::DaemonConfig c;
  try {
    c = rimu::config::load_daemon_config(doc);
  } catch (const ConfigError& e) {
    check_error(e);
    return;
  }
  const json effective = rimu::config::daemon_config_to_json(c);
  rimu::config::DaemonConfig again;
  try {
    again = rimu::config::load_daemon_config(effective);
  } catch (const ConfigError& e) {
    fail("the effective rimud config is rejected", e.what());
  }
  check(approx_equal(rimu::config::daemon_config_to_json(again), effective),
        "the effective rimud config does not load back to itself", effective.dump());
  check(rimu::config::restart_required_changes(c, c).empty(), "a config needs a restart to become itself");
}

void fuzz_sim(const json& doc) {
  rimu::sim::SimOptions o;
  try {
    o = rimu::config::load_sim_options(doc);
  } catch (const ConfigError& e) {
    check_error(e);
    return;
  }
  const json effective = rimu::config::sim_options_to_json(o);
  rimu::sim::SimOptions again;
  try {
    again = rimu::config::load_sim_options(effective);
  } catch (const ConfigError& e) {
    fail("the effective rimu-sim config is rejected", e.what());
  }
  check(approx_equal(rimu::config::sim_options_to_json(again), effective),
        "the effective rimu-sim config does not load back to itself", effective.dump());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  json doc;
  try {
    doc = rimu::config::parse_json_with_comments(text, "fuzz.json");
  } catch (const ConfigError& e) {
    check(e.pointer.empty(), "syntax error with a pointer", e.pointer);
    check(e.message.rfind("fuzz.json:", 0) == 0, "syntax error without source:line:column", e.message);
    return 0;
  }
  fuzz_daemon(doc);
  fuzz_sim(doc);
  return 0;
}

// golden_diff: the golden comparison as a command, for scripts/regress.sh's review of a
// rebuild and for looking at one file by hand.
//   golden_diff [--all] [--label NAME] EXPECTED ACTUAL
// Prints every difference (the first 50 without --all) as "NAME:LINE: /json/pointer: what";
// exit 0 when the files are the same under the golden rules (jsonl_compare.hpp), 1 when they
// differ, 2 on a bad command line or an unreadable file.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/golden/compare/jsonl_compare.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "golden_diff: " << why << "\nusage: golden_diff [--all] [--label NAME] EXPECTED ACTUAL\n";
  return 2;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::stringstream s;
  s << f.rdbuf();
  out = s.str();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  rimu::golden::CompareOptions options;
  options.max_differences = 50;
  std::string label;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: golden_diff [--all] [--label NAME] EXPECTED ACTUAL\n"
                   "Compares two JSON-lines files as the golden test does (numbers within 1e-9 relative,\n"
                   "absolute floor 1e-15, integers exactly, host_time left out); exit 0 same, 1 different.\n";
      return 0;
    }
    if (a == "--all") {
      options.max_differences = 0;
    } else if (a == "--label") {
      if (++i == argc) return usage("--label needs a value");
      label = argv[i];
    } else if (!a.empty() && a[0] == '-') {
      return usage("unknown option " + a);
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) return usage("needs EXPECTED and ACTUAL");
  std::string expected, actual;
  if (!read_file(files[0], expected)) return usage("cannot read " + files[0]);
  if (!read_file(files[1], actual)) return usage("cannot read " + files[1]);
  const rimu::golden::Comparison c = rimu::golden::compare_jsonl(expected, actual, options);
  std::cout << rimu::golden::describe(c, label.empty() ? files[1] : label);
  return c.same() ? 0 : 1;
}

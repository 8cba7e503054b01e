// rimud — the rimu daemon (INTERFACES.md "rimud").
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--version") {
      std::printf("rimud %s\n", RIMU_VERSION);
      return 0;
    }
  }
  std::fprintf(stderr, "usage: rimud --config FILE | --config FILE --replay IN [--jsonl OUT] | "
                       "--check-config FILE | --version\n");
  return 64;
}

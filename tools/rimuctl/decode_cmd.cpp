// rimuctl decode IN: every Xbus message of a byte stream as one JSON line (INTERFACES.md).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/xbus/decode_json.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "tools/rimuctl/commands.hpp"

namespace rimu::ctl {
namespace {

constexpr int exit_ok = 0;
constexpr int exit_failure = 1;
constexpr int exit_usage = 64;
constexpr int exit_no_input = 66;

void decode_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rimuctl decode IN\n"
               "  IN  an Xbus byte stream (a file, or - for stdin); prints one JSON line per\n"
               "      message and a final summary line\n");
}

/// Writes `text` to stdout; false on a write error.
bool flush(std::string& text) {
  const bool ok = text.empty() || std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
  text.clear();
  return ok;
}

}  // namespace

int run_decode(const Args& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    decode_usage(stdout);
    return exit_ok;
  }
  if (args.size() != 1 || args[0].empty() || (args[0].size() > 1 && args[0][0] == '-')) {
    decode_usage(stderr);
    return exit_usage;
  }
  const std::string& in_path = args[0];
  std::FILE* in = stdin;
  if (in_path != "-") {
    in = std::fopen(in_path.c_str(), "rb");
    if (in == nullptr) {
      std::fprintf(stderr, "rimuctl decode: cannot open %s: %s\n", in_path.c_str(),
                   std::strerror(errno));
      return exit_no_input;
    }
  }

  xbus::FrameParser parser;
  std::string out;
  out.reserve(1 << 17);
  std::vector<std::uint8_t> chunk(1 << 16);
  bool write_ok = true;
  auto on_frame = [&](const xbus::Frame& f) { xbus::append_frame_json(out, f); };
  for (;;) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), in);
    if (n > 0) parser.feed(std::span<const std::uint8_t>(chunk.data(), n), on_frame);
    if (out.size() >= (1 << 16)) write_ok = flush(out) && write_ok;
    if (n < chunk.size()) break;
  }
  const bool read_error = std::ferror(in) != 0;
  if (in != stdin) std::fclose(in);
  parser.finish(on_frame);
  xbus::append_summary_json(out, parser.counters());
  write_ok = flush(out) && write_ok;
  write_ok = std::fflush(stdout) == 0 && write_ok;
  if (read_error) {
    std::fprintf(stderr, "rimuctl decode: read error on %s\n", in_path.c_str());
    return exit_failure;
  }
  if (!write_ok) {
    std::fprintf(stderr, "rimuctl decode: write error on stdout\n");
    return exit_failure;
  }
  return exit_ok;
}

}  // namespace rimu::ctl

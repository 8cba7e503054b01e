// rimuctl decode IN: every Xbus message of a byte stream as one JSON line (INTERFACES.md).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "daemon/exit_status.hpp"
#include "drivers/xbus/decode_json.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "config/cli_app.hpp"
#include "tools/rimuctl/commands.hpp"

namespace rimu::ctl {
namespace {

/// Writes `text` to stdout; false on a write error.
bool flush(std::string& text) {
  const bool ok = text.empty() || std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
  text.clear();
  return ok;
}

/// Decodes the stream at `in_path` ("-": stdin) to stdout.
int run_decode(const std::string& in_path) {
  std::FILE* in = stdin;
  if (in_path != "-") {
    in = std::fopen(in_path.c_str(), "rb");
    if (in == nullptr) {
      std::fprintf(stderr, "rimuctl decode: cannot open %s: %s\n", in_path.c_str(),
                   std::strerror(errno));
      return EX_NOINPUT;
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
    return EXIT_FAILURE;
  }
  if (!write_ok) {
    std::fprintf(stderr, "rimuctl decode: write error on stdout\n");
    return EXIT_FAILURE;
  }
  return EX_OK;
}

}  // namespace

Command add_decode(CLI::App& app) {
  auto* sub = app.add_subcommand("decode", "every Xbus message of a byte stream as one JSON line");
  sub->footer("Prints one JSON line per message (offset, MID, name, the fields by their XDI names)\n"
              "and a final summary line. Exit 66 when IN cannot be opened.");
  auto in = std::make_shared<std::string>();
  sub->add_option("IN", *in, "an Xbus byte stream: a file, or - for stdin")
      ->type_name("FILE")
      ->required()
      ->check(cli::non_empty());
  return {sub, [in] { return run_decode(*in); }};
}

}  // namespace rimu::ctl

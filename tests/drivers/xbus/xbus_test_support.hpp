#pragma once
// Helpers shared by the xbus tests: hex text, the peer test vectors, random streams.
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/frame_writer.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus::test {

using Bytes = std::vector<std::uint8_t>;

/// "FA FF 30 00 D1" -> bytes (spaces optional; stops at the first non-hex pair).
inline Bytes hex(const std::string& text) {
  Bytes out;
  std::string digits;
  for (char c : text) {
    if (std::isxdigit(static_cast<unsigned char>(c)) != 0) {
      digits.push_back(c);
    } else if (c != ' ') {
      break;
    }
  }
  for (std::size_t i = 0; i + 1 < digits.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(digits.substr(i, 2), nullptr, 16)));
  }
  return out;
}

inline std::string peer_vectors_path() {
  return std::string(RIMU_SHARED_DIR) + "/testdata/xbus/peer-vectors.txt";
}

/// The whole peer-vectors.txt as lines (empty when missing: tests then fail loudly).
inline std::vector<std::string> peer_vector_lines() {
  std::ifstream in(peer_vectors_path());
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// One expected item of an "independent re-decode" block.
struct ExpectedItem {
  std::string name;
  std::uint16_t xdi = 0;
  int fmt = 0;
  std::string coord;
  std::size_t len = 0;
  std::vector<double> values;  ///< numbers of a list, or the one integer
  bool is_list = false;
};

/// One "### ..." entry with its frame and its re-decode (possibly empty).
struct PeerVector {
  std::string title;
  Bytes bytes;
  std::size_t declared_size = 0;  ///< N of "bytes (N):"
  std::vector<ExpectedItem> items;
};

inline ExpectedItem parse_expected_item(const std::string& line) {
  // "  Name[xdi=0x1020,fmt=0,coord=ENU,len=2]=18050"
  ExpectedItem e;
  const auto lb = line.find('[');
  const auto rb = line.find("]=");
  e.name = line.substr(line.find_first_not_of(' '), lb - line.find_first_not_of(' '));
  const std::string attrs = line.substr(lb + 1, rb - lb - 1);
  std::stringstream ss(attrs);
  for (std::string kv; std::getline(ss, kv, ',');) {
    const auto eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    const std::string v = kv.substr(eq + 1);
    if (k == "xdi") e.xdi = static_cast<std::uint16_t>(std::stoul(v, nullptr, 16));
    if (k == "fmt") e.fmt = std::stoi(v);
    if (k == "coord") e.coord = v;
    if (k == "len") e.len = std::stoul(v);
  }
  std::string value = line.substr(rb + 2);
  if (!value.empty() && value[0] == '[') {
    e.is_list = true;
    value = value.substr(1, value.find(']') - 1);
    std::stringstream vs(value);
    for (std::string num; std::getline(vs, num, ',');) e.values.push_back(std::stod(num));
  } else {
    e.values.push_back(static_cast<double>(std::stoull(value, nullptr, 0)));
  }
  return e;
}

/// Every entry of peer-vectors.txt with a "bytes (N):" line, with its re-decode items.
inline std::vector<PeerVector> peer_vectors() {
  std::vector<PeerVector> out;
  const auto lines = peer_vector_lines();
  bool in_redecode = false;
  for (const std::string& line : lines) {
    if (line.rfind("### ", 0) == 0) {
      out.push_back({});
      out.back().title = line;
      in_redecode = false;
      continue;
    }
    if (out.empty()) continue;
    if (line.rfind("bytes (", 0) == 0) {
      out.back().declared_size = std::stoul(line.substr(7));
      out.back().bytes = hex(line.substr(line.find("): ") + 3));
      continue;
    }
    if (line.rfind("independent re-decode", 0) == 0) {
      in_redecode = true;
      continue;
    }
    if (in_redecode) {
      if (line.rfind("  ", 0) == 0 && line.find("[xdi=") != std::string::npos) {
        out.back().items.push_back(parse_expected_item(line));
      } else {
        in_redecode = false;
      }
    }
  }
  return out;
}

/// The hex bytes after "<label>" (and an optional colon) on the line of peer-vectors.txt that starts with `label`.
inline Bytes section_line_bytes(const std::string& label) {
  for (const std::string& line : peer_vector_lines()) {
    const auto at = line.find(label);
    if (at == std::string::npos) continue;
    const auto first = line.find_first_not_of(": ", at + label.size());
    if (first == std::string::npos) continue;
    return hex(line.substr(first));
  }
  return {};
}

/// A frame as the parser emitted it, copied.
struct SeenFrame {
  std::uint64_t offset = 0;
  std::uint8_t bid = 0;
  std::uint8_t mid = 0;
  Bytes payload;
  bool checksum_ok = false;

  friend bool operator==(const SeenFrame&, const SeenFrame&) = default;
};

inline SeenFrame copy_frame(const Frame& f) {
  SeenFrame s;
  s.offset = f.offset;
  s.bid = f.bid;
  s.mid = f.mid;
  s.payload.assign(f.payload.begin(), f.payload.end());
  s.checksum_ok = f.bytes.size() >= 5 && f.bytes[0] == preamble &&
                  byte_sum(f.bytes.data() + 1, f.bytes.size() - 1) == 0;
  return s;
}

/// Parses `stream` in one call (plus finish()).
inline std::vector<SeenFrame> parse_all(const Bytes& stream, FrameParser& parser) {
  std::vector<SeenFrame> seen;
  auto on = [&](const Frame& f) { seen.push_back(copy_frame(f)); };
  parser.feed(stream, on);
  parser.finish(on);
  return seen;
}

/// Parses `stream` cut into chunks whose sizes are drawn from `rng` (1..max_chunk).
inline std::vector<SeenFrame> parse_chunked(const Bytes& stream, FrameParser& parser,
                                            std::mt19937& rng, std::size_t max_chunk) {
  std::vector<SeenFrame> seen;
  auto on = [&](const Frame& f) { seen.push_back(copy_frame(f)); };
  std::uniform_int_distribution<std::size_t> small(1, 8);
  std::uniform_int_distribution<std::size_t> large(1, max_chunk);
  std::bernoulli_distribution pick_small(0.5);
  std::size_t pos = 0;
  while (pos < stream.size()) {
    const std::size_t want = pick_small(rng) ? small(rng) : large(rng);
    const std::size_t n = std::min(want, stream.size() - pos);
    parser.feed(std::span<const std::uint8_t>(stream.data() + pos, n), on);
    pos += n;
  }
  parser.finish(on);
  return seen;
}

/// Random frames of every kind: MTData2 with items in every precision (short and long),
/// other MIDs with random payloads, both length forms. Returns the frames' (offset, size).
struct RandomStream {
  Bytes bytes;
  std::vector<std::pair<std::size_t, std::size_t>> frames;  ///< offset and size of each frame
};

inline void append_random_mtdata2(Bytes& out, std::mt19937& rng) {
  static constexpr std::uint16_t types[] = {
      xdi::temperature, xdi::quaternion, xdi::rotation_matrix, xdi::euler_angles, xdi::delta_v,
      xdi::acceleration, xdi::free_acceleration, xdi::acceleration_hr, xdi::rate_of_turn,
      xdi::delta_q, xdi::rate_of_turn_hr, xdi::magnetic_field};
  static constexpr std::size_t counts[] = {1, 4, 9, 3, 3, 3, 3, 3, 3, 4, 3, 3};
  Mtdata2Writer w;
  std::uniform_int_distribution<int> n_items(0, 40);  // up to 40 items: some need ext length
  std::uniform_int_distribution<int> pick(0, 15);
  std::uniform_int_distribution<int> prec(0, 3);
  std::uniform_int_distribution<int> frame_bits(0, 2);
  std::uniform_real_distribution<double> value(-100.0, 100.0);
  std::uniform_int_distribution<std::uint32_t> u32;
  const int n = n_items(rng);
  for (int i = 0; i < n && w.size() < 1900; ++i) {
    const int k = pick(rng);
    if (k == 12) {
      w.add_u16(xdi::packet_counter, static_cast<std::uint16_t>(u32(rng)));
    } else if (k == 13) {
      w.add_u32(xdi::sample_time_fine, u32(rng));
    } else if (k == 14) {
      w.add_u32(xdi::status_word, u32(rng));
    } else if (k == 15) {
      Bytes raw(1 + u32(rng) % 20);
      for (auto& b : raw) b = static_cast<std::uint8_t>(u32(rng));
      w.add_raw(0x5042, raw);  // an XDI the codec does not know
    } else {
      std::vector<double> vals(counts[k]);
      for (double& v : vals) v = value(rng);
      const auto f = static_cast<CoordinateFrame>(4 * frame_bits(rng));
      w.add_reals(make_xdi(types[k], Precision::float32, f), vals, static_cast<Precision>(prec(rng)));
    }
  }
  w.append_frame_to(out);
}

inline RandomStream random_stream(std::uint32_t seed, std::size_t n_frames, bool junk) {
  std::mt19937 rng(seed);
  RandomStream s;
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> short_len(0, 60);
  std::uniform_int_distribution<std::size_t> long_len(255, 2048);
  std::uniform_int_distribution<std::size_t> junk_len(1, 12);
  std::bernoulli_distribution put_junk(junk ? 0.15 : 0.0);
  for (std::size_t i = 0; i < n_frames; ++i) {
    if (put_junk(rng)) {
      // Junk rich in preambles and plausible headers, so resync paths get exercised.
      const std::size_t n = junk_len(rng);
      for (std::size_t k = 0; k < n; ++k) {
        const int b = byte(rng);
        s.bytes.push_back(b < 64 ? preamble : (b < 96 ? master_bid : static_cast<std::uint8_t>(b)));
      }
    }
    const std::size_t at = s.bytes.size();
    const int k = kind(rng);
    if (k < 5) {
      append_random_mtdata2(s.bytes, rng);
    } else {
      const std::size_t len = k == 9 ? long_len(rng) : short_len(rng);
      Bytes payload(len);
      for (auto& b : payload) b = static_cast<std::uint8_t>(byte(rng));
      const auto m = static_cast<std::uint8_t>(byte(rng));
      const auto bid = static_cast<std::uint8_t>(k == 8 ? byte(rng) : master_bid);
      append_frame(s.bytes, m, payload, bid);
    }
    s.frames.emplace_back(at, s.bytes.size() - at);
  }
  return s;
}

}  // namespace rimu::xbus::test

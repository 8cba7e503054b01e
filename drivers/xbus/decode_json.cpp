#include "drivers/xbus/decode_json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"

namespace rimu::xbus {
namespace {

/// Small append-only JSON writer over a std::string (no DOM; commas placed for you).
class JsonOut {
 public:
  explicit JsonOut(std::string& out) : out_(out) {}

  void raw(std::string_view s) { out_.append(s); }
  void key(std::string_view k) {
    separate();
    quoted(k);
    out_.push_back(':');
    after_key_ = true;
  }
  void open(char c) {
    begin_value();
    out_.push_back(c);
    first_ = true;
  }
  void close(char c) {
    out_.push_back(c);
    first_ = false;
  }
  void string(std::string_view s) {
    begin_value();
    quoted(s);
  }
  void hex(std::span<const std::uint8_t> bytes) {
    static constexpr char digits[] = "0123456789abcdef";
    begin_value();
    out_.push_back('"');
    for (std::uint8_t b : bytes) {
      out_.push_back(digits[b >> 4]);
      out_.push_back(digits[b & 0xF]);
    }
    out_.push_back('"');
  }
  void integer(std::uint64_t v) {
    begin_value();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
  }
  /// A real; float32 values print with the shortest text that reads back as the same float,
  /// others with the shortest that reads back as the same double.
  void real(double v, bool single) {
    if (!std::isfinite(v)) {
      string(std::isnan(v) ? "NaN" : (v > 0 ? "Infinity" : "-Infinity"));
      return;
    }
    begin_value();
    char buf[40];
    const auto r = single ? std::to_chars(buf, buf + sizeof buf, static_cast<float>(v))
                          : std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
  }

 private:
  void separate() {
    if (!first_) out_.push_back(',');
    first_ = false;
  }
  void begin_value() {
    if (after_key_) {
      after_key_ = false;
    } else {
      separate();
    }
  }
  void quoted(std::string_view s) {
    out_.push_back('"');
    for (char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '"' || c == '\\') {
        out_.push_back('\\');
        out_.push_back(ch);
      } else if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out_.append(buf);
      } else {
        out_.push_back(ch);
      }
    }
    out_.push_back('"');
  }

  std::string& out_;
  bool first_ = true;
  bool after_key_ = false;
};

void write_hex_id(JsonOut& j, std::uint64_t id, int digits) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%0*llX", digits, static_cast<unsigned long long>(id));
  j.string(buf);
}

void write_value(JsonOut& j, const Mtdata2Value& v) {
  if (v.info == nullptr) {
    j.hex(v.raw);
    return;
  }
  switch (v.kind) {
    case ItemKind::unsigned_int: j.integer(v.integer); return;
    case ItemKind::utc_time:
      j.open('{');
      j.key("year"), j.integer(v.utc.year);
      j.key("month"), j.integer(v.utc.month);
      j.key("day"), j.integer(v.utc.day);
      j.key("hour"), j.integer(v.utc.hour);
      j.key("minute"), j.integer(v.utc.minute);
      j.key("second"), j.integer(v.utc.second);
      j.key("nanosecond"), j.integer(v.utc.nanosecond);
      j.key("flags"), j.integer(v.utc.flags);
      j.close('}');
      return;
    case ItemKind::reals: {
      const bool single = v.precision == Precision::float32;
      if (v.count == 1) {
        j.real(v.reals[0], single);
        return;
      }
      j.open('[');
      for (std::size_t k = 0; k < v.count; ++k) j.real(v.reals[k], single);
      j.close(']');
      return;
    }
  }
}

/// Writes `"fields":{...}` for an MTData2 payload, or returns the error (nothing written).
Expected<std::size_t> write_mtdata2_fields(std::string& out, std::span<const std::uint8_t> payload) {
  std::string fields;
  JsonOut j(fields);
  DecodeError failure;
  bool failed = false;
  const Expected<std::size_t> layout = walk_mtdata2(payload, [&](const Mtdata2Item& item) {
    if (failed) return;
    const Expected<Mtdata2Value> v = decode_item(item);
    if (!v) {
      failure = v.error();
      failed = true;
      return;
    }
    if (v->info != nullptr) {
      j.key(v->info->name);
    } else {
      char name[8];
      std::snprintf(name, sizeof name, "0x%04X", item.xdi);
      j.key(name);
    }
    write_value(j, *v);
  });
  if (!layout) return layout;
  if (failed) return failure;
  out.append(",\"fields\":{").append(fields).append("}");
  return layout;
}

void write_error(std::string& out, std::string_view reason, std::span<const std::uint8_t> payload) {
  JsonOut j(out);
  j.raw(",");
  j.key("error");
  j.string(reason);
  j.key("payload");
  j.hex(payload);
}

/// Writes `,"fields":{...}` (or an error) for a message other than MTData2.
void write_message_fields(std::string& out, const Frame& f, std::uint8_t bridge_mid) {
  std::string fields;
  JsonOut j(fields);
  const auto p = f.payload;
  auto fail = [&](const DecodeError& e) { write_error(out, e.what(), p); };
  if (f.mid == bridge_mid) {
    const auto e = decode_bridge_edge(p);
    if (!e) return fail(e.error());
    j.key("seq"), j.integer(e->seq);
    j.key("level"), j.integer(e->level);
    j.key("elapsed_us"), j.integer(e->elapsed_us);
  } else if ((f.mid == mid::device_id || f.mid == mid::init_mt_results) && !p.empty()) {
    const auto id = decode_device_id(p);
    if (!id) return fail(id.error());
    j.key("DeviceID");
    write_hex_id(j, *id, p.size() == 8 ? 16 : 8);
  } else if (f.mid == mid::product_code && !p.empty()) {
    const auto code = decode_product_code(p);
    if (!code) return fail(code.error());
    j.key("ProductCode"), j.string(*code);
  } else if (f.mid == mid::firmware_rev && !p.empty()) {
    const auto rev = decode_firmware_revision(p);
    if (!rev) return fail(rev.error());
    j.key("major"), j.integer(rev->major);
    j.key("minor"), j.integer(rev->minor);
    j.key("revision"), j.integer(rev->revision);
    if (rev->build) j.key("build"), j.integer(*rev->build);
    if (rev->svn) j.key("svn"), j.integer(*rev->svn);
  } else if (f.mid == mid::error) {
    const auto e = decode_error(p);
    if (!e) return fail(e.error());
    j.key("code"), j.integer(e->code);
    j.key("meaning"), j.string(e->meaning != nullptr ? e->meaning : "unknown error code");
  } else if ((f.mid == mid::set_baudrate || f.mid == mid::set_baudrate_ack) && !p.empty()) {
    const auto b = decode_baudrate(p);
    if (!b) return fail(b.error());
    j.key("code"), j.integer(b->code);
    if (b->baud) j.key("baud"), j.integer(*b->baud);
  } else if ((f.mid == mid::set_output_configuration || f.mid == mid::output_configuration) &&
             !p.empty()) {
    const auto settings = decode_output_configuration(p);
    if (!settings) return fail(settings.error());
    j.key("items");
    j.open('[');
    for (const OutputSetting& s : *settings) {
      j.open('{');
      char x[8];
      std::snprintf(x, sizeof x, "0x%04X", s.xdi);
      j.key("xdi"), j.string(x);
      if (const char* name = xdi_name(s.xdi)) j.key("name"), j.string(name);
      j.key("frequency"), j.integer(s.frequency);
      j.close('}');
    }
    j.close(']');
  } else if (!p.empty()) {
    j.key("payload"), j.hex(p);
  }
  out.append(",\"fields\":{").append(fields).append("}");
}

}  // namespace

void append_frame_json(std::string& out, const Frame& f, std::uint8_t bridge_mid) {
  JsonOut j(out);
  j.open('{');
  j.key("offset"), j.integer(f.offset);
  j.key("mid"), j.integer(f.mid);
  if (f.bid != master_bid) j.key("bid"), j.integer(f.bid);
  const char* name = f.mid == bridge_mid ? "ReedEdge" : mid_name(f.mid);
  j.key("name"), j.string(name != nullptr ? name : "Unknown");
  if (f.mid == mtdata2_mid && f.mid != bridge_mid) {
    const auto r = write_mtdata2_fields(out, f.payload);
    if (!r) write_error(out, r.error().what(), f.payload);
  } else {
    write_message_fields(out, f, bridge_mid);
  }
  out.append("}\n");
}

void append_summary_json(std::string& out, const FrameParserCounters& c) {
  JsonOut j(out);
  j.open('{');
  j.key("summary");
  j.open('{');
  j.key("frames"), j.integer(c.frames);
  j.key("bad_checksum"), j.integer(c.bad_checksum);
  j.key("resyncs"), j.integer(c.resyncs);
  j.key("bytes_skipped"), j.integer(c.bytes_skipped);
  j.key("oversize"), j.integer(c.oversize);
  j.key("truncated"), j.integer(c.truncated);
  j.key("bytes"), j.integer(c.bytes);
  j.close('}');
  j.close('}');
  out.push_back('\n');
}

}  // namespace rimu::xbus

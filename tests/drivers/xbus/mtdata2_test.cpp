// MTData2 decoding: the peer vectors' re-decodes, every precision, malformed payloads.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/real_format.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;

std::vector<Mtdata2Value> walk(std::span<const std::uint8_t> payload) {
  std::vector<Mtdata2Value> out;
  const auto r = walk_mtdata2(payload, [&](const Mtdata2Item& item) {
    const auto v = decode_item(item);
    EXPECT_TRUE(v) << v.error().what();
    if (v) out.push_back(*v);
  });
  EXPECT_TRUE(r) << r.error().what();
  return out;
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    // The re-decodes are rounded to 9 decimals.
    EXPECT_NEAR(got[k], want[k], 1e-9 + 1e-12 * std::abs(want[k])) << what << "[" << k << "]";
  }
}

std::vector<double> values_of(const Mtdata2Value& v) {
  if (v.info != nullptr && v.kind == ItemKind::unsigned_int) {
    return {static_cast<double>(v.integer)};
  }
  return {v.reals.begin(), v.reals.begin() + v.count};
}

/// The typed path's value for a vendor name, as a list (empty when absent).
std::vector<double> typed_values(const Mtdata2Sample& s, const std::string& name) {
  auto vec = [](const auto& o) {
    std::vector<double> out;
    if (o) out.assign(o->data(), o->data() + o->size());
    return out;
  };
  auto one = [](const auto& o) {
    return o ? std::vector<double>{static_cast<double>(*o)} : std::vector<double>{};
  };
  if (name == "PacketCounter") return one(s.packet_counter);
  if (name == "SampleTimeFine") return one(s.sample_time_fine);
  if (name == "StatusWord") return one(s.status_word);
  if (name == "BaroPressure") return one(s.baro_pressure);
  if (name == "Temperature") return one(s.temperature);
  if (name == "Quaternion") return vec(s.quaternion);
  if (name == "RotationMatrix") return vec(s.rotation_matrix);
  if (name == "EulerAngles") return vec(s.euler_angles);
  if (name == "Acceleration") return vec(s.acceleration);
  if (name == "DeltaV") return vec(s.delta_v);
  if (name == "FreeAcceleration") return vec(s.free_acceleration);
  if (name == "RateOfTurn") return vec(s.rate_of_turn);
  if (name == "DeltaQ") return vec(s.delta_q);
  if (name == "MagneticField") return vec(s.magnetic_field);
  ADD_FAILURE() << "no typed field for " << name;
  return {};
}

TEST(Mtdata2, EveryIndependentReDecodeOfThePeerVectorsMatches) {
  std::size_t frames = 0;
  std::size_t items = 0;
  for (const auto& v : test::peer_vectors()) {
    if (v.items.empty()) continue;
    Frame f;
    ASSERT_EQ(decode_frame(v.bytes, f), FrameError::none) << v.title;
    ASSERT_EQ(f.mid, mtdata2_mid) << v.title;
    const auto got = walk(f.payload);
    ASSERT_EQ(got.size(), v.items.size()) << v.title;
    Mtdata2Sample typed;
    const auto n = decode_mtdata2(f.payload, typed);
    ASSERT_TRUE(n) << v.title << ": " << n.error().what();
    EXPECT_EQ(*n, v.items.size());
    EXPECT_EQ(typed.unknown_items, 0);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const auto& e = v.items[i];
      const std::string what = v.title + " " + e.name;
      ASSERT_NE(got[i].info, nullptr) << what;
      EXPECT_EQ(got[i].info->name, e.name) << what;
      EXPECT_EQ(got[i].xdi, e.xdi) << what;
      EXPECT_EQ(static_cast<int>(xdi_precision(got[i].xdi)), e.fmt) << what;
      EXPECT_STREQ(to_string(got[i].frame), e.coord.c_str()) << what;
      EXPECT_EQ(got[i].raw.size(), e.len) << what;
      expect_near_all(values_of(got[i]), e.values, what);
      expect_near_all(typed_values(typed, e.name), e.values, what + " (typed)");
      ++items;
    }
    ++frames;
  }
  EXPECT_EQ(frames, 9u);  // section A's MTData2 captures (section B is checked separately)
  EXPECT_GE(items, 41u);
}

TEST(Mtdata2, BaroPressureIsDecodedBySizeNotByPrecision) {
  // number_formats_2: XDI 0x3013 announces float64 but carries 4 bytes (uint32 101669).
  Frame f;
  const Bytes frame = hex(
      "FA FF 36 37 10 20 02 FE 78 20 10 10 3F 25 0C 01 BB CC 0D D7 BB 22 74 0C 3F 43 AF 57 C0 21 "
      "0C 00 0F 64 22 FF FB D6 22 00 1C 80 03 08 12 06 60 00 00 00 00 18 30 13 04 00 01 8D 25 46");
  ASSERT_EQ(decode_frame(frame, f), FrameError::none);
  Mtdata2Sample s;
  ASSERT_TRUE(decode_mtdata2(f.payload, s));
  ASSERT_TRUE(s.baro_pressure);
  EXPECT_EQ(*s.baro_pressure, 101669.0);
  ASSERT_TRUE(s.temperature);
  EXPECT_EQ(*s.temperature, 24.375);  // 16.32
}

TEST(Mtdata2, SectionBMtiG710ExampleMatchesItsReDecode) {
  const Bytes frame = test::section_line_bytes("RX MTData2");
  Frame f;
  ASSERT_EQ(decode_frame(frame, f), FrameError::none);
  // Parse "independent re-decode: A=..; B=[..]; ..." from the file (two lines).
  const auto lines = test::peer_vector_lines();
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("   independent re-decode: PacketCounter") == 0) {
      text = lines[i].substr(lines[i].find(':') + 1) + lines[i + 1];
      break;
    }
  }
  ASSERT_FALSE(text.empty());
  std::map<std::string, std::vector<double>> want;
  std::stringstream ss(text);
  for (std::string kv; std::getline(ss, kv, ';');) {
    const auto eq = kv.find('=');
    std::string k = kv.substr(0, eq);
    k.erase(0, k.find_first_not_of(' '));
    std::string v = kv.substr(eq + 1);
    if (v[0] == '[') {
      std::stringstream vs(v.substr(1, v.find(']') - 1));
      for (std::string num; std::getline(vs, num, ',');) want[k].push_back(std::stod(num));
    } else {
      want[k].push_back(static_cast<double>(std::stoull(v, nullptr, 0)));
    }
  }
  ASSERT_EQ(want.size(), 5u);
  Mtdata2Sample s;
  ASSERT_TRUE(decode_mtdata2(f.payload, s));
  for (const auto& [name, values] : want) expect_near_all(typed_values(s, name), values, name);
  EXPECT_EQ(*s.packet_counter, 57285);
  EXPECT_EQ(*s.status_word, 0x81u);
}

TEST(Mtdata2, SectionDSequenceWithUtcTimeAndNedEuler) {
  const Bytes payload = hex(
      "10 10 0C 24 34 30 40 07 B2 01 01 00 00 11 00"
      "10 20 02 01 14"
      "10 60 04 00 02 AF CA"
      "20 34 0C 43 32 09 1E C0 5A BC A1 42 AC 7F 61"
      "40 20 0C BD 9E 50 D6 3E 0A 45 4B 41 1D 60 76");
  ASSERT_EQ(payload.size(), 15u + 5 + 7 + 15 + 15);
  Mtdata2Sample s;
  const auto n = decode_mtdata2(payload, s);
  ASSERT_TRUE(n) << n.error().what();
  EXPECT_EQ(*n, 5u);
  ASSERT_TRUE(s.utc_time);
  EXPECT_EQ(s.utc_time->nanosecond, 607400000u);
  EXPECT_EQ(s.utc_time->year, 1970);
  EXPECT_EQ(s.utc_time->month, 1);
  EXPECT_EQ(s.utc_time->day, 1);
  EXPECT_EQ(s.utc_time->second, 17);
  EXPECT_EQ(*s.packet_counter, 0x0114);
  EXPECT_EQ(*s.sample_time_fine, 176074u);
  ASSERT_TRUE(s.euler_angles);
  EXPECT_EQ(s.euler_angles->x(), static_cast<double>(178.03561401367188f));
  EXPECT_EQ(s.euler_angles->y(), static_cast<double>(-3.4177629947662354f));
  EXPECT_EQ(s.euler_angles->z(), static_cast<double>(86.24878692626953f));
  EXPECT_EQ(s.frame, CoordinateFrame::ned);
  ASSERT_TRUE(s.acceleration);
  EXPECT_EQ(s.acceleration->z(), static_cast<double>(9.836050033569336f));
  const auto items = walk(payload);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_EQ(items[3].xdi, 0x2034);
  EXPECT_STREQ(items[3].info->name, "EulerAngles");
  EXPECT_EQ(items[3].frame, CoordinateFrame::ned);
  EXPECT_EQ(items[3].precision, Precision::float32);
  EXPECT_EQ(items[0].kind, ItemKind::utc_time);
  EXPECT_EQ(items[0].utc.year, 1970);
}

TEST(Mtdata2, EveryPrecisionRoundTripsThroughTheWriter) {
  const Eigen::Vector3d acc(-0.430869877, 0.830554426, 9.795761108);
  for (int p = 0; p < 4; ++p) {
    const auto prec = static_cast<Precision>(p);
    for (int fr = 0; fr < 3; ++fr) {
      const auto frame = static_cast<CoordinateFrame>(4 * fr);
      Mtdata2Writer w;
      w.add_vector(make_xdi(xdi::acceleration, Precision::float32, frame), acc, prec)
          .add_vector(xdi::rate_of_turn_hr, -acc, prec)
          .add_vector4(xdi::delta_q, Eigen::Vector4d(1.0, -4.29e-4, 3.0e-4, -1.7e-4), prec);
      Mtdata2Sample s;
      ASSERT_TRUE(decode_mtdata2(w.payload(), s));
      const double tol = prec == Precision::float32 ? 1e-6 * 10 : (prec == Precision::fp1220 ? 1e-6 : 1e-9);
      EXPECT_LT((*s.acceleration - acc).norm(), tol) << to_string(prec);
      EXPECT_LT((*s.rate_of_turn_hr + acc).norm(), tol) << to_string(prec);
      EXPECT_NEAR((*s.delta_q)[1], -4.29e-4, tol);
      const auto items = walk(w.payload());
      ASSERT_EQ(items.size(), 3u);
      EXPECT_EQ(items[0].precision, prec);
      EXPECT_EQ(items[0].frame, frame);
      EXPECT_EQ(items[0].raw.size(), 3 * precision_width(prec));
    }
  }
}

TEST(Mtdata2, FixedPointFormatsDecodeExactly) {
  std::uint8_t b[8];
  write_real(-0.9826155, Precision::fp1220, b);
  EXPECT_EQ(read_real(b, Precision::fp1220), std::nearbyint(-0.9826155 * 1048576.0) / 1048576.0);
  write_real(-0.000429107808, Precision::fp1632, b);
  EXPECT_NEAR(read_real(b, Precision::fp1632), -0.000429107808, 1e-9);
  EXPECT_EQ(b[4], 0xFF);  // integer part -1, fraction after it
  EXPECT_EQ(b[5], 0xFF);
  write_real(24.375, Precision::fp1632, b);
  EXPECT_EQ(Bytes(b, b + 6), hex("60 00 00 00 00 18"));
  write_real(1e9, Precision::fp1220, b);  // saturates
  EXPECT_EQ(read_real(b, Precision::fp1220), 2147483647.0 / 1048576.0);
}

TEST(Mtdata2, RealItemWithSizeOfAnotherPrecisionIsReadBySize) {
  // RateOfTurn announcing float64 but carrying 12 bytes: three float32 values.
  Mtdata2Writer w;
  w.add_vector(xdi::rate_of_turn, Eigen::Vector3d(1.5, -2.25, 3.0), Precision::float32);
  Bytes p(w.payload().begin(), w.payload().end());
  p[1] |= 0x03;
  Mtdata2Sample s;
  ASSERT_TRUE(decode_mtdata2(p, s));
  EXPECT_EQ(*s.rate_of_turn, Eigen::Vector3d(1.5, -2.25, 3.0));
}

TEST(Mtdata2, UnknownItemsAreKeptRaw) {
  Mtdata2Writer w;
  w.add_raw(0x5042, hex("01 02 03")).add_u16(xdi::packet_counter, 7);
  Mtdata2Sample s;
  const auto n = decode_mtdata2(w.payload(), s);
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 2u);
  EXPECT_EQ(s.unknown_items, 1);
  EXPECT_EQ(*s.packet_counter, 7);
  const auto items = walk(w.payload());
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].info, nullptr);
  EXPECT_EQ(items[0].xdi, 0x5042);
  EXPECT_EQ(Bytes(items[0].raw.begin(), items[0].raw.end()), hex("01 02 03"));
}

struct Malformed {
  const char* name;
  Bytes payload;
  const char* reason_part;
};

class Mtdata2Malformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(Mtdata2Malformed, IsAnErrorWithAReason) {
  const auto& m = GetParam();
  Mtdata2Sample s;
  const auto typed = decode_mtdata2(m.payload, s);
  ASSERT_FALSE(typed) << m.name;
  EXPECT_NE(typed.error().what().find(m.reason_part), std::string_view::npos)
      << m.name << ": " << typed.error().what();
  // The walk rejects layout errors before any callback; item errors come from decode_item.
  bool all_items_ok = true;
  int calls = 0;
  const auto layout = walk_mtdata2(m.payload, [&](const Mtdata2Item& item) {
    ++calls;
    all_items_ok = all_items_ok && decode_item(item).has_value();
  });
  if (!layout) {
    EXPECT_EQ(calls, 0);
    EXPECT_EQ(layout.error().what(), typed.error().what());
  } else {
    EXPECT_FALSE(all_items_ok) << m.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Mtdata2Malformed,
    ::testing::Values(
        Malformed{"overrun", hex("10 20 02 01 14 40 20 0C 00 00 00 00"), "runs past the end"},
        Malformed{"trailing_two_bytes", hex("10 20 02 01 14 E0 20"), "do not tile"},
        Malformed{"trailing_one_byte", hex("10 20 02 01 14 E0"), "do not tile"},
        Malformed{"zero_size", hex("10 20 00 10 60 04 00 00 00 01"), "size 0"},
        Malformed{"zero_size_unknown", hex("50 42 00"), "size 0"},
        Malformed{"counter_of_four_bytes", hex("10 20 04 00 00 00 01"), "PacketCounter"},
        Malformed{"acceleration_of_ten_bytes", hex("40 20 0A 00 00 00 00 00 00 00 00 00 00"),
                  "Acceleration"},
        Malformed{"status_word_of_two_bytes", hex("E0 20 02 00 00"), "StatusWord"},
        Malformed{"utc_of_eleven_bytes", hex("10 10 0B 00 00 00 00 00 00 00 00 00 00 00"), "UtcTime"}),
    [](const ::testing::TestParamInfo<Malformed>& p) { return std::string(p.param.name); });

TEST(Mtdata2, EmptyPayloadHasNoItems) {
  Mtdata2Sample s;
  const auto n = decode_mtdata2({}, s);
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 0u);
  EXPECT_FALSE(s.packet_counter);
}

TEST(Mtdata2, DecodeClearsThePreviousSample) {
  Mtdata2Sample s;
  Mtdata2Writer a;
  a.add_u16(xdi::packet_counter, 1).add_vector(xdi::acceleration, Eigen::Vector3d::Ones());
  ASSERT_TRUE(decode_mtdata2(a.payload(), s));
  Mtdata2Writer b;
  b.add_u32(xdi::sample_time_fine, 5);
  ASSERT_TRUE(decode_mtdata2(b.payload(), s));
  EXPECT_FALSE(s.packet_counter);
  EXPECT_FALSE(s.acceleration);
  EXPECT_EQ(*s.sample_time_fine, 5u);
}

TEST(Xdi, NamesAndBitFields) {
  EXPECT_STREQ(xdi_name(0x1020), "PacketCounter");
  EXPECT_STREQ(xdi_name(0x1060), "SampleTimeFine");
  EXPECT_STREQ(xdi_name(0x4023), "Acceleration");
  EXPECT_STREQ(xdi_name(0x8044), "RateOfTurnHR");
  EXPECT_STREQ(xdi_name(0xE020), "StatusWord");
  EXPECT_STREQ(xdi_name(0xE010), "StatusByte");
  EXPECT_STREQ(xdi_name(0x3010), "BaroPressure");
  EXPECT_EQ(xdi_name(0x5042), nullptr);
  EXPECT_EQ(xdi_precision(0xC023), Precision::float64);
  EXPECT_EQ(xdi_frame(0x2034), CoordinateFrame::ned);
  EXPECT_EQ(xdi_frame(0x2038), CoordinateFrame::nwu);
  EXPECT_EQ(make_xdi(xdi::euler_angles, Precision::fp1220, CoordinateFrame::ned), 0x2035);
  EXPECT_EQ(precision_width(Precision::fp1632), 6u);
}

}  // namespace
}  // namespace rimu::xbus

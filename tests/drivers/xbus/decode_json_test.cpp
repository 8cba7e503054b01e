// The JSON lines of `rimuctl decode`, checked on the peer vectors and by parsing them back.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/decode_json.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;
using nlohmann::json;

std::vector<json> decode_lines(const Bytes& stream) {
  FrameParser p;
  std::string out;
  auto on = [&](const Frame& f) { append_frame_json(out, f); };
  p.feed(stream, on);
  p.finish(on);
  append_summary_json(out, p.counters());
  std::vector<json> lines;
  std::size_t start = 0;
  for (std::size_t nl = out.find('\n'); nl != std::string::npos; nl = out.find('\n', start)) {
    lines.push_back(json::parse(out.substr(start, nl - start)));
    start = nl + 1;
  }
  EXPECT_EQ(start, out.size()) << "output must end with a newline";
  return lines;
}

TEST(DecodeJson, MtData2WithVendorNamesAndRoundTrippingFloats) {
  const auto lines = decode_lines(test::section_line_bytes("RX MTData2"));
  ASSERT_EQ(lines.size(), 2u);
  const json& m = lines[0];
  EXPECT_EQ(m["offset"], 0);
  EXPECT_EQ(m["mid"], 54);
  EXPECT_EQ(m["name"], "MTData2");
  const json& f = m["fields"];
  EXPECT_EQ(f["PacketCounter"], 57285);
  EXPECT_EQ(f["SampleTimeFine"], 4562336);
  EXPECT_EQ(f["StatusWord"], 0x81);
  ASSERT_EQ(f["Acceleration"].size(), 3u);
  // float32 printed shortest-round-trip: reading it back as float gives the same bits.
  EXPECT_EQ(static_cast<float>(f["Acceleration"][0].get<double>()), std::bit_cast<float>(0xBEDC9AFAu));
  EXPECT_EQ(static_cast<float>(f["RateOfTurn"][2].get<double>()), std::bit_cast<float>(0xBB813300u));
  EXPECT_EQ(lines[1]["summary"]["frames"], 1);
  EXPECT_EQ(lines[1]["summary"]["bad_checksum"], 0);
  EXPECT_EQ(lines[1]["summary"]["resyncs"], 0);
  EXPECT_EQ(lines[1]["summary"]["bytes_skipped"], 0);
  EXPECT_EQ(lines[1]["summary"]["oversize"], 0);
}

TEST(DecodeJson, DoublesRoundTripExactly) {
  Mtdata2Writer w;
  const Eigen::Vector3d mag(0.833747744560242, -0.434182971715927, 1.617681622505188);
  w.add_vector(xdi::magnetic_field, mag, Precision::float64);
  Bytes stream;
  w.append_frame_to(stream);
  const auto lines = decode_lines(stream);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(lines[0]["fields"]["MagneticField"][k].get<double>(), mag[k]);
}

TEST(DecodeJson, UnknownItemsAsHexAndBrokenPayloadAsError) {
  Bytes stream;
  Mtdata2Writer w;
  w.add_u16(xdi::packet_counter, 3).add_raw(0x5042, hex("DE AD BE EF"));
  w.append_frame_to(stream);
  append_frame(stream, 0x36, hex("10 20 02 01"));  // overrun
  const auto lines = decode_lines(stream);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["fields"]["0x5042"], "deadbeef");
  EXPECT_EQ(lines[0]["fields"]["PacketCounter"], 3);
  EXPECT_FALSE(lines[1].contains("fields"));
  EXPECT_NE(lines[1]["error"].get<std::string>().find("runs past"), std::string::npos);
  EXPECT_EQ(lines[1]["payload"], "10200201");
}

TEST(DecodeJson, ReedEdgeAndMessages) {
  Bytes stream;
  append_bridge_edge_frame(stream, BridgeEdge{7, 1, 1234});
  for (const Bytes& f : {hex("FA FF 03 04 03 70 03 F8 8C"), make_error(41),
                         hex("FA FF 13 0B 01 08 02 00 00 00 25 00 01 15 34 69"),
                         make_product_code("MTi-1"), make_baudrate_reply(2),
                         hex("FA FF C1 08 10 20 FF FF 10 60 FF FF 9C"), hex("FA FF 31 00 D0"),
                         hex("FA FF 8F 00 72"), make_frame(0x77, hex("01 02"))}) {
    stream.insert(stream.end(), f.begin(), f.end());
  }
  const auto l = decode_lines(stream);
  ASSERT_EQ(l.size(), 11u);
  EXPECT_EQ(l[0]["mid"], 241);
  EXPECT_EQ(l[0]["name"], "ReedEdge");
  EXPECT_EQ(l[0]["fields"], json({{"seq", 7}, {"level", 1}, {"elapsed_us", 1234}}));
  EXPECT_EQ(l[1]["fields"]["DeviceID"], "037003F8");
  EXPECT_EQ(l[2]["name"], "Error");
  EXPECT_EQ(l[2]["fields"]["code"], 41);
  EXPECT_NE(l[2]["fields"]["meaning"].get<std::string>().find("data overflow"), std::string::npos);
  EXPECT_EQ(l[3]["fields"]["svn"], 70964);
  EXPECT_EQ(l[3]["fields"]["build"], 37);
  EXPECT_EQ(l[4]["fields"]["ProductCode"], "MTi-1");
  EXPECT_EQ(l[5]["fields"]["baud"], 115200);
  EXPECT_EQ(l[6]["fields"]["items"][1]["name"], "SampleTimeFine");
  EXPECT_EQ(l[6]["fields"]["items"][1]["frequency"], 65535);
  EXPECT_EQ(l[7]["name"], "GoToConfigAck");
  EXPECT_TRUE(l[7]["fields"].empty());
  EXPECT_EQ(l[8]["name"], "StringOutputType");
  EXPECT_EQ(l[9]["name"], "Unknown");
  EXPECT_EQ(l[9]["fields"]["payload"], "0102");
  EXPECT_EQ(l[10]["summary"]["frames"], 10);
}

TEST(DecodeJson, SummaryCountsDamage) {
  const Bytes stream = hex("00 01 FA FF 00 00 02 FA FF 31 00 D0 FA FF 00 FF 08 01");
  const auto l = decode_lines(stream);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["offset"], 7);
  const json& s = l[1]["summary"];
  EXPECT_EQ(s["frames"], 1);
  EXPECT_EQ(s["bad_checksum"], 1);
  EXPECT_EQ(s["oversize"], 1);
  EXPECT_EQ(s["bytes_skipped"], 2 + 5 + 6);
  EXPECT_EQ(s["resyncs"], 2);
}

TEST(DecodeJson, EveryPeerVectorFrameGivesOneParsableLine) {
  Bytes stream;
  std::size_t n = 0;
  for (const auto& v : test::peer_vectors()) {
    if (v.title.find("test_calculate_crc") != std::string::npos) continue;
    stream.insert(stream.end(), v.bytes.begin(), v.bytes.end());
    ++n;
  }
  const auto l = decode_lines(stream);
  ASSERT_EQ(l.size(), n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_FALSE(l[i].contains("error")) << l[i].dump();
    EXPECT_TRUE(l[i].contains("fields")) << l[i].dump();
  }
  EXPECT_EQ(l[n]["summary"]["frames"], n);
}

}  // namespace
}  // namespace rimu::xbus

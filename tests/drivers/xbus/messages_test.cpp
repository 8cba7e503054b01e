// Control messages: builders reproduce the vectors' TX bytes; replies decode as listed.
#include <gtest/gtest.h>

#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/xdi.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;

Bytes payload_of(const Bytes& frame) {
  Frame f;
  EXPECT_EQ(decode_frame(frame, f), FrameError::none);
  return {f.payload.begin(), f.payload.end()};
}

TEST(Messages, RequestBuildersReproduceTheVectors) {
  EXPECT_EQ(make_go_to_config(), hex("FA FF 30 00 D1"));
  EXPECT_EQ(make_go_to_measurement(), hex("FA FF 10 00 F1"));
  EXPECT_EQ(make_req_did(), hex("FA FF 00 00 01"));
  EXPECT_EQ(make_req_product_code(), hex("FA FF 1C 00 E5"));
  EXPECT_EQ(make_req_fw_rev(), hex("FA FF 12 00 EF"));
  EXPECT_EQ(make_req_baudrate(), hex("FA FF 18 00 E9"));
  EXPECT_EQ(make_set_baudrate_code(0x80), hex("FA FF 18 01 80 68"));
  EXPECT_EQ(make_set_baudrate(115200), hex("FA FF 18 01 02 E6"));
  EXPECT_EQ(make_set_baudrate(230400), hex("FA FF 18 01 01 E7"));
  EXPECT_FALSE(make_set_baudrate(12345));
  EXPECT_EQ(make_req_output_configuration(), hex("FA FF C0 00 41"));
}

TEST(Messages, SectionBTxLinesAreReproduced) {
  EXPECT_EQ(make_go_to_config(), test::section_line_bytes("TX GoToConfig"));
  EXPECT_EQ(make_set_baudrate_code(0x80), test::section_line_bytes("TX SetBaudrate (0x80)"));
  EXPECT_EQ(make_go_to_measurement(), test::section_line_bytes("TX GoToMeasurement"));
  EXPECT_EQ(make_ack(mid::go_to_config), test::section_line_bytes("RX GoToConfigAck"));
  EXPECT_EQ(make_ack(mid::set_baudrate), test::section_line_bytes("RX SetBaudrateAck"));
  const std::vector<OutputSetting> cfg = {
      {0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x2010, 100}, {0x4020, 400}, {0x8020, 400},
      {0xC020, 100},    {0xE020, 0xFFFF}, {0x5042, 100}, {0x5022, 100}, {0xD012, 100}};
  EXPECT_EQ(make_set_output_configuration(cfg), test::section_line_bytes("TX SetOutputConfiguration"));
  EXPECT_EQ(make_output_configuration(cfg), test::section_line_bytes("RX OutputConfiguration"));
}

TEST(Messages, SetOutputConfigurationVectorsTwoAndThree) {
  const std::vector<OutputSetting> cfg2 = {
      {xdi::packet_counter, every_packet}, {xdi::sample_time_fine, every_packet},
      {xdi::quaternion, 400},              {xdi::acceleration, 400},
      {xdi::delta_v, 400},                 {xdi::free_acceleration, 400},
      {xdi::rate_of_turn, 400},            {xdi::delta_q, 400},
      {xdi::magnetic_field, 100},          {xdi::temperature, 10},
      {xdi::baro_pressure, 50},            {xdi::status_word, every_packet}};
  EXPECT_EQ(make_set_output_configuration(cfg2),
            hex("FA FF C0 30 10 20 FF FF 10 60 FF FF 20 10 01 90 40 20 01 90 40 10 01 90 40 30 01 90 "
                "80 20 01 90 80 30 01 90 C0 20 00 64 08 10 00 0A 30 10 00 32 E0 20 FF FF 99"));
  const std::vector<OutputSetting> cfg3 = {
      {xdi::packet_counter, every_packet}, {xdi::quaternion, 200},
      {make_xdi(xdi::rate_of_turn, Precision::fp1220), 100},
      {make_xdi(xdi::magnetic_field, Precision::fp1632), 100},
      {xdi::temperature, 1}, {xdi::baro_pressure, 2}, {xdi::status_word, every_packet}};
  EXPECT_EQ(make_set_output_configuration(cfg3),
            hex("FA FF C0 1C 10 20 FF FF 20 10 00 C8 80 21 00 64 C0 22 00 64 08 10 00 01 30 10 00 "
                "02 E0 20 FF FF 5B"));
}

TEST(Messages, OutputConfigurationReplyDecodes) {
  const auto r = decode_output_configuration(payload_of(hex("FA FF C1 08 10 20 FF FF 10 60 FF FF 9C")));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0], (OutputSetting{xdi::packet_counter, every_packet}));
  EXPECT_EQ((*r)[1], (OutputSetting{xdi::sample_time_fine, every_packet}));
  EXPECT_FALSE(decode_output_configuration(hex("10 20 FF")));
  const std::vector<OutputSetting> back = *r;
  EXPECT_EQ(encode_output_configuration(back), hex("10 20 FF FF 10 60 FF FF"));
}

TEST(Messages, DeviceIdFromInitMtResults) {
  const auto id = decode_device_id(payload_of(hex("FA FF 03 04 03 70 03 F8 8C")));
  ASSERT_TRUE(id);
  EXPECT_EQ(*id, 0x037003F8u);
  EXPECT_EQ(make_device_id(0x037003F8), hex("FA FF 01 04 03 70 03 F8 8E"));
  EXPECT_FALSE(decode_device_id(hex("01 02 03")));
  EXPECT_EQ(*decode_device_id(hex("01 02 03 04 05 06 07 08")), 0x0102030405060708u);
}

TEST(Messages, FirmwareRevisionWithBuildAndSvn) {
  const Bytes frame = hex("FA FF 13 0B 01 08 02 00 00 00 25 00 01 15 34 69");
  const auto rev = decode_firmware_revision(payload_of(frame));
  ASSERT_TRUE(rev);
  EXPECT_EQ(rev->major, 1);
  EXPECT_EQ(rev->minor, 8);
  EXPECT_EQ(rev->revision, 2);
  EXPECT_EQ(rev->build, 37u);
  EXPECT_EQ(rev->svn, 70964u);
  EXPECT_EQ(make_firmware_revision(*rev), frame);
  const auto short_form = decode_firmware_revision(hex("01 02 03"));
  ASSERT_TRUE(short_form);
  EXPECT_FALSE(short_form->build);
  EXPECT_FALSE(decode_firmware_revision(hex("01 02 03 04")));
}

TEST(Messages, ProductCodeIsTrimmedAscii) {
  const Bytes frame = make_product_code("MTi-1-8A7G6   ");
  const auto code = decode_product_code(payload_of(frame));
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, "MTi-1-8A7G6");
  EXPECT_FALSE(decode_product_code(hex("4D 01 54")));
}

TEST(Messages, ErrorCodesHaveTheirMeaning) {
  const auto e = decode_error(payload_of(hex("FA FF 42 01 21 9D")));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, 33);
  EXPECT_STREQ(e->meaning, "invalid parameter");
  // Section C: reduced Xbus "42 01 29 95" (implicit FA FF) is error 41, data overflow.
  const auto c = test::section_line_bytes("Pipe-overflow error in NotificationPipe (reduced Xbus)");
  ASSERT_EQ(c, hex("42 01 29 95"));
  Bytes full = {0xFA, 0xFF};
  full.insert(full.end(), c.begin(), c.end());
  const auto overflow = decode_error(payload_of(full));
  ASSERT_TRUE(overflow);
  EXPECT_EQ(overflow->code, 41);
  EXPECT_NE(std::string(overflow->meaning).find("baud rate is too low"), std::string::npos);
  EXPECT_EQ(make_error(41), full);
  for (int code : {3, 4, 30, 32, 33, 40, 41, 42, 43, 53}) {
    EXPECT_NE(error_meaning(static_cast<std::uint8_t>(code)), nullptr) << code;
  }
  EXPECT_EQ(error_meaning(99), nullptr);
  EXPECT_FALSE(decode_error({}));
}

TEST(Messages, BaudCodesBothDirections) {
  const std::pair<std::uint8_t, std::uint32_t> table[] = {
      {0x0B, 4800},   {0x09, 9600},   {0x07, 19200},   {0x05, 38400},   {0x04, 57600},
      {0x02, 115200}, {0x01, 230400}, {0x00, 460800},  {0x0A, 921600},  {0x0C, 2000000},
      {0x0E, 3500000}, {0x0D, 4000000}};
  for (const auto& [code, baud] : table) {
    EXPECT_EQ(baud_rate_of_code(code), baud);
    EXPECT_EQ(baud_code_of_rate(baud), code);
  }
  EXPECT_EQ(baud_rate_of_code(0x80), 921600u);
  EXPECT_FALSE(baud_rate_of_code(0x7F));
  EXPECT_FALSE(baud_code_of_rate(1));
  const auto reply = decode_baudrate(payload_of(make_baudrate_reply(0x02)));
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->baud, 115200u);
  EXPECT_FALSE(decode_baudrate({}));
}

TEST(Messages, ResetWakeUpAndAcks) {
  EXPECT_EQ(make_reset(), hex("FA FF 40 00 C1"));
  EXPECT_EQ(make_wake_up(), hex("FA FF 3E 00 C3"));
  EXPECT_EQ(make_wake_up_ack(), hex("FA FF 3F 00 C2"));
  EXPECT_EQ(make_ack(mid::go_to_measurement), hex("FA FF 11 00 F0"));
  EXPECT_EQ(make_ack(mid::reset), hex("FA FF 41 00 C0"));
}

TEST(Messages, MidNames) {
  EXPECT_STREQ(mid_name(0x36), "MTData2");
  EXPECT_STREQ(mid_name(0x31), "GoToConfigAck");
  EXPECT_STREQ(mid_name(0x30), "GoToConfig");
  EXPECT_STREQ(mid_name(0x01), "DeviceID");
  EXPECT_STREQ(mid_name(0x42), "Error");
  EXPECT_STREQ(mid_name(0x3E), "WakeUp");
  EXPECT_STREQ(mid_name(0xC1), "OutputConfiguration");
  EXPECT_STREQ(mid_name(0x13), "FirmwareRev");
  EXPECT_EQ(mid_name(0xF1), nullptr);
}

TEST(BridgeEdge, EncodesBigEndianAndDecodesBack) {
  const BridgeEdge e{0x1234, 1, 0x00ABCDEF};
  const auto payload = encode_bridge_edge(e);
  EXPECT_EQ(Bytes(payload.begin(), payload.end()), hex("12 34 01 00 AB CD EF"));
  Bytes frame;
  append_bridge_edge_frame(frame, e);
  ASSERT_EQ(frame.size(), 12u);
  EXPECT_EQ(frame[2], 0xF1);
  EXPECT_EQ(frame[3], 7);
  const auto back = decode_bridge_edge(payload_of(frame));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, e);
  Bytes other;
  append_bridge_edge_frame(other, e, 0xF5);
  EXPECT_EQ(other[2], 0xF5);
  EXPECT_FALSE(decode_bridge_edge(hex("12 34 01 00 AB CD")));
  const auto long_one = decode_bridge_edge(hex("12 34 01 00 AB CD EF 00"));
  ASSERT_FALSE(long_one);
  EXPECT_NE(long_one.error().what().find("8 bytes"), std::string_view::npos);
}

}  // namespace
}  // namespace rimu::xbus

// The published streams' names, defined once (config/stream_names.hpp): what the config's
// destination_streams, a subscribe request and rimuctl watch --streams all accept.
#include "config/stream_names.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"

namespace rimu::config {
namespace {

TEST(StreamNames, OneTableBothWays) {
  for (const auto& [stream, name] : stream_table) {
    EXPECT_EQ(to_string(stream), name);
    EXPECT_EQ(parse_stream(name), stream);
  }
  EXPECT_EQ(stream_names.size(), all_streams.size());
  EXPECT_FALSE(parse_stream("IMU"));  // exact names only
  EXPECT_FALSE(parse_stream("imu,status"));
  EXPECT_FALSE(parse_stream(""));
  EXPECT_EQ(stream_name_list(), "imu, status, event, imu_raw");
  EXPECT_EQ(default_stream_names(), (std::vector<std::string>{"imu", "status", "event"}));  // not imu_raw
}

TEST(StreamNames, TheConfigAcceptsExactlyTheTablesNames) {
  EXPECT_EQ(PublishOptions{}.destination_streams, default_stream_names());
  for (const std::string_view name : stream_names) {
    const DaemonConfig c =
        load_daemon_config(nlohmann::json::parse(R"({"publish":{"destination_streams":[")" + std::string(name) + "\"]}}"));
    EXPECT_EQ(c.publish.destination_streams, std::vector<std::string>{std::string(name)});
  }
  try {
    load_daemon_config(nlohmann::json::parse(R"({"publish":{"destination_streams":["imu","raw"]}})"));
    ADD_FAILURE() << "accepted \"raw\"";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer, "/publish/destination_streams/1");
    EXPECT_NE(e.message.find("imu, status, event, imu_raw"), std::string::npos) << e.message;
  }
}

}  // namespace
}  // namespace rimu::config

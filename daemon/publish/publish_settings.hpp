#pragma once
// The `publish` config section turned into what the publisher uses: parsed addresses and
// prefixes, resolved destinations. Built completely or not at all, so a reload that
// fails here changes nothing.
#include <boost/asio/ip/udp.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "daemon/publish/allow_list.hpp"
#include "daemon/publish/stream_set.hpp"

namespace rimu::publish {

struct PublishSettings {
  boost::asio::ip::udp::endpoint control;
  AllowList allow;
  std::size_t max_subscribers = 32;
  std::vector<boost::asio::ip::udp::endpoint> destinations;
  StreamSet destination_streams = StreamSet::all();
  double status_period_s = 1.0;
  double error_rate_per_s = 20.0;
  std::size_t max_leases_per_host = 4;
  double host_request_rate_per_s = 20.0;
  unsigned multicast_ttl = 1;

  /// Else the Error of a bad control address, allow-list entry, destination or stream
  /// name, its pointer "/publish/…" (text(): "<json pointer>: <what is wrong>"; kind
  /// unavailable for a host name that does not resolve).
  static Expected<PublishSettings> from_options(const config::PublishOptions& options);
};

}  // namespace rimu::publish

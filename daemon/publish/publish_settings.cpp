#include "daemon/publish/publish_settings.hpp"

#include <stdexcept>

#include "daemon/publish/host_port.hpp"

namespace rimu::publish {

PublishSettings PublishSettings::from_options(const config::PublishOptions& o) {
  // The config loader ran the same check (PublishOptions::validate); what is left here
  // needs the world (name resolution).
  // The section's members are its keys: the error's path below it names the key.
  if (const Expected<void> ok = o.validate(); !ok) throw std::invalid_argument("/publish" + ok.error().text());
  PublishSettings s;
  try {
    s.control = resolve_udp_endpoint(o.control);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("/publish/control: ") + e.what());
  }
  s.allow = AllowList::parse(o.allow);
  s.max_subscribers = o.max_subscribers;
  for (std::size_t i = 0; i < o.destinations.size(); ++i) {
    try {
      s.destinations.push_back(resolve_udp_endpoint(o.destinations[i]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("/publish/destinations/" + std::to_string(i) + ": " + e.what());
    }
  }
  StreamSet streams;
  for (std::size_t i = 0; i < o.destination_streams.size(); ++i) {
    const auto st = parse_stream(o.destination_streams[i]);
    if (!st) throw std::invalid_argument("/publish/destination_streams/" + std::to_string(i) + ": unknown stream");
    streams.add(*st);
  }
  s.destination_streams = streams;
  s.status_period_s = o.status_period_s;
  s.error_rate_per_s = o.error_rate_per_s;
  s.max_leases_per_host = o.max_leases_per_host;
  s.host_request_rate_per_s = o.host_request_rate_per_s;
  s.multicast_ttl = o.multicast_ttl;
  return s;
}

}  // namespace rimu::publish

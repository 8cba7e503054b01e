#include "daemon/publish/publish_settings.hpp"

#include "daemon/publish/host_port.hpp"

namespace rimu::publish {

Expected<PublishSettings> PublishSettings::from_options(const config::PublishOptions& o) {
  // The config loader ran the same check (PublishOptions::validate); what is left here
  // needs the world (name resolution).
  // The section's members are its keys: the error's path below it names the key.
  if (const Expected<void> ok = o.validate(); !ok) return ok.error().within("publish");
  PublishSettings s;
  const Expected<boost::asio::ip::udp::endpoint> control = resolve_udp_endpoint(o.control);
  if (!control) return Error{control.error().kind, "/publish/control", control.error().text()};
  s.control = *control;
  Expected<AllowList> allow = AllowList::parse(o.allow);
  if (!allow) return allow.error();
  s.allow = std::move(*allow);
  s.max_subscribers = o.max_subscribers;
  for (std::size_t i = 0; i < o.destinations.size(); ++i) {
    const Expected<boost::asio::ip::udp::endpoint> d = resolve_udp_endpoint(o.destinations[i]);
    if (!d) return Error{d.error().kind, "/publish/destinations/" + std::to_string(i), d.error().text()};
    s.destinations.push_back(*d);
  }
  StreamSet streams;
  for (std::size_t i = 0; i < o.destination_streams.size(); ++i) {
    const auto st = parse_stream(o.destination_streams[i]);
    if (!st) return Error{ErrorKind::invalid, "/publish/destination_streams/" + std::to_string(i), "unknown stream"};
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

#include "daemon/publish/publisher.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/v6_only.hpp>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include <time.h>

#include "daemon/publish/host_port.hpp"

namespace rimu::publish {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
constexpr auto lease_check_period = std::chrono::milliseconds(100);
}

Publisher::Publisher(asio::io_context& io, const PublishSettings& settings, const ReplyFormat& format)
    : io_(io),
      control_(io),
      lease_timer_(io),
      pace_timer_(io),
      table_(settings.max_subscribers, settings.max_leases_per_host),
      handler_(format, table_, settings.allow, settings.error_rate_per_s, settings.host_request_rate_per_s) {
  boost::system::error_code ec;
  control_.open(settings.control.protocol(), ec);
  if (!ec && settings.control.address().is_v6() && settings.control.address().is_unspecified())
    control_.set_option(asio::ip::v6_only(false), ec);  // [::] serves IPv4 clients too
  if (!ec) control_.bind(settings.control, ec);
  if (ec) {
    throw std::system_error(ec.value(), std::generic_category(),
                            "cannot bind the control socket to " + to_string(settings.control));
  }
  control_.non_blocking(true, ec);
  reconfigure(settings);
}

Publisher::~Publisher() { stop(); }

udp::endpoint Publisher::local_endpoint() const {
  boost::system::error_code ec;
  return control_.local_endpoint(ec);
}

void Publisher::start() {
  last_wanted_.reset();  // tick() reports the streams wanted to on_wanted_changed
  wait_readable();
  tick();
}

void Publisher::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ec;
  lease_timer_.cancel();
  pace_timer_.cancel();
  control_.close(ec);
  if (sender_v4_) sender_v4_->close(ec);
  if (sender_v6_) sender_v6_->close(ec);
}

void Publisher::reconfigure(const PublishSettings& s) {
  handler_.reconfigure(s.allow, s.error_rate_per_s, s.host_request_rate_per_s);
  table_.set_max(s.max_subscribers);
  table_.set_max_per_host(s.max_leases_per_host);
  destinations_ = s.destinations;
  destination_streams_ = s.destination_streams;
  multicast_ttl_ = s.multicast_ttl;
  open_senders();
  check_count();
}

void Publisher::open_senders() {
  boost::system::error_code ec;
  if (sender_v4_) sender_v4_->close(ec);
  if (sender_v6_) sender_v6_->close(ec);
  sender_v4_.reset();
  sender_v6_.reset();
  for (const udp::endpoint& d : destinations_) {
    std::optional<udp::socket>& s = d.address().is_v4() ? sender_v4_ : sender_v6_;
    if (s) continue;
    s.emplace(io_);
    s->open(d.protocol(), ec);
    if (ec) {
      spdlog::error("publish: cannot open a socket for {}: {}", to_string(d), ec.message());
      s.reset();
      continue;
    }
    s->non_blocking(true, ec);
    s->set_option(asio::ip::multicast::hops(static_cast<int>(multicast_ttl_)), ec);
    if (ec) spdlog::warn("publish: multicast TTL {}: {}", multicast_ttl_, ec.message());
  }
}

void Publisher::wait_readable() {
  if (stopped_) return;
  control_.async_wait(udp::socket::wait_read, [this](const boost::system::error_code& ec) {
    if (ec == asio::error::operation_aborted || stopped_) return;
    if (ec) spdlog::debug("publish: wait: {}", ec.message());
    drain();
  });
}

void Publisher::drain(unsigned batches) {
  if (stopped_) return;
  for (std::size_t i = 0; i < control_batch; ++i) {
    rx_iov_[i] = {rx_[i].data(), rx_[i].size()};
    rx_msgs_[i] = {};
    rx_msgs_[i].msg_hdr.msg_name = &rx_from_[i];
    rx_msgs_[i].msg_hdr.msg_namelen = sizeof(sockaddr_storage);
    rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
    rx_msgs_[i].msg_hdr.msg_iovlen = 1;
  }
  const int n = ::recvmmsg(control_.native_handle(), rx_msgs_.data(), control_batch, MSG_DONTWAIT, nullptr);
  if (n <= 0) {
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      spdlog::debug("publish: receive: {}", std::strerror(errno));
    wait_readable();
    return;
  }
  ++counters_.control_batches;
  const auto now = SubscriptionTable::Clock::now();
  for (int i = 0; i < n; ++i) {
    const mmsghdr& m = rx_msgs_[static_cast<std::size_t>(i)];
    udp::endpoint from;
    if (m.msg_hdr.msg_namelen > from.capacity()) continue;
    std::memcpy(from.data(), &rx_from_[static_cast<std::size_t>(i)], m.msg_hdr.msg_namelen);
    from.resize(m.msg_hdr.msg_namelen);
    const std::string reply =
        handler_.handle(from, std::string_view(rx_[static_cast<std::size_t>(i)].data(), m.msg_len), now);
    if (!reply.empty()) send_to(control_, from, reply);
  }
  check_count();
  if (static_cast<unsigned>(n) == control_batch && batches + 1 < control_batches_per_wake) {
    // More may be waiting: let the handlers already due (the device's read) run first.
    ++counters_.control_yields;
    asio::post(io_, [this, batches, alive = std::weak_ptr<int>(alive_)] {
      if (alive.lock()) drain(batches + 1);
    });
  } else {
    pace();
  }
}

void Publisher::pace() {
  pace_timer_.expires_after(control_pace);
  pace_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopped_) drain();
  });
}

void Publisher::tick() {
  if (stopped_) return;
  const std::size_t gone = table_.expire(SubscriptionTable::Clock::now());
  if (gone > 0) spdlog::debug("publish: {} lease(s) expired", gone);
  check_count();
  lease_timer_.expires_after(lease_check_period);
  lease_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) tick();
  });
}

void Publisher::check_count() {
  const StreamSet now = wanted();
  if (now != last_wanted_) {
    last_wanted_ = now;
    if (wanted_changed_) wanted_changed_(now);
  }
  if (table_.size() == last_count_) return;
  last_count_ = table_.size();
  if (subscribers_changed_) subscribers_changed_(last_count_);
}

void Publisher::send_batch(unsigned n) {
  unsigned done = 0;
  while (done < n) {
    const int r = ::sendmmsg(control_.native_handle(), batch_.data() + done, n - done, MSG_DONTWAIT);
    if (r <= 0) {  // the first of them failed (full buffer, unreachable): count it, go on
      ++counters_.send_errors;
      ++done;
      continue;
    }
    counters_.sent += static_cast<unsigned>(r);
    done += static_cast<unsigned>(r);
  }
}

void Publisher::send_to(udp::socket& s, const udp::endpoint& to, std::string_view m) {
  boost::system::error_code ec;
  s.send_to(asio::buffer(m.data(), m.size()), to, 0, ec);
  if (ec) {
    ++counters_.send_errors;
  } else {
    ++counters_.sent;
  }
}

StreamSet Publisher::wanted() const {
  StreamSet w = destinations_.empty() ? StreamSet() : destination_streams_;
  for (const Subscriber& s : table_.subscribers()) w = w | s.streams;
  return w;
}

void Publisher::send(Stream stream, std::string_view message) {
  if (stopped_) return;
  iovec iov{const_cast<char*>(message.data()), message.size()};
  unsigned n = 0;
  table_.for_each(stream, [&](const udp::endpoint& to) {
    mmsghdr& m = batch_[n++];
    m = {};
    m.msg_hdr.msg_name = const_cast<void*>(static_cast<const void*>(to.data()));
    m.msg_hdr.msg_namelen = static_cast<socklen_t>(to.size());
    m.msg_hdr.msg_iov = &iov;
    m.msg_hdr.msg_iovlen = 1;
    if (n == batch_.size()) {
      send_batch(n);
      n = 0;
    }
  });
  if (n > 0) send_batch(n);
  if (!destination_streams_.has(stream)) return;
  for (const udp::endpoint& d : destinations_) {
    std::optional<udp::socket>& s = d.address().is_v4() ? sender_v4_ : sender_v6_;
    if (s) send_to(*s, d, message);
  }
}

namespace {

double unix_now_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace

void Publisher::add_status_facts(StatusFacts& f) const {
  f.pipeline.subscribers = subscribers();
  f.pipeline.published = counters_.sent;
  f.pipeline.send_errors = counters_.send_errors;
  ServiceFacts& s = f.service.emplace();
  s.host_time = unix_now_s();
  const ControlCounters& cc = control_counters();
  s.requests = cc.requests;
  s.request_errors = cc.errors;
  s.errors_suppressed = cc.errors_suppressed;
  s.refused_sources = cc.refused_sources;
  s.refused_rate = cc.refused_rate;
  s.refused_cookie = cc.refused_cookie;
  s.refused_proto = cc.refused_proto;
  s.refused_full = cc.full;
  s.refused_host_full = cc.host_full;
  s.challenges = cc.challenges;
  s.challenges_suppressed = cc.challenges_suppressed;
  s.control_yields = counters_.control_yields;
}

}  // namespace rimu::publish

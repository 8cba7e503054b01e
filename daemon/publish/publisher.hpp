#pragma once
// The publishing endpoint on the I/O thread's io_context: the UDP control socket
// (requests → RequestHandler → replies), the lease timer, and the fan-out of each
// message to the subscribers of its stream and to the static destinations. It is the live
// daemon's MessageSink: the pipeline's output stage sends through it directly.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <sys/socket.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "daemon/message_sink.hpp"
#include "daemon/publish/publish_settings.hpp"
#include "daemon/publish/reply_format.hpp"
#include "daemon/publish/request_handler.hpp"
#include "daemon/publish/subscription_table.hpp"

namespace rimu::publish {

/// Datagrams the control socket handles per read at most (one recvmmsg). When that many
/// were waiting, the next read is posted behind the handlers already due (the device's
/// read among them), up to control_batches_per_wake reads in a row; then, as after a read
/// that found fewer, the socket is read again only after control_pace.
inline constexpr unsigned control_batch = 16;
inline constexpr unsigned control_batches_per_wake = 4;
/// The pause after a wake-up of the control socket that found datagrams. Under a flood the
/// thread then wakes for the control socket about 1 000 times a second, not once per
/// datagram, handles at most 64 datagrams per wake-up (≈ 130 µs) and sleeps between: so
/// the device's read waits at most one batch, and a real-time I/O thread (realtime.priority)
/// cannot be made to spin. A quiet socket's first datagram is answered at once; what comes
/// meanwhile waits in the kernel's buffer (what overflows it is dropped there).
inline constexpr std::chrono::microseconds control_pace{1000};

/// Counts of the fan-out.
struct SendCounters {
  std::uint64_t sent = 0;         ///< datagrams sent (every copy counts)
  std::uint64_t send_errors = 0;  ///< sendto failures (full socket buffer, unreachable)
  std::uint64_t control_batches = 0;  ///< wake-ups of the control socket that handled datagrams
  std::uint64_t control_yields = 0;   ///< reads that found control_batch waiting and yielded
};

class Publisher final : public MessageSink {
 public:
  /// Binds the control socket (throws std::system_error saying which address failed).
  /// Call everything from the io_context's thread.
  Publisher(boost::asio::io_context& io, const PublishSettings& settings, const ReplyFormat& format);
  ~Publisher() override;
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Starts receiving requests and checking leases.
  void start();
  /// Closes the sockets and cancels the timer.
  void stop();

  /// Applies what can change while running: allow-list, max subscribers and leases per
  /// host, destinations, their streams, the error rate, the host request budget and the
  /// multicast TTL. The control address cannot.
  void reconfigure(const PublishSettings& settings);

  /// Sends `message` to every subscriber of `stream` (one sendmmsg() for up to 64 of them)
  /// and, if the destinations carry that stream, to each destination. Never blocks (a full
  /// socket buffer is a send error), never allocates.
  void send(Stream stream, std::string_view message) override;

  /// Called when the subscriber count changes (e.g. for STATUS= and logs).
  void on_subscribers_changed(std::function<void(std::size_t)> fn) { subscribers_changed_ = std::move(fn); }

  /// Whether a message of `stream` would go anywhere (skip formatting it otherwise).
  bool has_receivers(Stream stream) const override { return wanted().has(stream); }
  /// `status`'s part of the receiving end: subscribers, sends, the control socket's
  /// counters and the host time.
  void add_status_facts(StatusFacts& facts) const override;
  /// The streams someone receives: the subscribers' and, when there are destinations,
  /// destination_streams.
  StreamSet wanted() const;
  /// Called with wanted() when it changes (a subscription, a lease running out, a reload),
  /// and once by start(): e.g. to tell the core stage whether to hand on raw samples.
  void on_wanted_changed(std::function<void(StreamSet)> fn) { wanted_changed_ = std::move(fn); }

  std::size_t subscribers() const { return table_.size(); }
  const ControlCounters& control_counters() const { return handler_.counters(); }
  const SendCounters& send_counters() const { return counters_; }
  boost::asio::ip::udp::endpoint local_endpoint() const;

 private:
  void wait_readable();
  /// One read: up to control_batch datagrams (recvmmsg), each handled and answered;
  /// `batches` reads of this wake-up came before it.
  void drain(unsigned batches = 0);
  void pace();
  void tick();
  void open_senders();
  void send_to(boost::asio::ip::udp::socket& s, const boost::asio::ip::udp::endpoint& to, std::string_view m);
  void send_batch(unsigned n);
  void check_count();

  boost::asio::io_context& io_;
  boost::asio::ip::udp::socket control_;
  std::optional<boost::asio::ip::udp::socket> sender_v4_;  ///< to destinations (unbound)
  std::optional<boost::asio::ip::udp::socket> sender_v6_;
  boost::asio::steady_timer lease_timer_;
  boost::asio::steady_timer pace_timer_;  ///< control_pace between wake-ups that found datagrams
  SubscriptionTable table_;
  RequestHandler handler_;
  std::vector<boost::asio::ip::udp::endpoint> destinations_;
  StreamSet destination_streams_;
  unsigned multicast_ttl_ = 1;
  /// control_batch receive buffers, one byte more than a request: longer is too large.
  std::array<std::array<char, max_request_bytes + 1>, control_batch> rx_{};
  std::array<sockaddr_storage, control_batch> rx_from_{};
  std::array<iovec, control_batch> rx_iov_{};
  std::array<mmsghdr, control_batch> rx_msgs_{};
  SendCounters counters_;
  /// One message to many subscribers: one sendmmsg() per 64 of them.
  std::array<mmsghdr, 64> batch_{};
  std::size_t last_count_ = 0;
  std::function<void(std::size_t)> subscribers_changed_;
  std::function<void(StreamSet)> wanted_changed_;
  std::optional<StreamSet> last_wanted_;
  bool stopped_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);  ///< a posted drain() runs only while this lives
};

}  // namespace rimu::publish

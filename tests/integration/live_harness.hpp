#pragma once
// Helpers for the live-daemon integration tests: the real rimud as a background process,
// a TCP server playing an Xbus stream at a chosen rate (the "device"), UDP clients on
// loopback (ports: tests/support/free_port.hpp). Everything is bounded in time.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/background_process.hpp"
#include "tests/support/free_port.hpp"
#include "tests/support/run_process.hpp"

namespace rimu::test {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// How long a test waits for what a stream it played has made (the link_down after the
/// last byte, the last imu message): a bound against hanging, not an expected speed. On a
/// loaded machine, or under ThreadSanitizer, the readers (rimud's and the test's own) fall
/// seconds behind the playback; a wait returns as soon as its event is there.
inline constexpr std::chrono::milliseconds catch_up = 30s;

/// The play rate of a stream faster than real time, for this build: `bytes_per_s`, or a
/// third of it under ThreadSanitizer (RIMU_TSAN_BUILD, tests/CMakeLists.txt), where rimud,
/// rimuctl and the tests' readers run 5-15x slower: there a reader that cannot keep up
/// loses datagrams at its full socket buffer, and a test would measure the machine.
constexpr double paced(double bytes_per_s) {
#ifdef RIMU_TSAN_BUILD
  return bytes_per_s / 3;
#else
  return bytes_per_s;
#endif
}

/// The bytes of a rimu-sim stream (`rimu-sim --set … --out`), cached per argument list (made
/// once per build tree for every test process: tests/support/shared_files.hpp).
const std::string& sim_stream(const std::vector<std::string>& sets);

/// The default test stream: 40 s, 5 s locked then turning (4000 samples, ~217 kB).
const std::string& test_stream();

/// rimud --replay of `bytes` with `config` (may be empty) and `extra` arguments (e.g.
/// "--raw"): every output line as JSON.
std::vector<nlohmann::json> replay(const std::string& bytes, const std::string& config_json,
                                   const std::vector<std::string>& extra = {});

/// A TCP server on 127.0.0.1 that plays `bytes` to each client that connects, at
/// `bytes_per_s`, once go() was called; then closes the connection.
class StreamServer {
 public:
  /// Listens on `port` (0: any free port).
  StreamServer(std::string bytes, double bytes_per_s, std::uint16_t port = 0);
  ~StreamServer();
  StreamServer(const StreamServer&) = delete;
  StreamServer& operator=(const StreamServer&) = delete;

  std::uint16_t port() const { return port_; }
  /// After this many complete playbacks the server stops listening (the daemon's
  /// reconnects are then refused, so the stream is received once).
  void set_max_plays(int n) { max_plays_ = n; }
  /// Lets the next (or the waiting) client's playback start.
  void go() { go_ = true; }
  /// Blocks until a client is connected (false on timeout).
  bool wait_connected(std::chrono::milliseconds timeout) const;
  /// Blocks until one playback has been sent completely (false on timeout).
  bool wait_played(std::chrono::milliseconds timeout, int count = 1) const;
  /// Stops listening and drops the client (the "device" goes away).
  void stop();
  /// Clients served so far.
  int connections() const { return connections_.load(); }

 private:
  void run();

  std::string bytes_;
  double rate_;
  std::uint16_t port_ = 0;
  int listen_fd_ = -1;
  int stop_pipe_[2] = {-1, -1};
  std::atomic<bool> go_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<int> connections_{0};
  std::atomic<int> connected_{0};
  std::atomic<int> played_{0};
  std::atomic<int> max_plays_{1};
  std::thread thread_;
};

/// A UDP socket on 127.0.0.1 (any port, or `port`), with a large receive buffer. Speaks
/// protocol 2: send_to() and request() add the cookie of the last challenge ("" before
/// one) to a subscribe, unsubscribe or status that has no "cookie" key, and request()
/// answers a challenge by sending the request again with its cookie. send_raw_to() sends
/// the bytes as they are (protocol-level tests).
class UdpClient {
 public:
  explicit UdpClient(std::uint16_t port = 0, const char* address = "127.0.0.1");
  ~UdpClient();
  UdpClient(const UdpClient&) = delete;
  UdpClient& operator=(const UdpClient&) = delete;

  std::uint16_t port() const { return port_; }
  void send_to(std::uint16_t port, const std::string& datagram) const;
  void send_raw_to(std::uint16_t port, const std::string& datagram) const;
  /// When `message` is a challenge, keeps its cookie (true). Thread-safe (a Collector
  /// reading this client's socket hands challenges back).
  bool take_challenge(const nlohmann::json& message) const;
  std::string cookie() const;
  /// One datagram within `timeout`, or nullopt.
  std::optional<std::string> receive(std::chrono::milliseconds timeout) const;
  /// The next JSON object datagram for which `wanted` is true (others are skipped), or
  /// nullopt after `timeout`.
  std::optional<nlohmann::json> receive_json(const std::function<bool(const nlohmann::json&)>& wanted,
                                             std::chrono::milliseconds timeout) const;
  /// The next datagram that parses as JSON and has "type" == type (others are skipped).
  std::optional<nlohmann::json> receive_type(const std::string& type, std::chrono::milliseconds timeout) const;
  /// Sends a request and waits for the first reply that is an ack, error, status or
  /// version (answering challenges on the way).
  std::optional<nlohmann::json> request(std::uint16_t port, const std::string& datagram,
                                        std::chrono::milliseconds timeout = 1000ms) const;

 private:
  std::string with_cookie(const std::string& datagram) const;

  int fd_ = -1;
  std::uint16_t port_ = 0;
  mutable std::mutex cookie_mu_;
  mutable std::string cookie_;
};

/// Collects every datagram of a UdpClient on a thread (counts per type, imu seqs, events).
class Collector {
 public:
  explicit Collector(const UdpClient& client);
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  std::size_t count(const std::string& type) const;
  std::vector<nlohmann::json> messages(const std::string& type) const;
  /// The events seen so far, by name.
  std::vector<std::string> event_names() const;
  /// Waits until count(type) ≥ n (false on timeout).
  bool wait_count(const std::string& type, std::size_t n, std::chrono::milliseconds timeout) const;
  /// Waits for an event of that name (returns it).
  std::optional<nlohmann::json> wait_event(const std::string& name, std::chrono::milliseconds timeout) const;
  void stop();

 private:
  void run();
  const UdpClient& client_;
  mutable std::mutex mu_;
  std::map<std::string, std::vector<nlohmann::json>> by_type_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The real rimud in the background with a config written to `dir`.
class Daemon {
 public:
  /// Starts `rimud --config <dir>/rimud.json` with extra environment variables.
  Daemon(const TempDir& dir, const nlohmann::json& config, const std::map<std::string, std::string>& env = {});
  ~Daemon();  ///< SIGKILL if still running
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  pid_t pid() const { return process_->pid(); }
  std::uint16_t control_port() const { return control_port_; }
  const std::string& config_path() const { return config_path_; }
  /// Rewrites the config file (for SIGHUP tests).
  void rewrite_config(const nlohmann::json& config) const;
  void signal(int signo) const;
  /// Waits for the exit; the exit code, or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  bool running();
  /// What it wrote to stderr so far.
  std::string log() const;
  /// Polls `status` on the control port until it answers (the control socket is bound).
  bool wait_ready(std::chrono::milliseconds timeout) const;

 private:
  std::uint16_t control_port_ = 0;
  std::string config_path_;
  std::unique_ptr<BackgroundProcess> process_;
};

/// A config for a daemon reading from a StreamServer on `tcp_port`, continuous mode (one
/// imu message per sample), control on `control_port`. Normal scheduling (realtime.priority 0).
nlohmann::json live_config(std::uint16_t tcp_port, std::uint16_t control_port);

/// `{"cmd":"subscribe","streams":[…],"lease_s":…}`.
std::string subscribe_request(const std::vector<std::string>& streams, double lease_s = 60);

/// The imu messages without host_time (for comparing live with replay).
std::vector<nlohmann::json> without_host_time(std::vector<nlohmann::json> imu);

}  // namespace rimu::test

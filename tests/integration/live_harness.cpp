#include "tests/integration/live_harness.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/support/shared_files.hpp"

namespace rimu::test {

namespace {

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_all(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

}  // namespace

const std::string& sim_stream(const std::vector<std::string>& sets) {
  static std::mutex mu;
  static std::map<std::vector<std::string>, std::string> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(sets);
  if (it != cache.end()) return it->second;
  // Made once per build tree for every test process (shared_files).
  const SharedFiles made = shared_files("live-stream", sets, [&](const std::filesystem::path& d) {
    std::vector<std::string> args;
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    args.push_back("--out");
    args.push_back((d / "s.bin").string());
    const ProcessResult r = run_process(bin("rimu-sim"), args);
    return r.exit_code == 0 ? std::string() : "rimu-sim failed: " + r.err;
  });
  if (!made.error.empty()) throw std::runtime_error(made.error);
  return cache.emplace(sets, read_all((made.dir / "s.bin").string())).first->second;
}

const std::string& test_stream() { return sim_stream({"duration_s=40", "platform.locked_s=5"}); }

std::vector<nlohmann::json> replay(const std::string& bytes, const std::string& config_json,
                                   const std::vector<std::string>& extra) {
  TempDir dir;
  write_all(dir.file("in.bin"), bytes);
  std::vector<std::string> args;
  if (!config_json.empty()) {
    write_all(dir.file("c.json"), config_json);
    args = {"--config", dir.file("c.json")};
  }
  args.push_back("--replay");
  args.push_back(dir.file("in.bin"));
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = run_process(bin("rimud"), args);
  if (r.exit_code != 0) throw std::runtime_error("rimud --replay failed: " + r.err);
  std::vector<nlohmann::json> out;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

// ---- StreamServer -----------------------------------------------------------------------

StreamServer::StreamServer(std::string bytes, double bytes_per_s, std::uint16_t port)
    : bytes_(std::move(bytes)), rate_(bytes_per_s) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = loopback(port);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 4) != 0)
    throw std::runtime_error(std::string("StreamServer: ") + std::strerror(errno));
  port_ = bound_port(listen_fd_);
  if (::pipe(stop_pipe_) != 0) throw std::runtime_error("pipe");
  thread_ = std::thread([this] { run(); });
}

StreamServer::~StreamServer() { stop(); }

void StreamServer::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  const char c = 'x';
  [[maybe_unused]] const ssize_t n = ::write(stop_pipe_[1], &c, 1);
  thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  ::close(stop_pipe_[0]);
  ::close(stop_pipe_[1]);
}

bool StreamServer::wait_connected(std::chrono::milliseconds timeout) const {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (connected_.load() > 0) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool StreamServer::wait_played(std::chrono::milliseconds timeout, int count) const {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (played_.load() >= count) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

void StreamServer::run() {
  while (!stopping_) {
    pollfd p[2] = {{listen_fd_, POLLIN, 0}, {stop_pipe_[0], POLLIN, 0}};
    if (::poll(p, 2, 100) <= 0) continue;
    if (p[1].revents) break;
    const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) continue;
    ++connections_;
    ++connected_;
    while (!go_ && !stopping_) std::this_thread::sleep_for(5ms);
    const auto start = Clock::now();
    std::size_t sent = 0;
    bool ok = true;
    while (ok && sent < bytes_.size() && !stopping_) {
      const std::size_t n = std::min<std::size_t>(1000, bytes_.size() - sent);
      const ssize_t w = ::send(c, bytes_.data() + sent, n, MSG_NOSIGNAL);
      if (w <= 0) {
        ok = false;
        break;
      }
      sent += static_cast<std::size_t>(w);
      const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sent / rate_));
      std::this_thread::sleep_until(due);
    }
    if (sent == bytes_.size()) ++played_;
    if (played_ >= max_plays_) {
      ::close(listen_fd_);  // no more connections: the daemon's retries are refused
      listen_fd_ = -1;
    }
    // Let the daemon read everything before the close.
    for (int i = 0; i < 20 && !stopping_; ++i) std::this_thread::sleep_for(10ms);
    ::close(c);
    --connected_;
    if (listen_fd_ < 0) {
      while (!stopping_) std::this_thread::sleep_for(10ms);
    }
  }
}

// ---- UdpClient --------------------------------------------------------------------------

UdpClient::UdpClient(std::uint16_t port, const char* address) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const int big = 8 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &big, sizeof big);  // as root; else the next line
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  sockaddr_in a = loopback(port);
  ::inet_pton(AF_INET, address, &a.sin_addr);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error(std::string("UdpClient bind: ") + std::strerror(errno));
  port_ = bound_port(fd_);
}

UdpClient::~UdpClient() { ::close(fd_); }

void UdpClient::send_raw_to(std::uint16_t port, const std::string& datagram) const {
  sockaddr_in a = loopback(port);
  ::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
}

std::string UdpClient::with_cookie(const std::string& datagram) const {
  if (datagram.size() > 1024) return datagram;  // too_large stays too large
  nlohmann::json j = nlohmann::json::parse(datagram, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.contains("cookie")) return datagram;
  const auto cmd = j.find("cmd");
  if (cmd == j.end() || !cmd->is_string()) return datagram;
  const std::string c = cmd->get<std::string>();
  if (c != "subscribe" && c != "unsubscribe" && c != "status") return datagram;
  j["cookie"] = cookie();
  return j.dump();
}

bool UdpClient::take_challenge(const nlohmann::json& message) const {
  if (!message.is_object() || message.value("type", "") != "challenge") return false;
  const auto c = message.find("cookie");
  if (c == message.end() || !c->is_string()) return false;
  std::lock_guard<std::mutex> lock(cookie_mu_);
  cookie_ = c->get<std::string>();
  return true;
}

std::string UdpClient::cookie() const {
  std::lock_guard<std::mutex> lock(cookie_mu_);
  return cookie_;
}

void UdpClient::send_to(std::uint16_t port, const std::string& datagram) const { send_raw_to(port, with_cookie(datagram)); }

std::optional<std::string> UdpClient::receive(std::chrono::milliseconds timeout) const {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
  std::string buf(65536, '\0');
  const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
  if (n < 0) return std::nullopt;
  buf.resize(static_cast<std::size_t>(n));
  return buf;
}

std::optional<nlohmann::json> UdpClient::receive_json(const std::function<bool(const nlohmann::json&)>& wanted,
                                                      std::chrono::milliseconds timeout) const {
  const auto end = Clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    const auto d = receive(left);
    if (!d) return std::nullopt;
    const nlohmann::json j = nlohmann::json::parse(*d, nullptr, false);
    if (!j.is_discarded() && j.is_object() && wanted(j)) return j;
  }
}

std::optional<nlohmann::json> UdpClient::receive_type(const std::string& type, std::chrono::milliseconds timeout) const {
  return receive_json([&](const nlohmann::json& j) { return j.value("type", "") == type; }, timeout);
}

std::optional<nlohmann::json> UdpClient::request(std::uint16_t port, const std::string& datagram,
                                                 std::chrono::milliseconds timeout) const {
  send_to(port, datagram);
  return receive_json(
      [&](const nlohmann::json& j) {
        if (take_challenge(j)) {  // prove we receive: the request again, with the cookie
          send_to(port, datagram);
          return false;
        }
        const std::string t = j.value("type", "");
        return t == "ack" || t == "error" || t == "version" || t == "status";
      },
      timeout);
}

// ---- Collector --------------------------------------------------------------------------

Collector::Collector(const UdpClient& client) : client_(client), thread_([this] { run(); }) {}

Collector::~Collector() { stop(); }

void Collector::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Collector::run() {
  while (!stop_) {
    const auto d = client_.receive(50ms);
    if (!d) continue;
    nlohmann::json j = nlohmann::json::parse(*d, nullptr, false);
    if (j.is_discarded() || !j.is_object()) continue;
    client_.take_challenge(j);  // the client's next renewal carries the new cookie
    std::lock_guard<std::mutex> lock(mu_);
    const std::string t = j.value("type", "?");
    by_type_[t].push_back(std::move(j));
  }
}

std::size_t Collector::count(const std::string& type) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = by_type_.find(type);
  return it == by_type_.end() ? 0 : it->second.size();
}

std::vector<nlohmann::json> Collector::messages(const std::string& type) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = by_type_.find(type);
  return it == by_type_.end() ? std::vector<nlohmann::json>{} : it->second;
}

std::vector<std::string> Collector::event_names() const {
  std::vector<std::string> names;
  for (const nlohmann::json& e : messages("event")) names.push_back(e.value("event", ""));
  return names;
}

bool Collector::wait_count(const std::string& type, std::size_t n, std::chrono::milliseconds timeout) const {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (count(type) >= n) return true;
    std::this_thread::sleep_for(10ms);
  }
  return count(type) >= n;
}

std::optional<nlohmann::json> Collector::wait_event(const std::string& name, std::chrono::milliseconds timeout) const {
  const auto end = Clock::now() + timeout;
  for (;;) {
    for (const nlohmann::json& e : messages("event"))
      if (e.value("event", "") == name) return e;
    if (Clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(10ms);
  }
}

// ---- Daemon -----------------------------------------------------------------------------

Daemon::Daemon(const TempDir& dir, const nlohmann::json& config, const std::map<std::string, std::string>& env) {
  config_path_ = dir.file("rimud.json");
  rewrite_config(config);
  const std::string ctl = config.value(nlohmann::json::json_pointer("/publish/control"), std::string("127.0.0.1:47830"));
  control_port_ = static_cast<std::uint16_t>(std::stoi(ctl.substr(ctl.rfind(':') + 1)));
  // The test runner may have these; the daemon must not inherit them unless asked.
  EnvChanges changes = {{"NOTIFY_SOCKET", std::nullopt}, {"WATCHDOG_USEC", std::nullopt}};
  for (const auto& [k, v] : env) changes[k] = v;
  process_ = std::make_unique<BackgroundProcess>(bin("rimud"), std::vector<std::string>{"--config", config_path_},
                                                 dir.file("rimud.log"), changes);
}

Daemon::~Daemon() = default;  // BackgroundProcess: SIGKILL and reap if still running

void Daemon::rewrite_config(const nlohmann::json& config) const { write_all(config_path_, config.dump(2)); }

void Daemon::signal(int signo) const { process_->signal(signo); }

std::optional<int> Daemon::wait(std::chrono::milliseconds timeout) { return process_->wait(timeout); }

bool Daemon::running() { return process_->running(); }

std::string Daemon::log() const { return process_->log(); }

bool Daemon::wait_ready(std::chrono::milliseconds timeout) const {
  UdpClient c;
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (c.request(control_port_, R"({"cmd":"version"})", 100ms)) return true;
  }
  return false;
}

// ---- configs ----------------------------------------------------------------------------

nlohmann::json live_config(std::uint16_t tcp_port, std::uint16_t control_port) {
  return {
      {"device",
       {{"transport", "tcp"},
        {"tcp", {{"host", "127.0.0.1"}, {"port", tcp_port}}},
        {"configure", false},
        {"backoff_initial_s", 0.1},
        {"backoff_max_s", 0.3}}},
      {"rm", {{"mode", "continuous"}}},
      // Every test client is on 127.0.0.1, one host to rimud: the per-host limits are
      // raised here and tested with their defaults in live_protocol_test.cpp.
      {"publish",
       {{"control", "127.0.0.1:" + std::to_string(control_port)},
        {"status_period_s", 0.5},
        {"max_leases_per_host", 32},
        {"host_request_rate_per_s", 1000}}},
      // Normal scheduling: as root rimud's I/O thread would take SCHED_FIFO 10 (the
      // default) and, busy with a fast stream (under TSan most of a core), starve the
      // test's own readers on this machine until their socket buffers overflow. The
      // priority itself is checked under systemd (tests/integration/systemd/checks.sh).
      {"realtime", {{"priority", 0}}},
      {"log", {{"level", "debug"}}},
  };
}

std::string subscribe_request(const std::vector<std::string>& streams, double lease_s) {
  return nlohmann::json{{"cmd", "subscribe"}, {"streams", streams}, {"lease_s", lease_s}}.dump();
}

std::vector<nlohmann::json> without_host_time(std::vector<nlohmann::json> imu) {
  for (nlohmann::json& j : imu) j.erase("host_time");
  return imu;
}

}  // namespace rimu::test

#include "tools/rimu-sim/live_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "daemon/exit_status.hpp"
#include "tools/rimu-sim/file_player.hpp"
#include "tools/rimu-sim/pty_endpoint.hpp"
#include "tools/rimu-sim/realtime_player.hpp"
#include "tools/rimu-sim/tcp_endpoint.hpp"
#include "tools/rimu-sim/truth_writer.hpp"
#include "tools/rimu-sim/write_log.hpp"

namespace rimu::sim {
namespace {

volatile std::sig_atomic_t stop_requested = 0;

extern "C" void on_stop_signal(int) { stop_requested = 1; }

/// Blocks SIGTERM/SIGINT (they are taken only inside ppoll) and installs their handler;
/// `wait_mask` gets the mask to wait with.
void install_signals(sigset_t& wait_mask) {
  struct sigaction sa{};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGINT);
  ::sigprocmask(SIG_BLOCK, &block, &wait_mask);
  sigdelset(&wait_mask, SIGTERM);
  sigdelset(&wait_mask, SIGINT);
}

/// Writes the port number to `path` atomically (a reader never sees a partial file).
bool write_port_file(const std::string& path, unsigned port) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return false;
  const bool ok = std::fprintf(f, "%u\n", port) > 0;
  if (std::fclose(f) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr && f != stdout) std::fclose(f);
  }
};

}  // namespace

int run_live(const CommandLine& cl, const SimOptions& options, const nlohmann::json& effective_config) {
  sigset_t wait_mask;
  install_signals(wait_mask);

  std::string error;
  std::unique_ptr<Endpoint> endpoint;
  if (cl.pty) {
    std::unique_ptr<PtyEndpoint> pty = PtyEndpoint::create(*cl.pty, error);
    if (pty) std::fprintf(stderr, "rimu-sim: %s\n", pty->describe().c_str());
    endpoint = std::move(pty);
  } else {
    std::unique_ptr<TcpEndpoint> tcp = TcpEndpoint::create(*cl.tcp, error);
    if (tcp) {
      std::fprintf(stderr, "rimu-sim: listening on %s\n", tcp->describe().c_str());
      if (cl.port_file && !write_port_file(*cl.port_file, tcp->port())) {
        std::fprintf(stderr, "rimu-sim: cannot write %s\n", cl.port_file->c_str());
        return EX_CANTCREAT;
      }
    }
    endpoint = std::move(tcp);
  }
  if (!endpoint) {
    std::fprintf(stderr, "rimu-sim: %s\n", error.c_str());
    return EX_OSERR;
  }

  if (cl.play) return play_file(cl, options, *endpoint, stop_requested, wait_mask);

  std::unique_ptr<std::FILE, FileCloser> truth_file;
  if (cl.truth) {
    truth_file.reset(*cl.truth == "-" ? stdout : std::fopen(cl.truth->c_str(), "wb"));
    if (!truth_file) {
      std::fprintf(stderr, "rimu-sim: cannot create %s\n", cl.truth->c_str());
      return EX_CANTCREAT;
    }
  }

  PlayOptions play;
  play.speed = cl.speed;
  play.loop = cl.loop;
  play.baud = cl.baud;
  play.wake_window_s = cl.wake_window_s;
  RealtimePlayer player(options, *endpoint, play);
  std::unique_ptr<TruthWriter> truth;
  if (truth_file) {
    truth = std::make_unique<TruthWriter>(truth_file.get(), player.simulator(), effective_config);
    player.set_truth(truth.get());
  }
  std::unique_ptr<WriteLog> write_log;
  if (cl.write_log) {
    write_log = std::make_unique<WriteLog>(*cl.write_log);
    if (!write_log->ok()) {
      std::fprintf(stderr, "rimu-sim: cannot create %s\n", cl.write_log->c_str());
      return EX_CANTCREAT;
    }
    player.set_write_log(write_log.get());
  }
  const bool ok = player.run(stop_requested, wait_mask);
  const PlayStats& s = player.stats();
  std::fprintf(stderr,
               "rimu-sim: %s after %llu samples: %llu MTData2 packets, %llu sent, %llu dropped (reader not "
               "reading), %llu unsent (no reader); %llu edges sent, %llu lost; %llu readers, %llu requests; %llu frames garbled (line rate mismatch)\n",
               stop_requested != 0 ? "stopped" : "stream ended", static_cast<unsigned long long>(s.samples),
               static_cast<unsigned long long>(s.packets), static_cast<unsigned long long>(s.sent),
               static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.unsent),
               static_cast<unsigned long long>(s.edges_sent), static_cast<unsigned long long>(s.edges_lost),
               static_cast<unsigned long long>(s.connections), static_cast<unsigned long long>(s.requests),
               static_cast<unsigned long long>(s.garbled));
  if (!ok) {
    std::fprintf(stderr, "rimu-sim: truth or write-log write error\n");
    return EX_IOERR;
  }
  return 0;
}

}  // namespace rimu::sim

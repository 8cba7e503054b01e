#include "daemon/live_daemon.hpp"

#include "daemon/calibration_store.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <system_error>
#include <thread>

#include "daemon/device_link.hpp"
#include "daemon/exit_status.hpp"
#include "daemon/live_summary.hpp"
#include "daemon/log_setup.hpp"
#include "daemon/metrics/metrics_server.hpp"
#include "daemon/pipeline/pipeline.hpp"
#include "daemon/publish/host_port.hpp"
#include "daemon/publish/publisher.hpp"
#include "daemon/record/recorder.hpp"
#include "daemon/reload_plan.hpp"
#include "daemon/reply_format_json.hpp"
#include "daemon/service/realtime.hpp"
#include "daemon/service/sd_notify.hpp"
#include "daemon/service/watchdog.hpp"
#include "drivers/hotplug/hotplug_watcher.hpp"

namespace rimu {

namespace asio = boost::asio;

namespace {

constexpr std::size_t record_queue_chunks = 256;  // 1 MiB

}  // namespace

struct LiveDaemon::Impl {
  Impl(const config::DaemonConfig& c, std::string p, service::SignalFd& s)
      : cfg(c), path(std::move(p)), signals(s), notifier(service::SdNotifier::from_environment()) {}

  int run();

  // ---- the I/O thread -----------------------------------------------------------------
  void run_io();
  void stop_io();
  void overflow_tick();

  // ---- main thread --------------------------------------------------------------------
  void watch_signals();
  void begin_stop();
  void shutdown();
  void reload();
  void watchdog_tick();
  void status_tick();
  void start_hotplug();
  int start_metrics(const publish::PublishSettings& settings);

  config::DaemonConfig cfg;
  const std::string path;
  service::SignalFd& signals;

  pipeline::PipelineStats stats;
  LiveSummary summary;

  // main thread
  asio::io_context main_io;
  service::SdNotifier notifier;
  asio::posix::stream_descriptor signal_desc{main_io};
  asio::steady_timer watchdog_timer{main_io};
  asio::steady_timer status_timer{main_io};
  std::optional<service::WatchdogGate> watchdog;
  std::uint64_t watchdog_samples = 0;
  std::string last_status;
  int exit_code = EX_OK;
  bool stopping = false;
  std::unique_ptr<hotplug::HotplugWatcher> hotplug;

  std::unique_ptr<record::Recorder> recorder;

  // The I/O thread: DeviceLink (the transport) → Pipeline (input, core, output stages) →
  // Publisher (the MessageSink), each stage calling the next.
  asio::io_context io;
  CalibrationStore calibration{resolve_state_directory(cfg.state)};
  CalibrationSaver calibration_saver{calibration, [](const std::string& err) {
                                       spdlog::warn("state: {} (learned constants not saved)", err);
                                     }};
  std::unique_ptr<JsonReplyFormat> reply_format;
  std::unique_ptr<publish::Publisher> publisher;
  std::unique_ptr<pipeline::Pipeline> pipeline;
  std::unique_ptr<DeviceLink> link;
  /// publish.metrics, on the main thread: a `status` snapshot from the I/O thread a scrape.
  std::unique_ptr<metrics::MetricsServer> metrics;
  asio::steady_timer overflow_timer{io};
  std::thread io_thread;
};

// ---- start and stop ---------------------------------------------------------------------

int LiveDaemon::Impl::run() {
  const Expected<publish::PublishSettings> published = publish::PublishSettings::from_options(cfg.publish);
  if (!published) {
    spdlog::error("{}: {}", path, published.error().text());
    return EX_CONFIG;
  }
  const publish::PublishSettings& settings = *published;
  reply_format = std::make_unique<JsonReplyFormat>([this] { return pipeline ? pipeline->status_text() : std::string(); });
  try {
    publisher = std::make_unique<publish::Publisher>(io, settings, *reply_format);
  } catch (const std::system_error& e) {
    spdlog::error("{} — is another rimud running? check publish.control", e.what());
    return EX_OSERR;
  }
  if (const int bad = start_metrics(settings); bad != EX_OK) return bad;

  if (!cfg.record.directory.empty()) {
    record::RotatingFileOptions f;
    f.directory = cfg.record.directory;
    f.rotate_bytes = static_cast<std::uint64_t>(cfg.record.rotate_mb * 1024.0 * 1024.0);
    f.max_files = cfg.record.max_files;
    recorder = std::make_unique<record::Recorder>(std::move(f), record_queue_chunks, stats);
  }

  // Learned installation constants (state directory): reported once, used from the start.
  std::string report;
  const std::optional<InstallationCalibration> saved = calibration.load(cfg.rm.magnets, report);
  if (!report.empty()) {
    if (saved) spdlog::info("{}", report);
    else spdlog::warn("{}", report);
  } else if (calibration.enabled()) {
    spdlog::info("state {}: no saved installation constants yet", calibration.directory());
  }
  pipeline::PipelineOptions po;
  po.input.stream = cfg.stream;
  po.input.host_edges = cfg.reed.source != config::ReedSource::bridge;
  po.rm = cfg.rm;
  pipeline = std::make_unique<pipeline::Pipeline>(po, *publisher, stats, summary, recorder.get(), saved ? &*saved : nullptr,
                                                  &calibration_saver);
  Expected<std::unique_ptr<DeviceLink>> opened = DeviceLink::open(io, cfg, *pipeline, [this](const std::string& reason) {
    asio::post(main_io, [this, reason] {
      spdlog::error("device unavailable, device.retries ({}) exhausted: {}", cfg.device.backoff.max_retries.value_or(0), reason);
      exit_code = EX_UNAVAILABLE;
      begin_stop();
    });
  });
  if (!opened) {
    spdlog::error("{}: {}", path, opened.error().text());  // the pointer names the key
    return EX_CONFIG;
  }
  link = std::move(*opened);
  pipeline->describe_link(link->description());
  // imu_raw costs a formatted message a sample: handed on only while wanted.
  publisher->on_wanted_changed([this](publish::StreamSet w) { pipeline->set_raw_wanted(w.has(publish::Stream::imu_raw)); });
  publisher->on_subscribers_changed([this](std::size_t n) {
    summary.subscribers.store(n, std::memory_order_relaxed);
    spdlog::info("{} subscriber{}", n, n == 1 ? "" : "s");
  });

  spdlog::info("rimud {} starting: device {}, control {}, reed {}, rm {}{}", RIMU_VERSION, link->description(),
               publish::to_string(publisher->local_endpoint()), config::to_string(cfg.reed.source),
               to_string(cfg.rm.mode), cfg.record.directory.empty() ? "" : ", recording to " + cfg.record.directory);

  io_thread = std::thread([this] { run_io(); });
  start_hotplug();

  watch_signals();
  if (const auto interval = service::watchdog_interval_from_environment()) {
    watchdog.emplace(*interval);
    spdlog::info("systemd watchdog every {} ms (pinged only while data flows)", interval->count() / 1000);
    watchdog_tick();
  }
  notifier.ready(summary.describe());
  status_tick();
  main_io.run();
  shutdown();
  spdlog::info("stopped (exit {})", exit_code);
  return exit_code;
}

int LiveDaemon::Impl::start_metrics(const publish::PublishSettings& settings) {
  if (cfg.publish.metrics.empty()) return EX_OK;
  metrics::MetricsServerOptions o;
  o.allow = settings.allow;
  const Expected<asio::ip::tcp::endpoint> listen = metrics::metrics_endpoint(cfg.publish.metrics);
  if (!listen) {
    spdlog::error("{}: {}", path, listen.error().text());
    return EX_CONFIG;
  }
  o.listen = *listen;
  try {
    // The status text is made on the I/O thread (as for a `status` request), the page here.
    metrics = std::make_unique<metrics::MetricsServer>(main_io, std::move(o), [this](auto done) {
      asio::post(io, [this, done = std::move(done)]() mutable {
        std::string status = pipeline ? pipeline->status_text() : std::string();
        asio::post(main_io, [done = std::move(done), status = std::move(status)]() mutable { done(std::move(status)); });
      });
    });
  } catch (const std::system_error& e) {
    spdlog::error("{} — check publish.metrics", e.what());
    return EX_OSERR;
  }
  metrics->start();
  spdlog::info("metrics: GET http://{}/metrics", cfg.publish.metrics);
  return EX_OK;
}

void LiveDaemon::Impl::start_hotplug() {
  if (!cfg.device.usb_hotplug || cfg.device.link.kind != transport::TransportKind::serial) return;
  hotplug::HotplugOptions o;
  const Expected<hotplug::UsbId> watched = hotplug::parse_usb_id(cfg.device.usb_id);
  if (!watched) {
    spdlog::warn("/device/usb_id: {} — USB hotplug off", watched.error().message);  // validate() rejects it first
    return;
  }
  o.ids = {*watched};
  hotplug::HotplugCallbacks cb;
  cb.on_arrival = [this](const hotplug::UsbId& id) {
    spdlog::info("USB device {} arrived: reconnecting now", hotplug::to_string(id));
    link->reconnect_now();
  };
  hotplug = std::make_unique<hotplug::HotplugWatcher>(std::move(o), std::move(cb));
}

void LiveDaemon::Impl::begin_stop() {
  if (stopping) return;
  stopping = true;
  spdlog::info("stopping");
  notifier.stopping();
  main_io.stop();
}

void LiveDaemon::Impl::shutdown() {
  if (hotplug) hotplug->stop();
  // 1. No more input: close the link; the engine finishes, its last outputs are published.
  if (io_thread.joinable()) {
    asio::post(io, [this] { stop_io(); });
    io_thread.join();
  }
  // 2. The recording is complete: flush, fsync, close.
  if (recorder) recorder->stop();
  if (signal_desc.is_open()) signal_desc.release();  // the fd is SignalFd's
}

// ---- the I/O thread ---------------------------------------------------------------------
// One thread runs the whole way of a sample: the link's read handler → the Pipeline's
// InputStage → CoreStage → OutputStage → Publisher, plus the control socket, the leases and
// the overflow check. A frame costs it one wake-up and no hand-over (docs/live-path.md has what the
// earlier I/O, core and publisher threads cost). Nothing on it blocks: UDP sends do not
// wait, the recorder has its own thread, the learned constants are a small file.

void LiveDaemon::Impl::run_io() {
  service::RealtimeOptions rt;
  rt.fifo_priority = cfg.realtime.priority;
  rt.cpus = cfg.realtime.cpus;
  rt.lock_memory = cfg.realtime.mlockall;
  if (rt.fifo_priority > 0 || !rt.cpus.empty() || rt.lock_memory) {
    const service::RealtimeReport r = service::apply_realtime(rt);
    for (const std::string& a : r.applied) spdlog::info("I/O thread: {}", a);
    for (const std::string& e : r.errors) spdlog::warn("I/O thread: {}; it runs on without it", e);
  }
  auto guard = asio::make_work_guard(io);
  publisher->start();
  overflow_tick();
  link->start();
  io.run();
}

void LiveDaemon::Impl::stop_io() {
  link->stop();
  pipeline->finish();
  overflow_timer.cancel();
  publisher->stop();
  io.stop();
}

void LiveDaemon::Impl::overflow_tick() {
  pipeline->check_overflow();
  overflow_timer.expires_after(std::chrono::seconds(1));
  overflow_timer.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) overflow_tick();
  });
}

// ---- the main thread --------------------------------------------------------------------

void LiveDaemon::Impl::watch_signals() {
  if (!signal_desc.is_open()) signal_desc.assign(signals.fd());
  signal_desc.async_wait(asio::posix::stream_descriptor::wait_read, [this](const boost::system::error_code& ec) {
    if (ec) return;
    while (const std::optional<int> s = signals.read()) {
      const auto what = service::classify(*s);
      if (what == service::ServiceSignal::stop) {
        spdlog::info("signal {}: stopping", *s);
        begin_stop();
        return;
      }
      if (what == service::ServiceSignal::reload) reload();
    }
    watch_signals();
  });
}

void LiveDaemon::Impl::reload() {
  notifier.reloading();
  spdlog::info("SIGHUP: re-reading {}", path);
  const auto failed = [this](const std::string& why) {
    spdlog::error("reload failed, keeping the running config: {}", why);
    asio::post(io, [this, why] { pipeline->daemon_event("reload_failed", why); });
    notifier.ready(summary.describe());
  };
  config::DaemonConfig next;
  try {
    next = config::load_daemon_config_file(path);
  } catch (const std::exception& e) {
    failed(e.what());
    return;
  }
  const Expected<ReloadPlan> planned = plan_reload(cfg, next);
  if (!planned) {
    failed(planned.error().text());
    return;
  }
  const ReloadPlan& plan = *planned;
  // Everything is validated: apply the live settings on the I/O thread.
  const std::string applied = join_pointers(plan.applied);
  const std::string restart = plan.restart_needed.empty() ? std::string() : join_pointers(plan.restart_needed);
  asio::post(io, [this, settings = plan.publish, applied, restart] {
    publisher->reconfigure(settings);
    pipeline->daemon_event("config_reloaded", "applied: " + applied);
    if (!restart.empty()) pipeline->daemon_event("reload_needs_restart", restart + ": restart rimud to apply");
    link->set_status_period(settings.status_period_s);
  });
  if (metrics) metrics->set_allow(plan.publish.allow);
  if (plan.log_level_changed) set_log_level(plan.next_running.log.level);
  cfg = plan.next_running;
  spdlog::info("reloaded: applied {}", applied);
  if (!restart.empty()) spdlog::warn("reload: {} changed, but need a restart: not applied", restart);
  notifier.ready(summary.describe());
}

void LiveDaemon::Impl::watchdog_tick() {
  const auto now = std::chrono::steady_clock::now();
  const std::uint64_t n = pipeline::PipelineStats::get(stats.samples_in);
  if (n != watchdog_samples) {
    watchdog_samples = n;
    watchdog->data_seen(now);
  }
  if (watchdog->should_ping(now)) notifier.watchdog();
  watchdog_timer.expires_after(watchdog->poll_period());
  watchdog_timer.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) watchdog_tick();
  });
}

void LiveDaemon::Impl::status_tick() {
  const std::string s = summary.describe();
  if (s != last_status) {
    notifier.status(s);
    last_status = s;
  }
  status_timer.expires_after(std::chrono::seconds(1));
  status_timer.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) status_tick();
  });
}

// ---- LiveDaemon -------------------------------------------------------------------------

LiveDaemon::LiveDaemon(const config::DaemonConfig& config, std::string config_path, service::SignalFd& signals)
    : impl_(std::make_unique<Impl>(config, std::move(config_path), signals)) {}

LiveDaemon::~LiveDaemon() = default;

int LiveDaemon::run() { return impl_->run(); }

}  // namespace rimu

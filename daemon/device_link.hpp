#pragma once
// The live daemon's transport, on the I/O thread: the Reconnector keeping the link up (capped
// backoff, reconnect_now on USB arrival, give-up after bounded retries), the MTi config
// handshake (drivers/session DeviceSession, device.configure) on each new link, the
// host-timed reed source (its thread's edges posted to the I/O io_context), and the timer
// that asks the pipeline for `status` every publish.status_period_s. Its read handler
// hands the bytes to the pipeline's input stage.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "config/daemon_config.hpp"
#include "core/expected.hpp"
#include "daemon/line_rate.hpp"
#include "daemon/pipeline/pipeline.hpp"
#include "drivers/reed/gpio_reed_source.hpp"
#include "drivers/reed/modem_reed_source.hpp"
#include "drivers/session/device_session.hpp"
#include "drivers/transport/reconnector.hpp"
#include "drivers/transport/serial_transport.hpp"

namespace rimu {

class DeviceLink {
 public:
  /// `on_give_up(reason)` runs on the I/O thread when bounded retries are exhausted.
  /// The Error of unusable device options (pointer "/device/…", the key in the file's
  /// terms).
  static Expected<std::unique_ptr<DeviceLink>> open(boost::asio::io_context& io, const config::DaemonConfig& config,
                                                    pipeline::Pipeline& pipeline,
                                                    std::function<void(const std::string&)> on_give_up);
  ~DeviceLink();
  DeviceLink(const DeviceLink&) = delete;
  DeviceLink& operator=(const DeviceLink&) = delete;

  /// Opens the link, starts the reed source and the counters timer (I/O thread).
  void start();
  /// Closes everything; no callback after it returns (I/O thread).
  void stop();
  /// The device re-appeared (any thread).
  void reconnect_now();
  /// Period of the counters / status (I/O thread).
  void set_status_period(double seconds);

  /// The link's description ("tcp:127.0.0.1:4001").
  std::string description() const;

 private:
  /// `config.device` valid (open() checks it).
  DeviceLink(boost::asio::io_context& io, const config::DaemonConfig& config, pipeline::Pipeline& pipeline,
             std::function<void(const std::string&)> on_give_up);
  void on_up(transport::Transport& t);
  void on_data(std::span<const std::byte> data);
  void on_down(const std::string& reason);
  void session_done(const session::SessionResult& r, std::span<const std::byte> rest);
  void start_reed_source();
  void tick();

  boost::asio::io_context& io_;
  config::DaemonConfig config_;
  pipeline::Pipeline& pipeline_;
  std::function<void(const std::string&)> on_give_up_;
  std::unique_ptr<transport::Reconnector> reconnector_;
  transport::SerialOpener* serial_opener_ = nullptr;  ///< owned by reconnector_ (serial links)
  LineRate line_rate_;
  session::SessionOptions session_options_;
  std::unique_ptr<session::DeviceSession> session_;  ///< while configuring (device.configure)
  bool configuring_ = false;
  boost::asio::steady_timer timer_;
  double status_period_s_;
  std::unique_ptr<reed::GpioReedSource> gpio_;
  std::unique_ptr<reed::ModemReedSource> modem_;
  bool stopped_ = false;
};

}  // namespace rimu

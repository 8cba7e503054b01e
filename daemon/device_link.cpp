#include "daemon/device_link.hpp"

#include <boost/asio/post.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "drivers/transport/transport_options.hpp"

namespace rimu {

namespace asio = boost::asio;

namespace {

transport::ReconnectOptions reconnect_options(const config::DeviceOptions& d) {
  transport::ReconnectOptions o;
  o.backoff = d.backoff;
  return o;
}

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::unique_ptr<transport::Opener> make_link_opener(asio::io_context& io, const transport::TransportOptions& link,
                                                    transport::SerialOpener*& serial) {
  if (link.kind != transport::TransportKind::serial) return transport::make_opener(io, link);
  auto opener = std::make_unique<transport::SerialOpener>(io, link.serial);
  serial = opener.get();
  return opener;
}

}  // namespace

// ---- DeviceLink ----------------------------------------------------------------------

Expected<std::unique_ptr<DeviceLink>> DeviceLink::open(asio::io_context& io, const config::DaemonConfig& config,
                                                       pipeline::Pipeline& pipeline,
                                                       std::function<void(const std::string&)> on_give_up) {
  // The config loader ran the same check (DeviceOptions::validate): this only guards a
  // DaemonConfig built in code.
  if (const Expected<void> ok = config.device.validate(); !ok) {
    Error e = ok.error();
    e.pointer = config::config_pointer(config, e, "/device");
    return e;
  }
  return std::unique_ptr<DeviceLink>(new DeviceLink(io, config, pipeline, std::move(on_give_up)));
}

DeviceLink::DeviceLink(asio::io_context& io, const config::DaemonConfig& config, pipeline::Pipeline& pipeline,
                       std::function<void(const std::string&)> on_give_up)
    : io_(io),
      config_(config),
      pipeline_(pipeline),
      on_give_up_(std::move(on_give_up)),
      line_rate_(config.device.link.serial.baud, config.device.session.set_baud,
                 config.device.link.kind == transport::TransportKind::serial),
      timer_(io),
      status_period_s_(config.publish.status_period_s) {
  transport::LinkCallbacks cb;
  cb.on_up = [this](transport::Transport& t) { on_up(t); };
  cb.on_down = [this](const std::string& reason) { on_down(reason); };
  cb.on_data = [this](std::span<const std::byte> data) { on_data(data); };
  cb.on_give_up = [this](const std::string& reason) {
    if (on_give_up_) on_give_up_(reason);
  };
  reconnector_ = std::make_unique<transport::Reconnector>(
      io_, make_link_opener(io_, config_.device.link, serial_opener_), reconnect_options(config_.device), std::move(cb));
  const config::DeviceOptions& d = config_.device;
  // What the file does not hold is derived here: the output from the rates (validated
  // by open()), the line rate and the baud switch from the link (LineRate).
  session_options_ = d.session;
  if (d.session.configure) session_options_.output = session::output_settings(d.output_rate_hz, d.high_rate, d.high_rate_hz, d.inertial);
  session_options_.line_baud = line_rate_.line_baud();
  session_options_.set_baud = line_rate_.set_baud();
  if (d.session.configure && d.session.set_baud != 0 && serial_opener_ == nullptr) {
    spdlog::warn("device.set_baud {} ignored: a {} link has no line rate rimud could switch (set it on the bridge)",
                 d.session.set_baud, transport::to_string(d.link.kind));
  }
}

DeviceLink::~DeviceLink() { stop(); }

std::string DeviceLink::description() const { return reconnector_->description(); }

void DeviceLink::start() {
  start_reed_source();
  reconnector_->start();
  tick();
}

void DeviceLink::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (gpio_) gpio_->stop();
  if (modem_) modem_->stop();
  if (session_) session_->cancel();
  reconnector_->stop();
  timer_.cancel();
}

void DeviceLink::reconnect_now() { reconnector_->reconnect_now(); }

void DeviceLink::set_status_period(double seconds) {
  status_period_s_ = seconds;
  timer_.cancel();  // tick() re-arms with the new period
}

void DeviceLink::on_up(transport::Transport& t) {
  pipeline_.link_up(t.description());
  session_.reset();
  if (!config_.device.session.configure) return;  // passive: the device must already stream
  configuring_ = true;
  session_options_.line_baud = line_rate_.line_baud();
  session_options_.set_baud = line_rate_.set_baud();
  pipeline_.link_note(pipeline::LinkChange::configuring, "MTi config handshake: " + session::describe(session_options_.output));
  session_ = std::make_unique<session::DeviceSession>(io_, t, session_options_);
  session_->start([this](const session::SessionResult& r, std::span<const std::byte> rest) { session_done(r, rest); },
                  session::DeviceSession::Reads::fed);
}

void DeviceLink::session_done(const session::SessionResult& r, std::span<const std::byte> rest) {
  configuring_ = false;
  switch (r.outcome) {
    case session::Outcome::measuring:
    case session::Outcome::passive: {
      pipeline::LinkNote note;
      note.change = pipeline::LinkChange::configured;
      note.text = r.device.summary();
      note.device_id = r.device.device_id_hex();
      note.product_code = r.device.product_code;
      note.firmware = r.device.firmware_text();
      spdlog::info("device configured: {}", r.device.summary());
      line_rate_.measuring();
      pipeline_.link_note(note);
      on_data(rest);  // the bytes after the last reply belong to the stream
      break;
    }
    case session::Outcome::reopen_needed: {
      std::string why;
      if (!line_rate_.switched(r.reopen_baud, why) || serial_opener_ == nullptr) {
        spdlog::error("{}", why);
        pipeline_.link_note(pipeline::LinkChange::configure_failed, why);
        reconnector_->link_failed(why);
        break;
      }
      serial_opener_->set_baud(line_rate_.line_baud());
      why = "the device switched to " + std::to_string(r.reopen_baud) +
            " baud (device.set_baud): reopening the line at that rate";
      spdlog::info("{}", why);
      pipeline_.link_note(pipeline::LinkChange::configuring, why);
      reconnector_->link_failed(why);  // down, then up at the new rate after backoff_initial_s
      break;
    }
    case session::Outcome::failed:
    case session::Outcome::running: {
      const std::string why = r.error ? r.error->message : std::string("config handshake failed");
      pipeline_.link_note(pipeline::LinkChange::configure_failed, why);
      if (r.error) {
        const std::string change = line_rate_.failed(*r.error);
        if (!change.empty()) spdlog::warn("{}", change);
        if (serial_opener_ != nullptr) serial_opener_->set_baud(line_rate_.line_baud());
      }
      reconnector_->link_failed("config handshake failed: " + why);
      break;
    }
  }
}

void DeviceLink::on_data(std::span<const std::byte> data) {
  if (session_ && session_->running()) {
    session_->feed(data);  // may end the session and pass the rest on (session_done)
    return;
  }
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  pipeline_.input().feed(bytes, pipeline::ArrivalTime::now());
}

void DeviceLink::on_down(const std::string& reason) {
  if (session_) session_->cancel();
  configuring_ = false;
  pipeline_.link_down(reason);
}

void DeviceLink::start_reed_source() {
  const config::ReedSourceOptions& r = config_.reed;
  if (r.source == config::ReedSource::bridge) return;
  reed::ReedCallbacks cb;
  // On the source's thread: the edge goes to the I/O thread through its io_context.
  cb.on_edge = [this](const reed::HostEdge& e) {
    asio::post(io_, [this, e] {
      if (!stopped_) pipeline_.host_edge(e);
    });
  };
  cb.on_error = [](const std::string& reason) { spdlog::error("reed source stopped: {}", reason); };
  try {
    if (r.source == config::ReedSource::gpio) {
      gpio_ = std::make_unique<reed::GpioReedSource>(r.gpio, std::move(cb));
    } else {
      modem_ = std::make_unique<reed::ModemReedSource>(r.modem, std::move(cb));
    }
  } catch (const std::exception& e) {
    spdlog::error("reed source {}: {} — running without reed edges (no rotation compensation)",
                  config::to_string(r.source), e.what());
    return;
  }
}

void DeviceLink::tick() {
  if (stopped_) return;
  pipeline_.status(mono_s(), configuring_);
  timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(status_period_s_)));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec == asio::error::operation_aborted && !stopped_) {
      tick();  // the period changed
      return;
    }
    if (!ec) tick();
  });
}

}  // namespace rimu

#pragma once
// rimud's config file (INTERFACES.md "Config"): every section and its defaults. Sections
// owned by core/ and drivers/ are their own option structs; the daemon-only sections
// (publish, record, log, realtime) are defined here. Each section has one JSON description
// (config/daemon_config.cpp, over config/schema.hpp) that both reads and writes it, and
// holds every key's range; what a value means beyond its type and range (rules across
// fields, address syntax, the MTi's baud table) is the struct's own validate().
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/stream_names.hpp"
#include "core/expected.hpp"
#include "core/rm/rm_options.hpp"
#include "drivers/reed/gpio_line_request.hpp"
#include "drivers/reed/modem_line.hpp"
#include "drivers/session/session_options.hpp"
#include "drivers/transport/backoff.hpp"
#include "drivers/transport/transport_options.hpp"
#include "drivers/xbus/increments.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::config {

/// `device`: the link and what rimud does with the MTi-1 on connect.
struct DeviceOptions {
  transport::TransportOptions link;  ///< transport + serial / rfcomm / tcp
  /// The handshake on connect: `configure`, `set_baud` (0: keep the line rate),
  /// `step_timeout_s`, `step_retries`. Its output and line_baud are not in the file:
  /// DeviceLink derives them (the output from the rates below, line_baud from the link).
  session::SessionOptions session{};
  double output_rate_hz = 100.0;     ///< MTData2 rate asked for (configure: true)
  bool high_rate = false;            ///< AccelerationHR / RateOfTurnHR instead of the 100 Hz items
  double high_rate_hz = 1000.0;      ///< HR rate (needs ≥ 921600 baud)
  /// `inertial`: what the handshake asks for and the ingest reads, Acceleration / RateOfTurn
  /// (`rates`) or DeltaV / DeltaQ at output_rate_hz (`increments`: interval means, so
  /// `sensor.sampling` is `mean`; not with high_rate).
  xbus::InertialInput inertial = xbus::InertialInput::rates;
  /// Reconnecting: `retries` before exit 69 (0 in the file: forever), `backoff_initial_s`,
  /// `backoff_max_s`.
  transport::BackoffOptions backoff{.initial = std::chrono::milliseconds(500),
                                    .max = std::chrono::milliseconds(10000),
                                    .factor = 2.0,
                                    .max_retries = std::nullopt};
  bool usb_hotplug = true;           ///< libusb hotplug: reconnect at once on arrival
  std::string usb_id = "2639:0300";  ///< VID:PID watched (the Xsens development kit)

  /// Nothing when a start can use it (as far as can be told without opening the device);
  /// otherwise the Error naming the member at fault ("/link/serial/baud") and what is wrong.
  Expected<void> validate() const;
};

enum class ReedSource { bridge, gpio, modem };
const char* to_string(ReedSource s);

/// `reed` beyond what the RM core reads: where the edges come from. The sources' own
/// option structs (drivers/reed), with rimud's defaults.
struct ReedSourceOptions {
  ReedSource source = ReedSource::bridge;
  std::uint8_t bridge_mid = 0xF1;
  /// `reed.gpio` {chip, line, active_low, debounce_us}: a reed switch pulling the line to
  /// ground when closed, the kernel's debounce attribute 1 ms (0: off).
  reed::GpioOptions gpio{.active_low = true, .debounce_us = 1000};
  /// `reed.modem` {path, line, active_low (the driver's invert)}.
  reed::ModemOptions modem{.path = "/dev/ttyUSB1", .line = reed::ModemLine::cts};
};

/// `publish`: the UDP control address and where streams go.
struct PublishOptions {
  std::string control = "127.0.0.1:47830";
  std::vector<std::string> allow{"127.0.0.0/8", "::1/128"};
  unsigned max_subscribers = 32;
  std::vector<std::string> destinations;  ///< "host:port", unicast or multicast
  std::vector<std::string> destination_streams = default_stream_names();  ///< config/stream_names.hpp
  double status_period_s = 1.0;
  double error_rate_per_s = 20.0;  ///< error and challenge replies per second at most (all sources)
  unsigned max_leases_per_host = 4;  ///< subscriptions of one host (IPv4 address, IPv6 /64)
  double host_request_rate_per_s = 20.0;  ///< requests served per second and host (burst: as many)
  unsigned multicast_ttl = 1;
  /// TCP "host:port" serving GET /metrics (Prometheus text format) to publish.allow;
  /// empty: off. A change needs a restart.
  std::string metrics;

  /// Nothing when a start can use it, as far as can be told without resolving host names
  /// or binding the port; otherwise the Error naming the member at fault, its pointer below
  /// `publish` the key's ("/control", "/allow/2", "/destinations/0"), and what is wrong.
  Expected<void> validate() const;
};

/// `record`: raw input bytes to size-rotated files.
struct RecordOptions {
  std::string directory;       ///< empty: not recording
  double rotate_mb = 64.0;     ///< start a new file past this size
  unsigned max_files = 0;      ///< keep at most this many (0: all)
};

/// `log`.
struct LogOptions {
  std::string level = "info";  ///< trace | debug | info | warn | error
  bool journald = false;       ///< prefix lines with sd-daemon priorities (<6>…) for journald
};

/// `realtime`: optional scheduling of the I/O thread (link → RM core → publisher).
struct RealtimeOptions {
  int priority = 10;          ///< SCHED_FIFO priority 1–99 (0: normal scheduling)
  std::vector<int> cpus;      ///< CPU affinity (empty: any)
  bool mlockall = false;
};

/// `state`: where learned installation constants are kept (calibration.json).
struct StateOptions {
  /// Absent: the STATE_DIRECTORY systemd gives (its first entry), else none. "": none.
  std::optional<std::string> directory;
};

struct DaemonConfig {
  DeviceOptions device;
  ReedSourceOptions reed;
  xbus::StreamDecoderOptions stream;  ///< bridge.frame_delay_us, reed.bridge_mid
  RmOptions rm;                       ///< rm, reed (magnets, index, debounce), site
  PublishOptions publish;
  RecordOptions record;
  LogOptions log;
  RealtimeOptions realtime;
  StateOptions state;
};

/// Reads a config document over the defaults; throws ConfigError naming the JSON pointer.
DaemonConfig load_daemon_config(const nlohmann::json& doc);

/// Reads and parses a file (// comments allowed); throws ConfigError. A file that cannot be
/// read is a ConfigError of kind ErrorKind::unreadable (pointer "", "cannot read PATH"); one
/// that is not JSON is ErrorKind::syntax.
DaemonConfig load_daemon_config_file(const std::string& path);

/// The JSON pointer of the key a section's validate() error names: the key that holds its
/// member (found in the config's description), else `section` + its pointer.
std::string config_pointer(const DaemonConfig& c, const Error& e, std::string_view section);

/// The decoder's settings that follow `device` (inertial, the nominal output interval);
/// load_daemon_config runs it.
void apply_device_to_stream(DaemonConfig& c);

/// Checks a config made in code as loading checks a file: the schema's types and ranges
/// (the ranges are written there only, in the file's units), then every section's
/// validate() (the rules across fields, and what a start checks without the world); throws
/// ConfigError naming the key to fix. load_daemon_config runs the same checks.
void validate_daemon_config(const DaemonConfig& c);

/// The effective config, every key with its value (rimud --check-config).
nlohmann::json daemon_config_to_json(const DaemonConfig& c);

/// Which keys differ between two configs and cannot change without a restart (SIGHUP).
std::vector<std::string> restart_required_changes(const DaemonConfig& running, const DaemonConfig& next);

}  // namespace rimu::config

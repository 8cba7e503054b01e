#pragma once
// The emulated MTi-1's output configuration: which MTData2 items it sends in which packets,
// validated against what the simulator can produce at its base (sample) rate.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/sim/sim_options.hpp"
#include "drivers/xbus/messages.hpp"

namespace rimu::sim {

/// One item of the plan: what to write and how often.
struct PlannedItem {
  std::uint16_t xdi = 0;          ///< as configured (precision bits of real items kept)
  std::uint16_t frequency = 0;    ///< as configured (0xFFFF / 0: every packet)
  std::uint32_t divisor = 0;      ///< send at sample indices i with i % divisor == 0; 0: every packet
};

/// Why a configuration was refused: the Error code the device answers and a reason.
struct PlanError {
  std::uint8_t code = 53;  ///< output-configuration error
  std::string reason;      ///< "RateOfTurn at 30 Hz: 30 does not divide the base rate 100 Hz"
};

/**
 * @brief A validated output configuration.
 *
 * Rules (emulator, documented in docs/simulator.md):
 * - supported items: PacketCounter 0x1020, SampleTimeFine 0x1060, SampleTimeCoarse 0x1070,
 *   StatusWord 0xE020 (exact XDIs), and Acceleration 0x402x, AccelerationHR 0x404x,
 *   RateOfTurn 0x802x, RateOfTurnHR 0x804x, DeltaV 0x401x, DeltaQ 0x803x in any precision
 *   (XDI bits 0–1) but only the ENU frame (bits 2–3 zero); anything else, a repeated item,
 *   or more than 32 entries is Error 53;
 * - a frequency of 0xFFFF or 0 means "in every packet"; any other must divide the base rate
 *   (a lower rate decimates the simulated samples), else Error 53;
 * - a packet is sent at sample i when some item with a frequency is due at i (i % divisor
 *   == 0); items "in every packet" ride along. With no item that has a frequency, every
 *   sample is a packet.
 */
class OutputPlan {
 public:
  /// Validates `settings` for a simulator sampling at `base_rate_hz`.
  static std::optional<OutputPlan> make(std::span<const xbus::OutputSetting> settings, double base_rate_hz,
                                        PlanError& error);

  /// The configuration a freshly started (or Reset) emulator has: the config file's
  /// `output.items` in `output.precision`; counters, time and status in every packet, the
  /// data items at the base rate (every packet when the base rate is not a whole Hz).
  static OutputPlan defaults(const OutputOptions& output, double base_rate_hz);

  /// Whether sample `index` is sent as a packet.
  bool packet_due(std::uint64_t index) const;
  /// Whether an item is in the packet of sample `index` (assumes packet_due(index)).
  static bool item_due(const PlannedItem& item, std::uint64_t index) {
    return item.divisor == 0 || index % item.divisor == 0;
  }

  const std::vector<PlannedItem>& items() const { return items_; }
  /// The configuration as the device echoes it.
  const std::vector<xbus::OutputSetting>& settings() const { return settings_; }
  /// The smallest divisor of an item with a frequency (1 when none has one): the packet
  /// interval in samples at the fastest item.
  std::uint32_t fastest_divisor() const { return fastest_; }

  /// Average MTData2 bytes per second on the line (frames included) over one second of
  /// samples, for the emulator's baud-rate check.
  double bytes_per_second(double base_rate_hz) const;

 private:
  std::vector<PlannedItem> items_;
  std::vector<xbus::OutputSetting> settings_;
  std::uint32_t fastest_ = 1;
  bool any_rated_ = false;
};

/// Data bytes of an item in MTData2 (without its 3-byte header), 0 for an unsupported XDI.
std::size_t item_data_size(std::uint16_t xdi);

}  // namespace rimu::sim

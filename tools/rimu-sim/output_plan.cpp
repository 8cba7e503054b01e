#include "tools/rimu-sim/output_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/xbus/frame_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::sim {
namespace {

constexpr std::size_t max_entries = 32;

bool is_integer_item(std::uint16_t xdi) {
  return xdi == xbus::xdi::packet_counter || xdi == xbus::xdi::sample_time_fine ||
         xdi == xbus::xdi::sample_time_coarse || xdi == xbus::xdi::status_word;
}

/// Values of a real item (0: not a real item the simulator produces).
std::size_t real_count(std::uint16_t type) {
  switch (type) {
    case xbus::xdi::acceleration:
    case xbus::xdi::acceleration_hr:
    case xbus::xdi::rate_of_turn:
    case xbus::xdi::rate_of_turn_hr:
    case xbus::xdi::delta_v: return 3;
    case xbus::xdi::delta_q: return 4;
    default: return 0;
  }
}

std::string xdi_text(std::uint16_t xdi) {
  const char* name = xbus::xdi_name(xdi);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s (0x%04X)", name != nullptr ? name : "unknown item", xdi);
  return buf;
}

std::uint16_t xdi_of(OutputItem item, xbus::Precision p) {
  switch (item) {
    case OutputItem::packet_counter: return xbus::xdi::packet_counter;
    case OutputItem::sample_time_fine: return xbus::xdi::sample_time_fine;
    case OutputItem::sample_time_coarse: return xbus::xdi::sample_time_coarse;
    case OutputItem::status_word: return xbus::xdi::status_word;
    case OutputItem::acceleration: return xbus::make_xdi(xbus::xdi::acceleration, p);
    case OutputItem::acceleration_hr: return xbus::make_xdi(xbus::xdi::acceleration_hr, p);
    case OutputItem::rate_of_turn: return xbus::make_xdi(xbus::xdi::rate_of_turn, p);
    case OutputItem::rate_of_turn_hr: return xbus::make_xdi(xbus::xdi::rate_of_turn_hr, p);
    case OutputItem::delta_v: return xbus::make_xdi(xbus::xdi::delta_v, p);
    case OutputItem::delta_q: return xbus::make_xdi(xbus::xdi::delta_q, p);
  }
  return 0;
}

xbus::Precision precision_of(OutputPrecision p) {
  switch (p) {
    case OutputPrecision::float32: return xbus::Precision::float32;
    case OutputPrecision::fp1220: return xbus::Precision::fp1220;
    case OutputPrecision::fp1632: return xbus::Precision::fp1632;
    case OutputPrecision::float64: return xbus::Precision::float64;
  }
  return xbus::Precision::float32;
}

}  // namespace

std::size_t item_data_size(std::uint16_t xdi) {
  if (xdi == xbus::xdi::packet_counter) return 2;
  if (is_integer_item(xdi)) return 4;
  if ((xdi & xbus::xdi::frame_mask) != 0) return 0;
  const std::size_t n = real_count(xbus::xdi_type(xdi));
  return n * xbus::precision_width(xbus::xdi_precision(xdi));
}

std::optional<OutputPlan> OutputPlan::make(std::span<const xbus::OutputSetting> settings, double base_rate_hz,
                                           PlanError& error) {
  error = {};
  if (settings.empty() || settings.size() > max_entries) {
    error.reason = "the configuration has " + std::to_string(settings.size()) + " entries (1 to 32 allowed)";
    return std::nullopt;
  }
  OutputPlan plan;
  for (const xbus::OutputSetting& s : settings) {
    if (item_data_size(s.xdi) == 0) {
      error.reason = xdi_text(s.xdi) + " is not an item the simulated MTi-1 can send";
      return std::nullopt;
    }
    for (const PlannedItem& other : plan.items_) {
      if (xbus::xdi_type(other.xdi) == xbus::xdi_type(s.xdi)) {
        error.reason = xdi_text(s.xdi) + " is configured twice";
        return std::nullopt;
      }
    }
    PlannedItem item;
    item.xdi = s.xdi;
    item.frequency = s.frequency;
    if (s.frequency != xbus::every_packet && s.frequency != 0) {
      const double div = base_rate_hz / s.frequency;
      const double rounded = std::round(div);
      if (rounded < 1.0 || std::fabs(div - rounded) > 1e-9 * div) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s at %u Hz: the rate does not divide the base rate %g Hz",
                      xdi_text(s.xdi).c_str(), static_cast<unsigned>(s.frequency), base_rate_hz);
        error.reason = buf;
        return std::nullopt;
      }
      item.divisor = static_cast<std::uint32_t>(rounded);
      plan.fastest_ = plan.any_rated_ ? std::min(plan.fastest_, item.divisor) : item.divisor;
      plan.any_rated_ = true;
    }
    plan.items_.push_back(item);
    plan.settings_.push_back(s);
  }
  return plan;
}

OutputPlan OutputPlan::defaults(const OutputOptions& output, double base_rate_hz) {
  const bool whole = base_rate_hz >= 1.0 && base_rate_hz <= 65534.0 && std::round(base_rate_hz) == base_rate_hz;
  std::vector<xbus::OutputSetting> settings;
  for (OutputItem item : output.items) {
    const std::uint16_t xdi = xdi_of(item, precision_of(output.precision));
    const std::uint16_t f =
        is_integer_item(xdi) || !whole ? xbus::every_packet : static_cast<std::uint16_t>(base_rate_hz);
    settings.push_back({xdi, f});
  }
  PlanError ignored;
  std::optional<OutputPlan> plan = make(settings, base_rate_hz, ignored);
  return plan ? *plan : OutputPlan{};
}

bool OutputPlan::packet_due(std::uint64_t index) const {
  if (!any_rated_) return true;
  for (const PlannedItem& item : items_) {
    if (item.divisor != 0 && index % item.divisor == 0) return true;
  }
  return false;
}

double OutputPlan::bytes_per_second(double base_rate_hz) const {
  const auto samples = static_cast<std::uint64_t>(std::max(1.0, std::round(base_rate_hz)));
  double bytes = 0.0;
  for (std::uint64_t i = 0; i < samples; ++i) {
    if (!packet_due(i)) continue;
    std::size_t payload = 0;
    for (const PlannedItem& item : items_) {
      if (item_due(item, i)) payload += 3 + item_data_size(item.xdi);
    }
    bytes += static_cast<double>(xbus::frame_size(payload));
  }
  return bytes * base_rate_hz / static_cast<double>(samples);
}

}  // namespace rimu::sim

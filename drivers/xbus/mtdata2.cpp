#include "drivers/xbus/mtdata2.hpp"

#include "drivers/xbus/real_format.hpp"

namespace rimu::xbus {
namespace {

/// The format of `count` reals in `size` bytes: the announced one when the size agrees,
/// else the one the size implies. False when no format fits.
inline bool pick_format(std::size_t size, std::size_t count, Precision announced,
                        Precision& used) {
  if (size == count * precision_width(announced)) {
    used = announced;
    return true;
  }
  if (size == count * 4) {
    used = Precision::float32;
  } else if (size == count * 6) {
    used = Precision::fp1632;
  } else if (size == count * 8) {
    used = Precision::float64;
  } else {
    return false;
  }
  return true;
}

template <Precision P, std::size_t W = precision_width(P)>
inline void read_reals_as(const std::uint8_t* d, std::size_t count, double* out) {
  for (std::size_t k = 0; k < count; ++k) out[k] = read_real(d + k * W, P);
}

/// `count` values of format p; the format switch is outside the loop.
inline void read_reals(const std::uint8_t* d, std::size_t count, Precision p, double* out) {
  switch (p) {
    case Precision::float32: read_reals_as<Precision::float32>(d, count, out); return;
    case Precision::fp1220: read_reals_as<Precision::fp1220>(d, count, out); return;
    case Precision::fp1632: read_reals_as<Precision::fp1632>(d, count, out); return;
    case Precision::float64: read_reals_as<Precision::float64>(d, count, out); return;
  }
}

DecodeError layout_error_zero(std::uint16_t x, std::size_t offset) {
  return DecodeError::format("item 0x%04X at offset %zu has size 0", x, offset);
}

DecodeError layout_error_overrun(std::uint16_t x, std::size_t offset, std::size_t size,
                                 std::size_t left) {
  return DecodeError::format(
      "item 0x%04X at offset %zu (size %zu) runs past the end of the payload (%zu bytes left)",
      x, offset, size, left);
}

DecodeError layout_error_trailing(std::size_t offset, std::size_t left) {
  return DecodeError::format(
      "%zu trailing byte(s) at offset %zu are not an item: items do not tile the payload", left,
      offset);
}

DecodeError size_error(const ItemInfo& info, std::uint16_t x, std::size_t offset,
                       std::size_t size) {
  if (info.kind == ItemKind::reals) {
    return DecodeError::format("%s (0x%04X) at offset %zu has %zu bytes: not %u values of 4, 6 or 8 bytes",
                               info.name, x, offset, size, unsigned{info.count});
  }
  return DecodeError::format("%s (0x%04X) at offset %zu has %zu bytes, expected %u", info.name, x,
                             offset, size, unsigned{info.count});
}

// Item table entries used by the typed path's error messages.
const ItemInfo& info_of(std::uint16_t x) { return *find_item(x); }

template <int N>
inline bool read_vector(const std::uint8_t* d, std::size_t size, std::uint16_t x,
                        std::optional<Eigen::Matrix<double, N, 1>>& out) {
  Precision p;
  if (!pick_format(size, N, xdi_precision(x), p)) return false;
  read_reals(d, N, p, out.emplace().data());  // straight into the optional's storage
  return true;
}

inline UtcTime read_utc(const std::uint8_t* d) {
  UtcTime u;
  u.nanosecond = load_be32(d);
  u.year = load_be16(d + 4);
  u.month = d[6];
  u.day = d[7];
  u.hour = d[8];
  u.minute = d[9];
  u.second = d[10];
  u.flags = d[11];
  return u;
}

inline void note_frame(Mtdata2Sample& s, std::uint16_t x) {
  if (!s.frame) s.frame = xdi_frame(x);
}

}  // namespace

void Mtdata2Sample::clear() {
  packet_counter.reset();
  sample_time_fine.reset();
  sample_time_coarse.reset();
  utc_time.reset();
  temperature.reset();
  quaternion.reset();
  rotation_matrix.reset();
  euler_angles.reset();
  baro_pressure.reset();
  delta_v.reset();
  acceleration.reset();
  free_acceleration.reset();
  acceleration_hr.reset();
  rate_of_turn.reset();
  delta_q.reset();
  rate_of_turn_hr.reset();
  magnetic_field.reset();
  status_byte.reset();
  status_word.reset();
  frame.reset();
  unknown_items = 0;
}

Expected<std::size_t> decode_mtdata2(std::span<const std::uint8_t> payload, Mtdata2Sample& s) {
  s.clear();
  const std::uint8_t* const p = payload.data();
  const std::size_t n = payload.size();
  std::size_t count = 0;
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 3) return layout_error_trailing(i, n - i);
    const std::uint16_t x = load_be16(p + i);
    const std::size_t size = p[i + 2];
    const std::uint8_t* const d = p + i + 3;
    if (size == 0) return layout_error_zero(x, i);
    if (size > n - i - 3) return layout_error_overrun(x, i, size, n - i - 3);
    bool ok = true;
    switch (xdi_type(x)) {
      case xdi::packet_counter:
        ok = size == 2;
        if (ok) s.packet_counter = load_be16(d);
        break;
      case xdi::sample_time_fine:
        ok = size == 4;
        if (ok) s.sample_time_fine = load_be32(d);
        break;
      case xdi::sample_time_coarse:
        ok = size == 4;
        if (ok) s.sample_time_coarse = load_be32(d);
        break;
      case xdi::status_word:
        ok = size == 4;
        if (ok) s.status_word = load_be32(d);
        break;
      case xdi::status_byte:
        ok = size == 1;
        if (ok) s.status_byte = d[0];
        break;
      case xdi::utc_time:
        ok = size == 12;
        if (ok) s.utc_time = read_utc(d);
        break;
      case xdi::baro_pressure:
        if (size == 4) {
          s.baro_pressure = static_cast<double>(load_be32(d));
        } else {
          Precision fmt;
          ok = (size == 6 || size == 8) && pick_format(size, 1, xdi_precision(x), fmt);
          if (ok) s.baro_pressure = read_real(d, fmt);
        }
        break;
      case xdi::temperature: {
        Precision fmt;
        ok = pick_format(size, 1, xdi_precision(x), fmt);
        if (ok) s.temperature = read_real(d, fmt);
        break;
      }
      case xdi::acceleration: ok = read_vector<3>(d, size, x, s.acceleration); break;
      case xdi::rate_of_turn: ok = read_vector<3>(d, size, x, s.rate_of_turn); break;
      case xdi::acceleration_hr: ok = read_vector<3>(d, size, x, s.acceleration_hr); break;
      case xdi::rate_of_turn_hr: ok = read_vector<3>(d, size, x, s.rate_of_turn_hr); break;
      case xdi::delta_v: ok = read_vector<3>(d, size, x, s.delta_v); break;
      case xdi::delta_q: ok = read_vector<4>(d, size, x, s.delta_q); break;
      case xdi::magnetic_field: ok = read_vector<3>(d, size, x, s.magnetic_field); break;
      case xdi::free_acceleration:
        ok = read_vector<3>(d, size, x, s.free_acceleration);
        note_frame(s, x);
        break;
      case xdi::quaternion:
        ok = read_vector<4>(d, size, x, s.quaternion);
        note_frame(s, x);
        break;
      case xdi::euler_angles:
        ok = read_vector<3>(d, size, x, s.euler_angles);
        note_frame(s, x);
        break;
      case xdi::rotation_matrix: {
        Precision fmt;
        ok = pick_format(size, 9, xdi_precision(x), fmt);
        if (ok) {
          Eigen::Matrix3d m;
          read_reals(d, 9, fmt, m.data());  // column-major, as sent
          s.rotation_matrix = m;
        }
        note_frame(s, x);
        break;
      }
      default: ++s.unknown_items; break;
    }
    if (!ok) return size_error(info_of(x), x, i, size);
    i += 3 + size;
    ++count;
  }
  return count;
}

Expected<std::size_t> check_mtdata2_layout(std::span<const std::uint8_t> payload) {
  const std::size_t n = payload.size();
  std::size_t count = 0;
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 3) return layout_error_trailing(i, n - i);
    const std::uint16_t x = load_be16(&payload[i]);
    const std::size_t size = payload[i + 2];
    if (size == 0) return layout_error_zero(x, i);
    if (size > n - i - 3) return layout_error_overrun(x, i, size, n - i - 3);
    i += 3 + size;
    ++count;
  }
  return count;
}

Expected<Mtdata2Value> decode_item(const Mtdata2Item& item) {
  Mtdata2Value v;
  v.xdi = item.xdi;
  v.raw = item.data;
  v.frame = xdi_frame(item.xdi);
  v.precision = xdi_precision(item.xdi);
  v.info = find_item(item.xdi);
  if (v.info == nullptr) return v;
  const ItemInfo& info = *v.info;
  const std::size_t size = item.data.size();
  const std::uint8_t* const d = item.data.data();
  v.kind = info.kind;
  switch (info.kind) {
    case ItemKind::unsigned_int:
      if (size == info.count) {
        for (std::size_t k = 0; k < size; ++k) v.integer = (v.integer << 8) | d[k];
        return v;
      }
      if (info.type == xdi::baro_pressure && (size == 6 || size == 8)) {
        v.kind = ItemKind::reals;  // a real-valued pressure, by its size
        v.count = 1;
        if (pick_format(size, 1, xdi_precision(item.xdi), v.precision)) {
          v.reals[0] = read_real(d, v.precision);
          return v;
        }
      }
      break;
    case ItemKind::utc_time:
      if (size == 12) {
        v.utc = read_utc(d);
        return v;
      }
      break;
    case ItemKind::reals:
      if (pick_format(size, info.count, xdi_precision(item.xdi), v.precision)) {
        v.count = info.count;
        read_reals(d, info.count, v.precision, v.reals.data());
        return v;
      }
      break;
  }
  return size_error(info, item.xdi, item.offset, size);
}

std::optional<std::uint32_t> peek_sample_time_fine(std::span<const std::uint8_t> p) {
  for (std::size_t i = 0; i + 3 <= p.size();) {
    const std::size_t len = p[i + 2];
    if (i + 3 + len > p.size()) return std::nullopt;
    if (load_be16(&p[i]) == xdi::sample_time_fine && len == 4) return load_be32(&p[i + 3]);
    i += 3 + len;
  }
  return std::nullopt;
}

}  // namespace rimu::xbus

#include "drivers/xbus/mtdata2_writer.hpp"

#include <stdexcept>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/frame_writer.hpp"
#include "drivers/xbus/real_format.hpp"

namespace rimu::xbus {

std::uint8_t* Mtdata2Writer::add_item(std::uint16_t xdi, std::size_t size) {
  if (size > 255) throw std::length_error("xbus: MTData2 item data longer than 255 bytes");
  const std::size_t at = buf_.size();
  buf_.resize(at + 3 + size);
  store_be16(&buf_[at], xdi);
  buf_[at + 2] = static_cast<std::uint8_t>(size);
  return buf_.data() + at + 3;
}

Mtdata2Writer& Mtdata2Writer::add_u8(std::uint16_t xdi, std::uint8_t v) {
  *add_item(xdi, 1) = v;
  return *this;
}

Mtdata2Writer& Mtdata2Writer::add_u16(std::uint16_t xdi, std::uint16_t v) {
  store_be16(add_item(xdi, 2), v);
  return *this;
}

Mtdata2Writer& Mtdata2Writer::add_u32(std::uint16_t xdi, std::uint32_t v) {
  store_be32(add_item(xdi, 4), v);
  return *this;
}

Mtdata2Writer& Mtdata2Writer::add_reals(std::uint16_t xdi, std::span<const double> values,
                                        Precision p) {
  const std::size_t w = precision_width(p);
  const auto x = static_cast<std::uint16_t>((xdi & ~xdi::precision_mask) | static_cast<std::uint16_t>(p));
  std::uint8_t* out = add_item(x, values.size() * w);
  for (double v : values) {
    write_real(v, p, out);
    out += w;
  }
  return *this;
}

Mtdata2Writer& Mtdata2Writer::add_vector(std::uint16_t xdi, const Eigen::Vector3d& v, Precision p) {
  const double values[3] = {v.x(), v.y(), v.z()};
  return add_reals(xdi, values, p);
}

Mtdata2Writer& Mtdata2Writer::add_vector4(std::uint16_t xdi, const Eigen::Vector4d& v,
                                          Precision p) {
  const double values[4] = {v[0], v[1], v[2], v[3]};
  return add_reals(xdi, values, p);
}

Mtdata2Writer& Mtdata2Writer::add_raw(std::uint16_t xdi, std::span<const std::uint8_t> data) {
  std::uint8_t* out = add_item(xdi, data.size());
  for (std::uint8_t b : data) *out++ = b;
  return *this;
}

void Mtdata2Writer::append_frame_to(std::vector<std::uint8_t>& out, std::uint8_t bid) const {
  append_frame(out, mtdata2_mid, buf_, bid);
}

}  // namespace rimu::xbus

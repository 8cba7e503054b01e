#include "drivers/net/cidr.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace rimu::net {

namespace ip = boost::asio::ip;

namespace {

/// The address as matched: IPv4-mapped IPv6 becomes IPv4.
ip::address normalised(const ip::address& a) {
  if (a.is_v6() && a.to_v6().is_v4_mapped()) return ip::make_address_v4(ip::v4_mapped, a.to_v6());
  return a;
}

bool prefix_equal(const std::uint8_t* a, const std::uint8_t* b, unsigned bits) {
  const unsigned full = bits / 8;
  for (unsigned i = 0; i < full; ++i)
    if (a[i] != b[i]) return false;
  const unsigned rest = bits % 8;
  if (rest == 0) return true;
  const auto mask = static_cast<std::uint8_t>(0xFFu << (8 - rest));
  return (a[full] & mask) == (b[full] & mask);
}

}  // namespace

Expected<Cidr> Cidr::read(std::string_view text) {
  const std::size_t slash = text.find('/');
  const std::string addr_text(text.substr(0, slash));
  boost::system::error_code ec;
  const ip::address a = ip::make_address(addr_text, ec);
  if (ec) return Error{ErrorKind::invalid, "", "not an IP address: \"" + addr_text + "\""};
  Cidr c;
  c.v4_ = a.is_v4();
  const unsigned max_bits = c.v4_ ? 32 : 128;
  c.prefix_ = max_bits;
  if (slash != std::string_view::npos) {
    const std::string_view len = text.substr(slash + 1);
    unsigned bits = 0;
    const auto [end, err] = std::from_chars(len.data(), len.data() + len.size(), bits);
    if (len.empty() || err != std::errc() || end != len.data() + len.size() || bits > max_bits)
      return Error{ErrorKind::invalid, "", "prefix length must be 0-" + std::to_string(max_bits)};
    c.prefix_ = bits;
  }
  if (c.v4_) {
    const auto b = a.to_v4().to_bytes();
    std::copy(b.begin(), b.end(), c.bytes_.begin());
  } else {
    c.bytes_ = a.to_v6().to_bytes();
  }
  // Zero the host bits, so to_string() shows the network.
  for (unsigned bit = c.prefix_; bit < max_bits; ++bit)
    c.bytes_[bit / 8] = static_cast<std::uint8_t>(c.bytes_[bit / 8] & ~(0x80u >> (bit % 8)));
  return c;
}

bool Cidr::contains(const ip::address& source) const {
  const ip::address a = normalised(source);
  if (a.is_v4() != v4_) return false;
  if (v4_) {
    const auto b = a.to_v4().to_bytes();
    return prefix_equal(b.data(), bytes_.data(), prefix_);
  }
  const auto b = a.to_v6().to_bytes();
  return prefix_equal(b.data(), bytes_.data(), prefix_);
}

std::string Cidr::to_string() const {
  std::string a;
  if (v4_) {
    ip::address_v4::bytes_type b{};
    std::copy(bytes_.begin(), bytes_.begin() + 4, b.begin());
    a = ip::address_v4(b).to_string();
  } else {
    a = ip::address_v6(bytes_).to_string();
  }
  return a + "/" + std::to_string(prefix_);
}

}  // namespace rimu::net

#include "drivers/transport/link_reason.hpp"

#include <boost/asio/error.hpp>

#include <cerrno>

namespace rimu::transport {

boost::system::error_code errno_code(int err) {
  return {err, boost::system::system_category()};
}

std::string failure_hint(const boost::system::error_code& code, TransportKind kind) {
  if (code == boost::asio::error::eof) {
    switch (kind) {
      case TransportKind::serial: return "the device was unplugged or reset (check dmesg)";
      case TransportKind::tcp: return "the bridge or server closed the connection";
      case TransportKind::rfcomm: return "the bridge closed the connection (powered off, out of range?)";
    }
  }
  if (code == boost::asio::error::timed_out) {
    return kind == TransportKind::rfcomm ? "is the bridge powered, paired and in range?"
                                    : "is the host reachable (address, firewall, IPAddressAllow=)?";
  }
  if (code.category() != boost::system::system_category()) {
    return {};
  }
  switch (code.value()) {
    case EACCES:
    case EPERM:
      if (kind == TransportKind::serial) return "is the user in the dialout group (ls -l the device)?";
      if (kind == TransportKind::rfcomm) return "is the bridge paired and trusted (bluetoothctl)?";
      return "is the address allowed (IPAddressAllow= in the unit)?";
    case ENOENT:
      return "is the device plugged in and the path right (ls /dev/ttyUSB* /dev/serial/by-id/)?";
    case ENODEV:
    case ENXIO:
      return "the device node exists but no device answers: was it unplugged?";
    case EBUSY:
      return "another program holds the port open (another rimud, ModemManager, a terminal "
             "program: fuser -v the device)";
    case EIO:
      return kind == TransportKind::serial ? "the device was unplugged or reset (check dmesg)"
                                      : "the link dropped";
    case ENOTTY:
      return "this is not a serial port";
    case ECONNREFUSED:
      return kind == TransportKind::rfcomm
                 ? "is the RFCOMM channel right (sdptool browse) and the bridge's SPP server up?"
                 : "is the bridge, ser2net or rimu-sim listening on that port?";
    case ECONNRESET:
    case EPIPE:
      return "the peer dropped the connection";
    case EHOSTUNREACH:
    case EHOSTDOWN:
    case ENETUNREACH:
      return kind == TransportKind::rfcomm ? "is the bridge powered and in range?"
                                      : "is the host reachable (address, network)?";
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT:
      return "no Bluetooth here: is there an adapter, are the bluetooth and rfcomm kernel modules "
             "loaded, and does the unit allow AF_BLUETOOTH (RestrictAddressFamilies=)?";
    case ETIMEDOUT:
      return kind == TransportKind::rfcomm ? "is the bridge powered, paired and in range?"
                                      : "is the host reachable?";
    default:
      return {};
  }
}

std::string failure_reason(std::string_view what, const boost::system::error_code& code, TransportKind kind) {
  std::string text(what);
  text += ": ";
  text += code.message();
  const std::string hint = failure_hint(code, kind);
  if (!hint.empty()) {
    text += " \u2014 ";
    text += hint;
  }
  return text;
}

Error open_error(std::string_view what, const boost::system::error_code& code, TransportKind kind,
                 std::string_view pointer) {
  const bool invalid = code.category() == boost::system::system_category() && code.value() == ENOTTY;
  return Error{invalid ? ErrorKind::invalid : ErrorKind::unavailable, invalid ? std::string(pointer) : std::string(),
               failure_reason(what, code, kind)};
}

}  // namespace rimu::transport

#include "tools/rimu-sim/endpoint.hpp"

#include <cerrno>
#include <cstring>

#include "tools/rimu-sim/pacer.hpp"

namespace rimu::sim {

LinkEvent wait_and_service(Endpoint& endpoint, std::vector<pollfd>& fds, bool want_write, double wait_until,
                           const sigset_t& wait_mask, std::vector<std::uint8_t>& in, std::FILE* log) {
  fds.clear();
  endpoint.add_waits(fds, want_write);
  const timespec timeout = Pacer::until(wait_until);
  if (::ppoll(fds.data(), fds.size(), &timeout, &wait_mask) < 0) {
    if (errno != EINTR) std::fprintf(log, "rimu-sim: poll failed: %s\n", std::strerror(errno));
    return LinkEvent::none;
  }
  return endpoint.service(fds, in);
}

}  // namespace rimu::sim

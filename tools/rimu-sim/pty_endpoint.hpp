#pragma once
// rimu-sim --pty PATH: a pseudo-terminal whose slave side PATH links to.
#include <memory>
#include <string>

#include "tools/rimu-sim/endpoint.hpp"

namespace rimu::sim {

/**
 * @brief A pseudo-terminal serving whoever opens its slave side.
 *
 * - created with posix_openpt/grantpt/unlockpt; the slave is put in raw mode (cfmakeraw:
 *   no echo, no line editing, 8 bits) and kept open by rimu-sim itself, so its settings
 *   survive readers coming and going;
 * - PATH becomes a symlink to the slave (a symlink already at PATH is replaced atomically;
 *   anything else there is an error); the destructor removes it if it still points to this
 *   pty;
 * - readers are counted by inotify open/close events on the slave: with no reader nothing
 *   is written (a UART with no cable loses its output too), and when the last reader
 *   closes, what it left unread is flushed and an exclusive lock it took (TIOCEXCL, as
 *   rimud's serial transport does) is released, so the next reader can open the port;
 * - the slave's termios rate stands for the reader's UART rate (reader_baud()): when a
 *   reader leaves, the line is set back to the device's rate (set_idle_baud()), so a reader
 *   that sets no rate of its own talks at the device's.
 */
class PtyEndpoint : public Endpoint {
 public:
  /// Creates the pty and the link; nullptr with `error` set on failure.
  static std::unique_ptr<PtyEndpoint> create(const std::string& link_path, std::string& error);
  ~PtyEndpoint() override;

  void add_waits(std::vector<pollfd>& fds, bool want_write) const override;
  LinkEvent service(std::span<const pollfd> fds, std::vector<std::uint8_t>& in) override;
  std::ptrdiff_t write_some(std::span<const std::uint8_t> bytes) override;
  void disconnect() override;
  bool connected() const override { return readers_ > 0; }
  std::optional<std::uint32_t> reader_baud() const override;
  void set_idle_baud(std::uint32_t baud) override;
  std::string describe() const override;

  const std::string& slave_path() const { return slave_; }

 private:
  PtyEndpoint() = default;
  void release_reader_state();

  int master_ = -1;
  int keeper_ = -1;   ///< our own slave descriptor
  int inotify_ = -1;
  std::string slave_;
  std::string link_;
  int readers_ = 0;
  std::uint32_t idle_baud_ = 0;  ///< 0: leave the rate alone
};

}  // namespace rimu::sim

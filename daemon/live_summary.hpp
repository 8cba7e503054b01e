#pragma once
// A few facts the I/O thread keeps current for the main thread (systemd STATUS=
// lines): relaxed atomics, no locks.
#include <atomic>
#include <cstdint>
#include <string>

namespace rimu {

struct LiveSummary {
  std::atomic<int> state{-1};            ///< RmState as int; −1 no data yet
  std::atomic<bool> link_up{false};
  std::atomic<bool> configuring{false};
  std::atomic<std::uint64_t> subscribers{0};
  std::atomic<std::uint64_t> imu_messages{0};

  /// "rotating, link up, 2 subscribers, 1234 imu messages".
  std::string describe() const;
};

}  // namespace rimu

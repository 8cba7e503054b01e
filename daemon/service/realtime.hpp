#pragma once
// Optional real-time settings of the daemon: SCHED_FIFO priority and CPU affinity for
// the calling thread, and mlockall for the process, with errors that say what to grant.
#include <optional>
#include <string>
#include <vector>

namespace rimu::service {

/// Options (config section `realtime`; all off by default).
struct RealtimeOptions {
  /// SCHED_FIFO priority 1–99 for the I/O thread; 0 = leave the normal scheduler.
  int fifo_priority = 0;
  /// CPUs to pin the I/O thread to; empty = no pinning.
  std::vector<int> cpus{};
  /// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults on the hot path.
  bool lock_memory = false;
};


/// Each function returns "" on success, else a sentence saying what failed and what is
/// needed (e.g. "SCHED_FIFO priority 50: Operation not permitted — needs CAP_SYS_NICE or
/// LimitRTPRIO=50 (or higher) in the unit").

/// SCHED_FIFO at `priority` for the calling thread.
std::string set_fifo_priority(int priority);
/// What set_fifo_priority says when the kernel refused with `error`, given the thread's
/// RLIMIT_RTPRIO: EPERM within the limit means the cgroup's real-time budget refused it.
std::string fifo_error_text(int priority, int error, unsigned long rtprio_limit);
/// Pins the calling thread to `cpus`.
std::string set_cpu_affinity(const std::vector<int>& cpus);
/// Locks all current and future pages of the process.
std::string lock_all_memory();

/// What apply_realtime did.
struct RealtimeReport {
  std::vector<std::string> applied;  ///< "SCHED_FIFO 50", "CPUs 2,3", "mlockall"
  std::vector<std::string> errors;   ///< one sentence per failure
  bool ok() const { return errors.empty(); }
};

/// Applies every configured setting to the calling thread / the process; failures do
/// not stop the others (the daemon logs them and runs on without them).
RealtimeReport apply_realtime(const RealtimeOptions& options);

}  // namespace rimu::service

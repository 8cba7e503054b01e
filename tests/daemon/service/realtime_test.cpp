// Real-time settings: affinity for real, and the "not permitted" errors in a child
// process that has shed the capabilities and limits (as the daemon without them would).
#include "daemon/service/realtime.hpp"

#include <gtest/gtest.h>

#include <linux/capability.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <string>

namespace rimu::service {
namespace {

/// Runs `body` in a forked child without `caps` (effective and permitted) and with
/// `limit` set to 0; returns what the child wrote (or "SKIP: ..." ).
template <typename Body>
std::string in_unprivileged_child(std::initializer_list<int> caps, int limit, Body body) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    __user_cap_header_struct h{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct d[2]{};
    std::string out;
    if (::syscall(SYS_capget, &h, d) == 0) {
      for (int cap : caps) {
        d[cap / 32].effective &= ~(1u << (cap % 32));
        d[cap / 32].permitted &= ~(1u << (cap % 32));
      }
      ::syscall(SYS_capset, &h, d);
    }
    rlimit zero{0, 0};
    if (::setrlimit(limit, &zero) != 0) {
      out = "SKIP: setrlimit failed";
    } else {
      out = body();
    }
    [[maybe_unused]] const ssize_t n = ::write(fds[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string result;
  std::array<char, 512> buf{};
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf.data(), buf.size())) > 0) result.append(buf.data(), static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return result;
}

TEST(Realtime, FifoWithoutPermissionSaysWhatToGrant) {
  const std::string error = in_unprivileged_child({CAP_SYS_NICE}, RLIMIT_RTPRIO, [] { return set_fifo_priority(50); });
  EXPECT_EQ(error,
            "SCHED_FIFO priority 50: Operation not permitted \u2014 needs CAP_SYS_NICE or LimitRTPRIO=50 (or higher) "
            "in the unit (ulimit -r outside systemd)");
}

TEST(Realtime, FifoRefusedWithinTheRlimitNamesTheCgroupsBudget) {
  // A kernel with CONFIG_RT_GROUP_SCHED refuses SCHED_FIFO in a cpu cgroup without a
  // real-time budget, whatever the rlimit (seen in systemd-nspawn on such a kernel).
  EXPECT_EQ(fifo_error_text(10, EPERM, 50),
            "SCHED_FIFO priority 10: Operation not permitted although RLIMIT_RTPRIO allows 50 \u2014 the process's cpu "
            "cgroup has no real-time budget (cpu.rt_runtime_us 0, a kernel built with CONFIG_RT_GROUP_SCHED); give "
            "that cgroup a budget, or set realtime.priority 0");
  EXPECT_EQ(fifo_error_text(10, EPERM, 5),
            "SCHED_FIFO priority 10: Operation not permitted \u2014 needs CAP_SYS_NICE or LimitRTPRIO=10 (or higher) in "
            "the unit (ulimit -r outside systemd)");
  EXPECT_EQ(fifo_error_text(120, EINVAL, 0), "SCHED_FIFO priority 120: Invalid argument \u2014 the priority must be within 1-99");
}

// ThreadSanitizer (the tsan preset) intercepts mlockall() the same way.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

// realtime_nosan_test (tests/CMakeLists.txt) is this file built without sanitizers for the
// test below: it must not be instrumented, or the test would skip there too.
#if defined(RIMU_REALTIME_NOSAN)
static_assert(!kAsan, "realtime_nosan_test must be built without AddressSanitizer");
#endif

TEST(Realtime, MlockallWithoutPermissionSaysWhatToGrant) {
  if (kAsan) {
    GTEST_SKIP() << "AddressSanitizer (and ThreadSanitizer) intercept mlockall() as a no-op that succeeds; this test runs in "
                    "realtime_nosan_test (ctest: nosan.Realtime.*) and in builds without RIMU_SANITIZE";
  }
  const std::string error = in_unprivileged_child({CAP_IPC_LOCK}, RLIMIT_MEMLOCK, [] { return lock_all_memory(); });
  EXPECT_NE(error.find("mlockall: "), std::string::npos) << error;
  EXPECT_NE(error.find("needs CAP_IPC_LOCK or a large enough LimitMEMLOCK="), std::string::npos) << error;
}

TEST(Realtime, AffinityToAnAllowedCpuWorksAndAnAbsentOneIsExplained) {
  cpu_set_t original;
  ASSERT_EQ(::pthread_getaffinity_np(::pthread_self(), sizeof original, &original), 0);
  int first = -1;
  for (int cpu = 0; cpu < CPU_SETSIZE && first < 0; ++cpu) {
    if (CPU_ISSET(cpu, &original)) first = cpu;
  }
  ASSERT_GE(first, 0);
  EXPECT_EQ(set_cpu_affinity({first}), "");
  const std::string error = set_cpu_affinity({CPU_SETSIZE - 1});
  EXPECT_NE(error.find("CPU affinity 1023: Invalid argument \u2014 none of these CPUs is online or allowed"),
            std::string::npos)
      << error;
  ASSERT_EQ(::pthread_setaffinity_np(::pthread_self(), sizeof original, &original), 0);
}

TEST(Realtime, ApplyReportsEachSetting) {
  RealtimeOptions none;
  const RealtimeReport nothing = apply_realtime(none);
  EXPECT_TRUE(nothing.ok());
  EXPECT_TRUE(nothing.applied.empty());
  const std::string report = in_unprivileged_child({CAP_SYS_NICE}, RLIMIT_RTPRIO, [] {
    RealtimeOptions o;
    o.fifo_priority = 10;
    const RealtimeReport r = apply_realtime(o);
    return std::to_string(r.applied.size()) + "/" + std::to_string(r.errors.size());
  });
  EXPECT_EQ(report, "0/1");
}

}  // namespace
}  // namespace rimu::service

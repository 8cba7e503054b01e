#include "daemon/service/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rimu::service {

std::string fifo_error_text(int priority, int error, unsigned long rtprio_limit) {
  std::string text = "SCHED_FIFO priority " + std::to_string(priority) + ": " + std::strerror(error);
  if (error == EPERM && rtprio_limit >= static_cast<unsigned long>(priority)) {
    // The rlimit allows it: what refused is the kernel's real-time group scheduling.
    text += std::string(" although RLIMIT_RTPRIO allows ") + std::to_string(rtprio_limit) +
            " \u2014 the process's cpu cgroup has no real-time budget (cpu.rt_runtime_us 0, a kernel built with "
            "CONFIG_RT_GROUP_SCHED); give that cgroup a budget, or set realtime.priority 0";
  } else if (error == EPERM) {
    text += std::string(" \u2014 needs CAP_SYS_NICE or LimitRTPRIO=") + std::to_string(priority) +
            " (or higher) in the unit (ulimit -r outside systemd)";
  } else if (error == EINVAL) {
    text += " \u2014 the priority must be within 1-99";
  }
  return text;
}

std::string set_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) return {};
  rlimit limit{};
  const unsigned long rtprio = ::getrlimit(RLIMIT_RTPRIO, &limit) == 0 ? static_cast<unsigned long>(limit.rlim_cur) : 0;
  return fifo_error_text(priority, rc, rtprio);
}

namespace {

/// "0,2,3". (Strings here start from a std::string, never "literal" + a temporary: g++ 12 -O3
/// warns falsely about that, -Wrestrict.)
std::string cpu_list(const std::vector<int>& cpus) {
  std::string list;
  for (int cpu : cpus) {
    if (!list.empty()) list += ',';
    list += std::to_string(cpu);
  }
  return list;
}

}  // namespace

std::string set_cpu_affinity(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) {
      return std::string("CPU affinity: ") + std::to_string(cpu) + " is not a CPU number";
    }
    CPU_SET(cpu, &set);
  }
  const int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  if (rc == 0) return {};
  std::string text = std::string("CPU affinity ") + cpu_list(cpus) + ": " + std::strerror(rc);
  if (rc == EINVAL) {
    text += std::string(" \u2014 none of these CPUs is online or allowed (this machine has ") +
            std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " online; check CPUAffinity=/cpusets)";
  } else if (rc == EPERM) {
    text += " \u2014 needs CAP_SYS_NICE";
  }
  return text;
}

std::string lock_all_memory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  const int err = errno;
  std::string text = std::string("mlockall: ") + std::strerror(err);
  if (err == EPERM || err == ENOMEM) {
    text += " \u2014 needs CAP_IPC_LOCK or a large enough LimitMEMLOCK= in the unit (ulimit -l outside systemd)";
  }
  return text;
}

RealtimeReport apply_realtime(const RealtimeOptions& o) {
  RealtimeReport report;
  const auto record = [&report](std::string error, std::string what) {
    if (error.empty()) {
      report.applied.push_back(std::move(what));
    } else {
      report.errors.push_back(std::move(error));
    }
  };
  if (!o.cpus.empty()) {
    record(set_cpu_affinity(o.cpus), "CPUs " + cpu_list(o.cpus));
  }
  if (o.fifo_priority > 0) record(set_fifo_priority(o.fifo_priority), "SCHED_FIFO " + std::to_string(o.fifo_priority));
  if (o.lock_memory) record(lock_all_memory(), "mlockall");
  return report;
}

}  // namespace rimu::service

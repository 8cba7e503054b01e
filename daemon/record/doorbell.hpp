#pragma once
// Wakes a consumer thread when its lock-free queue gets work: an eventfd written only
// when the consumer said it is about to sleep (arm()), so a busy pipeline makes no
// system call per item. The consumer either blocks in wait() or watches fd() in its
// event loop (Asio stream_descriptor, async_wait(wait_read)).
//
// Consumer:  arm(); if (queue empty) wait(timeout) / async_wait(fd); drain(); pop all …
// Producer:  push(item); ring();
#include <atomic>
#include <chrono>

namespace rimu::record {

class Doorbell {
 public:
  /// Throws std::system_error when no eventfd can be created.
  Doorbell();
  ~Doorbell();
  Doorbell(const Doorbell&) = delete;
  Doorbell& operator=(const Doorbell&) = delete;

  /// Producer: after pushing, wake the consumer if it is (about to be) asleep.
  void ring();
  /// Wakes the consumer whether armed or not (stop requests).
  void wake();
  /// Consumer: about to check the queue once more and then sleep.
  void arm();
  /// Consumer: blocks until rung or `timeout`; true when rung. Clears the ring.
  bool wait(std::chrono::milliseconds timeout);
  /// Consumer: clears a pending ring without blocking.
  void drain();
  /// The eventfd (non-blocking), readable while rung.
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::atomic<bool> armed_{false};
};

}  // namespace rimu::record

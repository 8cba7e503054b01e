#pragma once
// A bounded single-producer/single-consumer queue with a doorbell: pre-sized at
// construction, push never blocks (a full queue refuses the item and the producer counts
// the drop), nothing is allocated afterwards.
#include <boost/lockfree/spsc_queue.hpp>

#include <cstddef>

#include "daemon/record/doorbell.hpp"

namespace rimu::record {

template <class T>
class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity) : queue_(capacity) {}

  /// Producer thread: false when full (the item is dropped).
  bool push(const T& item) {
    if (!queue_.push(item)) return false;
    bell_.ring();
    return true;
  }

  /// Consumer thread: one item, false when empty.
  bool pop(T& out) { return queue_.pop(out); }
  /// Consumer thread: calls fn(const T&) for each item present now; returns the count.
  template <class Fn>
  std::size_t consume_all(Fn&& fn) {
    return queue_.consume_all(fn);
  }
  bool empty() const { return queue_.read_available() == 0; }

  Doorbell& bell() { return bell_; }

 private:
  boost::lockfree::spsc_queue<T> queue_;
  Doorbell bell_;
};

}  // namespace rimu::record

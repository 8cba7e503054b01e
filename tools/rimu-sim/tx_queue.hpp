#pragma once
// The emulated device's transmit buffer: whole frames queued for a non-blocking line, data
// dropped (and counted) when the reader does not keep up — as the MTi-1 drops output when
// its buffer overflows — while replies to requests always get in.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace rimu::sim {

/// Frames not yet written, in order.
class TxQueue {
 public:
  /// `data_capacity`: bytes the queue holds before stream data is dropped; replies may
  /// exceed it up to `hard_capacity`.
  explicit TxQueue(std::size_t data_capacity = 8192, std::size_t hard_capacity = 65536);

  /// Queues a stream frame (MTData2, bridge edge) unless that would exceed the data
  /// capacity; false (dropped) otherwise.
  bool push_data(std::span<const std::uint8_t> frame);
  /// Queues a reply to a request (false only past the hard capacity).
  bool push_reply(std::span<const std::uint8_t> frame);

  /// Writes from the front with `write_some(bytes) -> written (≥ 0) or −1 on failure`
  /// until it would block (returns 0) or the queue is empty. Returns false on failure.
  bool drain(const std::function<std::ptrdiff_t(std::span<const std::uint8_t>)>& write_some);

  void clear();
  bool empty() const { return size() == 0; }
  std::size_t size() const { return buf_.size() - head_; }

 private:
  bool push(std::span<const std::uint8_t> frame, std::size_t limit);

  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  std::size_t data_capacity_;
  std::size_t hard_capacity_;
};

}  // namespace rimu::sim

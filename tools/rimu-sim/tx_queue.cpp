#include "tools/rimu-sim/tx_queue.hpp"

namespace rimu::sim {

TxQueue::TxQueue(std::size_t data_capacity, std::size_t hard_capacity)
    : data_capacity_(data_capacity), hard_capacity_(hard_capacity) {
  buf_.reserve(hard_capacity_);
}

bool TxQueue::push(std::span<const std::uint8_t> frame, std::size_t limit) {
  if (size() + frame.size() > limit) return false;
  if (head_ > 0 && buf_.size() + frame.size() > buf_.capacity()) {  // compact rather than grow
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  buf_.insert(buf_.end(), frame.begin(), frame.end());
  return true;
}

bool TxQueue::push_data(std::span<const std::uint8_t> frame) { return push(frame, data_capacity_); }

bool TxQueue::push_reply(std::span<const std::uint8_t> frame) { return push(frame, hard_capacity_); }

bool TxQueue::drain(const std::function<std::ptrdiff_t(std::span<const std::uint8_t>)>& write_some) {
  while (!empty()) {
    const std::ptrdiff_t n = write_some(std::span<const std::uint8_t>(buf_.data() + head_, size()));
    if (n < 0) return false;
    if (n == 0) break;
    head_ += static_cast<std::size_t>(n);
  }
  if (empty()) clear();
  return true;
}

void TxQueue::clear() {
  buf_.clear();
  head_ = 0;
}

}  // namespace rimu::sim

#pragma once
// A first-in first-out ring of fixed capacity, oldest first; its storage is allocated once
// (in the object for a compile-time capacity, on the heap at construction otherwise).
#include <array>
#include <cassert>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace rimu {

/// FixedRing's capacity parameter for a capacity given at run time (to the constructor).
inline constexpr std::size_t dynamic_capacity = 0;

/// Holds at most capacity() values of T (default-constructible, copyable), index 0 the
/// oldest. When full, push_back drops the oldest value to make room; try_push_back refuses.
template <class T, std::size_t N = dynamic_capacity>
class FixedRing {
 public:
  FixedRing()
    requires(N != dynamic_capacity)
  = default;
  /// capacity ≥ 1.
  explicit FixedRing(std::size_t capacity)
    requires(N == dynamic_capacity)
      : data_(capacity) {
    assert(capacity > 0);
  }

  std::size_t capacity() const { return data_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == data_.size(); }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

  /// Appends x; when the ring is full its oldest value is dropped first and false returned.
  bool push_back(const T& x) {
    const bool room = !full();
    if (!room) pop_front();
    data_[slot(size_)] = x;
    ++size_;
    return room;
  }
  /// Appends x when there is room; false (and the ring unchanged) when it is full.
  bool try_push_back(const T& x) {
    if (full()) return false;
    data_[slot(size_)] = x;
    ++size_;
    return true;
  }
  /// Drops the oldest value (not empty).
  void pop_front() {
    assert(size_ > 0);
    head_ = wrap(head_ + 1);
    --size_;
  }

  /// i = 0 is the oldest, size() − 1 the newest (i < size()).
  T& operator[](std::size_t i) { return data_[slot(i)]; }
  const T& operator[](std::size_t i) const { return data_[slot(i)]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

 private:
  // i < 2·capacity (head_ < capacity, offset < capacity): one compare instead of a division.
  std::size_t wrap(std::size_t i) const { return i >= data_.size() ? i - data_.size() : i; }
  std::size_t slot(std::size_t i) const {
    assert(i < data_.size());
    return wrap(head_ + i);
  }

  std::conditional_t<N == dynamic_capacity, std::vector<T>, std::array<T, N>> data_{};
  std::size_t head_ = 0;  // slot of the oldest value
  std::size_t size_ = 0;
};

}  // namespace rimu

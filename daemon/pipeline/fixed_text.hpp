#pragma once
// A short text stored inline (no heap), so that messages carrying a reason or an event
// name can travel through the lock-free queues. Longer text is cut at a UTF-8 character
// boundary.
#include <array>
#include <cstddef>
#include <string_view>

namespace rimu::pipeline {

template <std::size_t N>
class FixedText {
 public:
  FixedText() = default;
  FixedText(std::string_view s) { assign(s); }  // NOLINT: implicit on purpose

  FixedText& operator=(std::string_view s) {
    assign(s);
    return *this;
  }

  void assign(std::string_view s) {
    std::size_t n = s.size() < N ? s.size() : N;
    if (n < s.size()) {
      // Do not split a multi-byte character: back up over continuation bytes.
      while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0u) == 0x80u) --n;
    }
    for (std::size_t i = 0; i < n; ++i) data_[i] = s[i];
    size_ = n;
  }
  std::string_view view() const { return {data_.data(), size_}; }
  bool empty() const { return size_ == 0; }
  static constexpr std::size_t capacity() { return N; }

 private:
  std::array<char, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace rimu::pipeline

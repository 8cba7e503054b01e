#include "drivers/xbus/expected.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

namespace rimu::xbus {

DecodeError::DecodeError(std::string_view text) : size_(std::min(text.size(), capacity)) {
  std::copy_n(text.data(), size_, text_.data());
  text_[size_] = '\0';
}

DecodeError DecodeError::format(const char* fmt, ...) {
  DecodeError e;
  std::va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(e.text_.data(), e.text_.size(), fmt, args);
  va_end(args);
  e.size_ = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), capacity);
  return e;
}

}  // namespace rimu::xbus

#pragma once
// Where the input stage hands the byte stream as decoded (the recorder's producer side).
#include <cstdint>
#include <span>

namespace rimu::pipeline {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  /// End of one read: hand over what is buffered.
  virtual void flush() {}
};

}  // namespace rimu::pipeline

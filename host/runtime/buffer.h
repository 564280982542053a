// A device buffer owned by RAII, with its size.
#pragma once

#include <cstddef>

#include "host/runtime/cl_handle.h"

namespace banet::runtime {

class Buffer {
 public:
  Buffer() = default;
  Buffer(MemHandle mem, std::size_t bytes) : mem_(std::move(mem)), bytes_(bytes) {}
  cl_mem get() const { return mem_.get(); }
  std::size_t bytes() const { return bytes_; }
  explicit operator bool() const { return static_cast<bool>(mem_); }

 private:
  MemHandle mem_;
  std::size_t bytes_ = 0;
};

}  // namespace banet::runtime

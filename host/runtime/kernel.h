// A cl_kernel with its name, and type-checked argument binding.
#pragma once

#include <CL/cl.h>

#include <string>
#include <type_traits>

#include "host/runtime/buffer.h"
#include "host/runtime/cl_error.h"
#include "host/runtime/cl_handle.h"

namespace banet::runtime {

class Kernel {
 public:
  Kernel() = default;
  Kernel(KernelHandle handle, std::string name)
      : handle_(std::move(handle)), name_(std::move(name)) {}
  cl_kernel get() const { return handle_.get(); }
  const std::string& name() const { return name_; }
  explicit operator bool() const { return static_cast<bool>(handle_); }

  // Binds every argument in order: Buffers as cl_mem, everything else by value.
  template <typename... Args>
  void setArgs(const Args&... args) const {
    cl_uint index = 0;
    (setArg(index++, args), ...);
  }

 private:
  void setArg(cl_uint index, const Buffer& buffer) const {
    cl_mem mem = buffer.get();
    check(clSetKernelArg(get(), index, sizeof(cl_mem), &mem), index);
  }
  template <typename T>
  void setArg(cl_uint index, const T& value) const {
    static_assert(std::is_trivially_copyable_v<T>, "kernel arguments must be plain values");
    check(clSetKernelArg(get(), index, sizeof(T), &value), index);
  }
  void check(cl_int err, cl_uint index) const {
    if (err != CL_SUCCESS)
      throw ClError(err, "clSetKernelArg(" + name_ + ", arg " + std::to_string(index) + ")");
  }

  KernelHandle handle_;
  std::string name_;
};

}  // namespace banet::runtime

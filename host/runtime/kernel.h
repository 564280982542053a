// A kernel of a built program, as the ops hold it: the Runtime owns the cl_kernel (one per
// program and kernel name, shared by every layer that uses it), this is a view with its
// name, the tile class it was built for, its work-group limits and type-checked argument
// binding. A Kernel must not outlive its Runtime.
#pragma once

#include "host/runtime/opencl.h"

#include <cstddef>
#include <string>
#include <type_traits>

#include "host/runtime/buffer.h"
#include "host/runtime/cl_error.h"
#include "host/runtime/kernel_config.h"

namespace banet::runtime {

// A tensor argument: TENSOR_IN(t) / TENSOR_OUT(t) in cl_kernels/common.clh is the memory
// object (buffer or image) followed by the tensor's height and width.
struct TensorArg {
  cl_mem mem = nullptr;
  cl_int h = 0;
  cl_int w = 0;
};

// CL_KERNEL_WORK_GROUP_SIZE and CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE.
struct KernelLimits {
  std::size_t max_work_group = 1;
  std::size_t preferred_multiple = 1;
  // reqd_work_group_size of a kernel that declares one (a local tile sized at build time:
  // cl_kernels/depthwise_conv.cl, kernel depthwise_project), else zeros:
  // CL_KERNEL_COMPILE_WORK_GROUP_SIZE.
  std::size_t required_local[3] = {0, 0, 0};
};

class Kernel {
 public:
  Kernel() = default;
  Kernel(cl_kernel kernel, std::string name, std::string variant, const KernelConfig& config,
         KernelLimits limits)
      : kernel_(kernel),
        name_(std::move(name)),
        variant_(std::move(variant)),
        config_(config),
        limits_(limits) {}
  cl_kernel get() const { return kernel_; }
  const std::string& name() const { return name_; }
  // The program's specialisation, e.g. "ACT=2 KSIZE=3 STRIDE=1 TW=4" (bench output).
  const std::string& variant() const { return variant_; }
  const KernelConfig& config() const { return config_; }  // resolved
  const KernelLimits& limits() const { return limits_; }
  explicit operator bool() const { return kernel_ != nullptr; }

  // Binds every argument in order: Buffers as cl_mem, TensorArgs as (mem, h, w), everything
  // else by value. The arguments are captured by the next enqueue, so a kernel shared by
  // several layers is bound and launched by one layer at a time (a Runtime is one thread's).
  template <typename... Args>
  void setArgs(const Args&... args) const {
    cl_uint index = 0;
    (setArg(index, args), ...);
  }

 private:
  void setArg(cl_uint& index, const Buffer& buffer) const {
    cl_mem mem = buffer.get();
    check(clSetKernelArg(kernel_, index, sizeof(cl_mem), &mem), index);
    ++index;
  }
  void setArg(cl_uint& index, const TensorArg& t) const {
    check(clSetKernelArg(kernel_, index, sizeof(cl_mem), &t.mem), index);
    check(clSetKernelArg(kernel_, index + 1, sizeof(cl_int), &t.h), index + 1);
    check(clSetKernelArg(kernel_, index + 2, sizeof(cl_int), &t.w), index + 2);
    index += 3;
  }
  template <typename T>
  void setArg(cl_uint& index, const T& value) const {
    static_assert(std::is_trivially_copyable_v<T>, "kernel arguments must be plain values");
    check(clSetKernelArg(kernel_, index, sizeof(T), &value), index);
    ++index;
  }
  void check(cl_int err, cl_uint index) const {
    if (err != CL_SUCCESS)
      throw ClError(err, "clSetKernelArg(" + name_ + ", arg " + std::to_string(index) + ")");
  }

  cl_kernel kernel_ = nullptr;
  std::string name_;
  std::string variant_;
  KernelConfig config_;
  KernelLimits limits_;
};

}  // namespace banet::runtime

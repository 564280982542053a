// RAII ownership of OpenCL objects: move-only, released exactly once.
#pragma once

#include <CL/cl.h>

#include <utility>

namespace banet {

template <typename T, cl_int (*Release)(T)>
class ClHandle {
 public:
  ClHandle() = default;
  // Takes ownership of an object the caller created (its reference count is ours).
  explicit ClHandle(T object) : object_(object) {}
  ~ClHandle() { reset(); }
  ClHandle(const ClHandle&) = delete;
  ClHandle& operator=(const ClHandle&) = delete;
  ClHandle(ClHandle&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
  ClHandle& operator=(ClHandle&& other) noexcept {
    if (this != &other) {
      reset();
      object_ = std::exchange(other.object_, nullptr);
    }
    return *this;
  }

  T get() const { return object_; }
  explicit operator bool() const { return object_ != nullptr; }
  // Destructors must not throw; a failing release has nothing useful to report.
  void reset() {
    if (object_ != nullptr) (void)Release(object_);
    object_ = nullptr;
  }

 private:
  T object_ = nullptr;
};

using ContextHandle = ClHandle<cl_context, clReleaseContext>;
using QueueHandle = ClHandle<cl_command_queue, clReleaseCommandQueue>;
using MemHandle = ClHandle<cl_mem, clReleaseMemObject>;
using ProgramHandle = ClHandle<cl_program, clReleaseProgram>;
using KernelHandle = ClHandle<cl_kernel, clReleaseKernel>;
using EventHandle = ClHandle<cl_event, clReleaseEvent>;

}  // namespace banet

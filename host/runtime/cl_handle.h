// RAII ownership of OpenCL objects: move-only, released exactly once.
#pragma once

#include "host/runtime/opencl.h"

#include <utility>

namespace banet {

// Release: a function object that gives up one reference (a functor rather than a function
// pointer, so the entry points may come from a table loaded at run time, opencl.h).
template <typename T, typename Release>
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
  // Gives up ownership: the caller now holds the reference (an event handed to the
  // application).
  T release() noexcept { return std::exchange(object_, nullptr); }
  explicit operator bool() const { return object_ != nullptr; }
  // Destructors must not throw; a failing release has nothing useful to report.
  void reset() {
    if (object_ != nullptr) (void)Release{}(object_);
    object_ = nullptr;
  }

 private:
  T object_ = nullptr;
};

#define BANET_CL_RELEASER(Name, Type, release)                       \
  struct Name {                                                      \
    cl_int operator()(Type object) const { return release(object); } \
  };
BANET_CL_RELEASER(ReleaseContext, cl_context, clReleaseContext)
BANET_CL_RELEASER(ReleaseQueue, cl_command_queue, clReleaseCommandQueue)
BANET_CL_RELEASER(ReleaseMem, cl_mem, clReleaseMemObject)
BANET_CL_RELEASER(ReleaseProgram, cl_program, clReleaseProgram)
BANET_CL_RELEASER(ReleaseKernel, cl_kernel, clReleaseKernel)
BANET_CL_RELEASER(ReleaseEvent, cl_event, clReleaseEvent)
#undef BANET_CL_RELEASER

using ContextHandle = ClHandle<cl_context, ReleaseContext>;
using QueueHandle = ClHandle<cl_command_queue, ReleaseQueue>;
using MemHandle = ClHandle<cl_mem, ReleaseMem>;
using ProgramHandle = ClHandle<cl_program, ReleaseProgram>;
using KernelHandle = ClHandle<cl_kernel, ReleaseKernel>;
using EventHandle = ClHandle<cl_event, ReleaseEvent>;

}  // namespace banet

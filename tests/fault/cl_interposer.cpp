// The OpenCL entry points libbanet uses: counted, forwarded to the ICD loader's, and failed
// on request (see cl_interposer.h).
#include "tests/fault/cl_interposer.h"

#include <CL/cl_ext.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

namespace cl_fault {
namespace {

struct State {
  std::mutex mutex;
  std::vector<Call> calls;
  long count = 0;  // failable calls since resetCalls
  bool record = true;
  long fail_at = -1;
  cl_int error = 0;
  std::string injected_call;
  cl_int injected_error = 0;
  std::map<const void*, long> references;           // object -> references we hold
  std::map<const void*, std::size_t> memory_bytes;  // buffers and images -> their size
};

State& state() {
  static State s;  // test-only: one interposer per process, like the symbols themselves
  return s;
}

// What the driver typically answers when this entry point fails for want of resources.
cl_int typicalError(const std::string& name) {
  if (name == "clGetPlatformIDs") return CL_PLATFORM_NOT_FOUND_KHR;
  if (name == "clGetDeviceIDs") return CL_DEVICE_NOT_FOUND;
  if (name == "clCreateBuffer" || name == "clCreateImage") return CL_MEM_OBJECT_ALLOCATION_FAILURE;
  if (name == "clBuildProgram") return CL_BUILD_PROGRAM_FAILURE;
  if (name == "clCreateContext" || name == "clCreateProgramWithSource")
    return CL_OUT_OF_HOST_MEMORY;
  if (name == "clCreateProgramWithBinary") return CL_INVALID_BINARY;
  return CL_OUT_OF_RESOURCES;
}

// Counts a failable call; its error when it is the armed one, else CL_SUCCESS.
cl_int inject(const char* name, const void* site) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  const long index = s.count++;
  if (s.record) s.calls.push_back(Call{name, site});
  if (index != s.fail_at) return CL_SUCCESS;
  s.injected_call = name;
  s.injected_error = s.error != 0 ? s.error : typicalError(name);
  return s.injected_error;
}

template <typename Object>
Object track(Object object) {
  if (object != nullptr) {
    std::lock_guard<std::mutex> lock(state().mutex);
    ++state().references[object];
  }
  return object;
}

cl_int trackEvent(cl_int status, cl_event* event) {
  if (status == CL_SUCCESS && event != nullptr) track(*event);
  return status;
}

cl_mem trackMemory(cl_mem mem, std::size_t bytes) {
  if (mem != nullptr) {
    std::lock_guard<std::mutex> lock(state().mutex);
    state().memory_bytes[mem] = bytes;
  }
  return track(mem);
}

std::size_t imageBytes(const cl_image_format* format, const cl_image_desc* desc) {
  std::size_t channels = 4, channel_bytes = 4;
  if (format != nullptr && format->image_channel_order == CL_R) channels = 1;
  if (format != nullptr && format->image_channel_data_type == CL_HALF_FLOAT) channel_bytes = 2;
  return desc == nullptr ? 0 : desc->image_width * desc->image_height * channels * channel_bytes;
}

void untrack(const void* object) {
  std::lock_guard<std::mutex> lock(state().mutex);
  auto found = state().references.find(object);
  if (found != state().references.end() && --found->second == 0) {
    state().references.erase(found);
    state().memory_bytes.erase(object);
  }
}

// The ICD loader, opened by name: the linker drops libOpenCL from this executable, whose
// own definitions satisfy every reference of libbanet.
void* icdLoader() {
  static void* const library = dlopen("libOpenCL.so.1", RTLD_NOW | RTLD_LOCAL);
  return library;
}

template <typename Function>
Function next(const char* name) {
  void* symbol = icdLoader() != nullptr ? dlsym(icdLoader(), name) : nullptr;
  if (symbol == nullptr) {
    std::fprintf(stderr, "cl_interposer: %s not found in libOpenCL.so.1: %s\n", name, dlerror());
    std::abort();
  }
  return reinterpret_cast<Function>(symbol);
}

}  // namespace

void resetCalls() {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.calls.clear();
  s.count = 0;
  s.fail_at = -1;
  s.error = 0;
  s.injected_call.clear();
  s.injected_error = 0;
}

void failCall(long index, cl_int error) {
  std::lock_guard<std::mutex> lock(state().mutex);
  state().fail_at = index;
  state().error = error;
}

const std::vector<Call>& calls() {
  return state().calls;
}

void recordCalls(bool record) {
  std::lock_guard<std::mutex> lock(state().mutex);
  state().record = record;
}
const std::string& injectedCall() {
  return state().injected_call;
}
cl_int injectedError() {
  return state().injected_error;
}

std::size_t liveObjects() {
  std::lock_guard<std::mutex> lock(state().mutex);
  return state().references.size();
}

std::size_t liveMemoryBytes() {
  std::lock_guard<std::mutex> lock(state().mutex);
  std::size_t total = 0;
  for (const auto& entry : state().memory_bytes) total += entry.second;
  return total;
}

}  // namespace cl_fault

// The real entry point, looked up once.
#define BANET_NEXT(fn) static const auto next_##fn = cl_fault::next<decltype(&::fn)>(#fn)
// Fails the call when armed: the error through errcode_ret, and no object.
#define BANET_INJECT_OBJECT(fn, errcode_ret)                                        \
  if (const cl_int injected = cl_fault::inject(#fn, __builtin_return_address(0))) { \
    if ((errcode_ret) != nullptr) *(errcode_ret) = injected;                        \
    return nullptr;                                                                 \
  }
#define BANET_INJECT_STATUS(fn) \
  if (const cl_int injected = cl_fault::inject(#fn, __builtin_return_address(0))) return injected;

extern "C" {

cl_int clGetPlatformIDs(cl_uint num_entries, cl_platform_id* platforms, cl_uint* num_platforms) {
  BANET_NEXT(clGetPlatformIDs);
  BANET_INJECT_STATUS(clGetPlatformIDs);
  return next_clGetPlatformIDs(num_entries, platforms, num_platforms);
}

cl_int clGetPlatformInfo(cl_platform_id platform, cl_platform_info name, size_t size, void* value,
                         size_t* size_ret) {
  BANET_NEXT(clGetPlatformInfo);
  BANET_INJECT_STATUS(clGetPlatformInfo);
  return next_clGetPlatformInfo(platform, name, size, value, size_ret);
}

cl_int clGetDeviceIDs(cl_platform_id platform, cl_device_type type, cl_uint num_entries,
                      cl_device_id* devices, cl_uint* num_devices) {
  BANET_NEXT(clGetDeviceIDs);
  BANET_INJECT_STATUS(clGetDeviceIDs);
  return next_clGetDeviceIDs(platform, type, num_entries, devices, num_devices);
}

cl_int clGetDeviceInfo(cl_device_id device, cl_device_info name, size_t size, void* value,
                       size_t* size_ret) {
  BANET_NEXT(clGetDeviceInfo);
  BANET_INJECT_STATUS(clGetDeviceInfo);
  return next_clGetDeviceInfo(device, name, size, value, size_ret);
}

cl_context clCreateContext(const cl_context_properties* properties, cl_uint num_devices,
                           const cl_device_id* devices,
                           void(CL_CALLBACK* notify)(const char*, const void*, size_t, void*),
                           void* user_data, cl_int* errcode_ret) {
  BANET_NEXT(clCreateContext);
  BANET_INJECT_OBJECT(clCreateContext, errcode_ret);
  return cl_fault::track(
      next_clCreateContext(properties, num_devices, devices, notify, user_data, errcode_ret));
}

cl_command_queue clCreateCommandQueue(cl_context context, cl_device_id device,
                                      cl_command_queue_properties properties, cl_int* errcode_ret) {
  BANET_NEXT(clCreateCommandQueue);
  BANET_INJECT_OBJECT(clCreateCommandQueue, errcode_ret);
  return cl_fault::track(next_clCreateCommandQueue(context, device, properties, errcode_ret));
}

cl_mem clCreateBuffer(cl_context context, cl_mem_flags flags, size_t size, void* host_ptr,
                      cl_int* errcode_ret) {
  BANET_NEXT(clCreateBuffer);
  BANET_INJECT_OBJECT(clCreateBuffer, errcode_ret);
  return cl_fault::trackMemory(next_clCreateBuffer(context, flags, size, host_ptr, errcode_ret),
                               size);
}

// A region of a buffer: its bytes are the parent's, so it is tracked as an object only.
cl_mem clCreateSubBuffer(cl_mem buffer, cl_mem_flags flags, cl_buffer_create_type type,
                         const void* info, cl_int* errcode_ret) {
  BANET_NEXT(clCreateSubBuffer);
  BANET_INJECT_OBJECT(clCreateSubBuffer, errcode_ret);
  return cl_fault::track(next_clCreateSubBuffer(buffer, flags, type, info, errcode_ret));
}

cl_mem clCreateImage(cl_context context, cl_mem_flags flags, const cl_image_format* format,
                     const cl_image_desc* desc, void* host_ptr, cl_int* errcode_ret) {
  BANET_NEXT(clCreateImage);
  BANET_INJECT_OBJECT(clCreateImage, errcode_ret);
  return cl_fault::trackMemory(
      next_clCreateImage(context, flags, format, desc, host_ptr, errcode_ret),
      cl_fault::imageBytes(format, desc));
}

cl_program clCreateProgramWithSource(cl_context context, cl_uint count, const char** strings,
                                     const size_t* lengths, cl_int* errcode_ret) {
  BANET_NEXT(clCreateProgramWithSource);
  BANET_INJECT_OBJECT(clCreateProgramWithSource, errcode_ret);
  return cl_fault::track(
      next_clCreateProgramWithSource(context, count, strings, lengths, errcode_ret));
}

cl_program clCreateProgramWithBinary(cl_context context, cl_uint num_devices,
                                     const cl_device_id* devices, const size_t* lengths,
                                     const unsigned char** binaries, cl_int* binary_status,
                                     cl_int* errcode_ret) {
  BANET_NEXT(clCreateProgramWithBinary);
  BANET_INJECT_OBJECT(clCreateProgramWithBinary, errcode_ret);
  return cl_fault::track(next_clCreateProgramWithBinary(context, num_devices, devices, lengths,
                                                        binaries, binary_status, errcode_ret));
}

cl_int clBuildProgram(cl_program program, cl_uint num_devices, const cl_device_id* devices,
                      const char* options, void(CL_CALLBACK* notify)(cl_program, void*),
                      void* user_data) {
  BANET_NEXT(clBuildProgram);
  BANET_INJECT_STATUS(clBuildProgram);
  return next_clBuildProgram(program, num_devices, devices, options, notify, user_data);
}

cl_int clGetProgramInfo(cl_program program, cl_program_info name, size_t size, void* value,
                        size_t* size_ret) {
  BANET_NEXT(clGetProgramInfo);
  BANET_INJECT_STATUS(clGetProgramInfo);
  return next_clGetProgramInfo(program, name, size, value, size_ret);
}

cl_int clGetProgramBuildInfo(cl_program program, cl_device_id device, cl_program_build_info name,
                             size_t size, void* value, size_t* size_ret) {
  BANET_NEXT(clGetProgramBuildInfo);
  BANET_INJECT_STATUS(clGetProgramBuildInfo);
  return next_clGetProgramBuildInfo(program, device, name, size, value, size_ret);
}

cl_kernel clCreateKernel(cl_program program, const char* name, cl_int* errcode_ret) {
  BANET_NEXT(clCreateKernel);
  BANET_INJECT_OBJECT(clCreateKernel, errcode_ret);
  return cl_fault::track(next_clCreateKernel(program, name, errcode_ret));
}

cl_int clSetKernelArg(cl_kernel kernel, cl_uint index, size_t size, const void* value) {
  BANET_NEXT(clSetKernelArg);
  BANET_INJECT_STATUS(clSetKernelArg);
  return next_clSetKernelArg(kernel, index, size, value);
}

cl_int clGetKernelWorkGroupInfo(cl_kernel kernel, cl_device_id device,
                                cl_kernel_work_group_info name, size_t size, void* value,
                                size_t* size_ret) {
  BANET_NEXT(clGetKernelWorkGroupInfo);
  BANET_INJECT_STATUS(clGetKernelWorkGroupInfo);
  return next_clGetKernelWorkGroupInfo(kernel, device, name, size, value, size_ret);
}

cl_int clEnqueueNDRangeKernel(cl_command_queue queue, cl_kernel kernel, cl_uint dims,
                              const size_t* offset, const size_t* global, const size_t* local,
                              cl_uint num_events, const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueNDRangeKernel);
  BANET_INJECT_STATUS(clEnqueueNDRangeKernel);
  return cl_fault::trackEvent(next_clEnqueueNDRangeKernel(queue, kernel, dims, offset, global,
                                                          local, num_events, wait_list, event),
                              event);
}

cl_int clEnqueueWriteBuffer(cl_command_queue queue, cl_mem buffer, cl_bool blocking, size_t offset,
                            size_t size, const void* ptr, cl_uint num_events,
                            const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueWriteBuffer);
  BANET_INJECT_STATUS(clEnqueueWriteBuffer);
  return cl_fault::trackEvent(next_clEnqueueWriteBuffer(queue, buffer, blocking, offset, size, ptr,
                                                        num_events, wait_list, event),
                              event);
}

cl_int clEnqueueReadBuffer(cl_command_queue queue, cl_mem buffer, cl_bool blocking, size_t offset,
                           size_t size, void* ptr, cl_uint num_events, const cl_event* wait_list,
                           cl_event* event) {
  BANET_NEXT(clEnqueueReadBuffer);
  BANET_INJECT_STATUS(clEnqueueReadBuffer);
  return cl_fault::trackEvent(next_clEnqueueReadBuffer(queue, buffer, blocking, offset, size, ptr,
                                                       num_events, wait_list, event),
                              event);
}

cl_int clEnqueueWriteBufferRect(cl_command_queue queue, cl_mem buffer, cl_bool blocking,
                                const size_t* buffer_origin, const size_t* host_origin,
                                const size_t* region, size_t buffer_row_pitch,
                                size_t buffer_slice_pitch, size_t host_row_pitch,
                                size_t host_slice_pitch, const void* ptr, cl_uint num_events,
                                const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueWriteBufferRect);
  BANET_INJECT_STATUS(clEnqueueWriteBufferRect);
  return cl_fault::trackEvent(
      next_clEnqueueWriteBufferRect(queue, buffer, blocking, buffer_origin, host_origin, region,
                                    buffer_row_pitch, buffer_slice_pitch, host_row_pitch,
                                    host_slice_pitch, ptr, num_events, wait_list, event),
      event);
}

cl_int clEnqueueReadBufferRect(cl_command_queue queue, cl_mem buffer, cl_bool blocking,
                               const size_t* buffer_origin, const size_t* host_origin,
                               const size_t* region, size_t buffer_row_pitch,
                               size_t buffer_slice_pitch, size_t host_row_pitch,
                               size_t host_slice_pitch, void* ptr, cl_uint num_events,
                               const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueReadBufferRect);
  BANET_INJECT_STATUS(clEnqueueReadBufferRect);
  return cl_fault::trackEvent(
      next_clEnqueueReadBufferRect(queue, buffer, blocking, buffer_origin, host_origin, region,
                                   buffer_row_pitch, buffer_slice_pitch, host_row_pitch,
                                   host_slice_pitch, ptr, num_events, wait_list, event),
      event);
}

cl_int clEnqueueWriteImage(cl_command_queue queue, cl_mem image, cl_bool blocking,
                           const size_t* origin, const size_t* region, size_t row_pitch,
                           size_t slice_pitch, const void* ptr, cl_uint num_events,
                           const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueWriteImage);
  BANET_INJECT_STATUS(clEnqueueWriteImage);
  return cl_fault::trackEvent(
      next_clEnqueueWriteImage(queue, image, blocking, origin, region, row_pitch, slice_pitch, ptr,
                               num_events, wait_list, event),
      event);
}

cl_int clEnqueueReadImage(cl_command_queue queue, cl_mem image, cl_bool blocking,
                          const size_t* origin, const size_t* region, size_t row_pitch,
                          size_t slice_pitch, void* ptr, cl_uint num_events,
                          const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueReadImage);
  BANET_INJECT_STATUS(clEnqueueReadImage);
  return cl_fault::trackEvent(
      next_clEnqueueReadImage(queue, image, blocking, origin, region, row_pitch, slice_pitch, ptr,
                              num_events, wait_list, event),
      event);
}

cl_int clEnqueueFillBuffer(cl_command_queue queue, cl_mem buffer, const void* pattern,
                           size_t pattern_size, size_t offset, size_t size, cl_uint num_events,
                           const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueFillBuffer);
  BANET_INJECT_STATUS(clEnqueueFillBuffer);
  return cl_fault::trackEvent(next_clEnqueueFillBuffer(queue, buffer, pattern, pattern_size, offset,
                                                       size, num_events, wait_list, event),
                              event);
}

cl_int clEnqueueFillImage(cl_command_queue queue, cl_mem image, const void* fill_color,
                          const size_t* origin, const size_t* region, cl_uint num_events,
                          const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueFillImage);
  BANET_INJECT_STATUS(clEnqueueFillImage);
  return cl_fault::trackEvent(next_clEnqueueFillImage(queue, image, fill_color, origin, region,
                                                      num_events, wait_list, event),
                              event);
}

cl_int clFinish(cl_command_queue queue) {
  BANET_NEXT(clFinish);
  BANET_INJECT_STATUS(clFinish);
  return next_clFinish(queue);
}

// Retains add a reference the library must give back (its objects from an application).
cl_int clRetainContext(cl_context context) {
  BANET_NEXT(clRetainContext);
  BANET_INJECT_STATUS(clRetainContext);
  const cl_int status = next_clRetainContext(context);
  if (status == CL_SUCCESS) cl_fault::track(context);
  return status;
}

cl_int clRetainCommandQueue(cl_command_queue queue) {
  BANET_NEXT(clRetainCommandQueue);
  BANET_INJECT_STATUS(clRetainCommandQueue);
  const cl_int status = next_clRetainCommandQueue(queue);
  if (status == CL_SUCCESS) cl_fault::track(queue);
  return status;
}

cl_int clGetContextInfo(cl_context context, cl_context_info name, size_t size, void* value,
                        size_t* size_ret) {
  BANET_NEXT(clGetContextInfo);
  BANET_INJECT_STATUS(clGetContextInfo);
  return next_clGetContextInfo(context, name, size, value, size_ret);
}

cl_int clGetCommandQueueInfo(cl_command_queue queue, cl_command_queue_info name, size_t size,
                             void* value, size_t* size_ret) {
  BANET_NEXT(clGetCommandQueueInfo);
  BANET_INJECT_STATUS(clGetCommandQueueInfo);
  return next_clGetCommandQueueInfo(queue, name, size, value, size_ret);
}

cl_int clGetMemObjectInfo(cl_mem mem, cl_mem_info name, size_t size, void* value,
                          size_t* size_ret) {
  BANET_NEXT(clGetMemObjectInfo);
  BANET_INJECT_STATUS(clGetMemObjectInfo);
  return next_clGetMemObjectInfo(mem, name, size, value, size_ret);
}

cl_int clGetImageInfo(cl_mem image, cl_image_info name, size_t size, void* value,
                      size_t* size_ret) {
  BANET_NEXT(clGetImageInfo);
  BANET_INJECT_STATUS(clGetImageInfo);
  return next_clGetImageInfo(image, name, size, value, size_ret);
}

cl_int clEnqueueBarrierWithWaitList(cl_command_queue queue, cl_uint num_events,
                                    const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueBarrierWithWaitList);
  BANET_INJECT_STATUS(clEnqueueBarrierWithWaitList);
  return cl_fault::trackEvent(
      next_clEnqueueBarrierWithWaitList(queue, num_events, wait_list, event), event);
}

cl_int clEnqueueMarkerWithWaitList(cl_command_queue queue, cl_uint num_events,
                                   const cl_event* wait_list, cl_event* event) {
  BANET_NEXT(clEnqueueMarkerWithWaitList);
  BANET_INJECT_STATUS(clEnqueueMarkerWithWaitList);
  return cl_fault::trackEvent(next_clEnqueueMarkerWithWaitList(queue, num_events, wait_list, event),
                              event);
}

cl_int clFlush(cl_command_queue queue) {
  BANET_NEXT(clFlush);
  BANET_INJECT_STATUS(clFlush);
  return next_clFlush(queue);
}

cl_int clWaitForEvents(cl_uint num_events, const cl_event* events) {
  BANET_NEXT(clWaitForEvents);
  BANET_INJECT_STATUS(clWaitForEvents);
  return next_clWaitForEvents(num_events, events);
}

cl_int clGetEventInfo(cl_event event, cl_event_info name, size_t size, void* value,
                      size_t* size_ret) {
  BANET_NEXT(clGetEventInfo);
  BANET_INJECT_STATUS(clGetEventInfo);
  return next_clGetEventInfo(event, name, size, value, size_ret);
}

cl_int clGetEventProfilingInfo(cl_event event, cl_profiling_info name, size_t size, void* value,
                               size_t* size_ret) {
  BANET_NEXT(clGetEventProfilingInfo);
  BANET_INJECT_STATUS(clGetEventProfilingInfo);
  return next_clGetEventProfilingInfo(event, name, size, value, size_ret);
}

// Releases are never failed (the library's destructors ignore their status by design);
// they only balance the object count.
#define BANET_RELEASE(fn, Type)                          \
  cl_int fn(Type object) {                               \
    BANET_NEXT(fn);                                      \
    const cl_int status = next_##fn(object);             \
    if (status == CL_SUCCESS) cl_fault::untrack(object); \
    return status;                                       \
  }
BANET_RELEASE(clReleaseContext, cl_context)
BANET_RELEASE(clReleaseCommandQueue, cl_command_queue)
BANET_RELEASE(clReleaseMemObject, cl_mem)
BANET_RELEASE(clReleaseProgram, cl_program)
BANET_RELEASE(clReleaseKernel, cl_kernel)
BANET_RELEASE(clReleaseEvent, cl_event)

}  // extern "C"

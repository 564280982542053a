#include "host/runtime/runtime.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include "host/runtime/auto_config.h"
#include "host/runtime/cl_error.h"
#include "host/runtime/kernel_source.h"
#include "host/runtime/launch_size.h"
#include "host/runtime/program_build.h"

namespace banet::runtime {
namespace {

std::string envOr(const std::string& value, const char* env) {
  if (!value.empty()) return value;
  const char* v = std::getenv(env);
  return v != nullptr ? v : "";
}

}  // namespace

// Shorter device times than this are not believed (takeLaunchRecords).
constexpr cl_ulong kMinLaunchNs = 100;

const char* timingSourceName(TimingSource s) {
  return s == TimingSource::kDevice ? "device" : s == TimingSource::kHost ? "host" : "n/a";
}

Runtime::Runtime(const RuntimeOptions& options)
    : options_(options), binary_cache_(options.cache_dir) {
  options_.kernel_dir = envOr(options.kernel_dir, "BANET_KERNEL_DIR");
  options_.config = envOr(options.config, "BANET_CONFIG");
  options_.whole_writes = options.whole_writes || envOr("", "BANET_WHOLE_WRITES") == "1";
  (void)parseConfigSpec(options_.config, {});  // a bad spec fails here, not at first use
  // Neither ocl-icd nor PoCL 3.1 set up platforms, devices and their first context
  // thread-safely (two threads creating their first Runtimes at once: one found no
  // platform, or PoCL returned a NULL device string). Creation is serialised; everything
  // after it runs in parallel.
  static std::mutex creation;
  const std::lock_guard<std::mutex> lock(creation);
  if (options.app_context != nullptr || options.app_device != nullptr ||
      options.app_queue != nullptr) {
    adoptApplicationObjects(options);
    return;
  }
  device_ = selectDevice(options.device);
  cl_int err = CL_SUCCESS;
  cl_context_properties props[] = {CL_CONTEXT_PLATFORM,
                                   reinterpret_cast<cl_context_properties>(device_.platform), 0};
  context_ = ContextHandle(clCreateContext(props, 1, &device_.device, nullptr, nullptr, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateContext");
  const cl_command_queue_properties qprops = options.profiling ? CL_QUEUE_PROFILING_ENABLE : 0;
  // clCreateCommandQueue is the 1.2 entry point; Adreno drivers of that era lack the 2.0 one.
  queue_ = QueueHandle(clCreateCommandQueue(context_.get(), device_.device, qprops, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateCommandQueue");
}

namespace {

// A query of an application's object: a failure means the object is not what it claims.
void checkApp(cl_int err, const std::string& what) {
  if (err != CL_SUCCESS) throw InvalidArgument(what + " (" + clErrorName(err) + ")");
}

}  // namespace

void Runtime::adoptApplicationObjects(const RuntimeOptions& options) {
  if (options.app_context == nullptr) throw InvalidArgument("the OpenCL context is NULL");
  if (options.app_device == nullptr) throw InvalidArgument("the OpenCL device is NULL");
  cl_uint count = 0;
  checkApp(
      clGetContextInfo(options.app_context, CL_CONTEXT_NUM_DEVICES, sizeof(count), &count, nullptr),
      "the OpenCL context is not a valid cl_context");
  std::vector<cl_device_id> devices(count);
  checkApp(clGetContextInfo(options.app_context, CL_CONTEXT_DEVICES,
                            devices.size() * sizeof(cl_device_id), devices.data(), nullptr),
           "the OpenCL context's devices cannot be read");
  device_ = deviceOf(options.app_device);
  if (std::find(devices.begin(), devices.end(), options.app_device) == devices.end())
    throw InvalidArgument("the OpenCL device " + device_.name + " is not a device of the context");
  checkApp(clRetainContext(options.app_context), "clRetainContext of the application's context");
  context_ = ContextHandle(options.app_context);  // our reference, released with the Runtime
  if (options.app_queue == nullptr) {
    cl_int err = CL_SUCCESS;
    const cl_command_queue_properties qprops = options.profiling ? CL_QUEUE_PROFILING_ENABLE : 0;
    queue_ = QueueHandle(clCreateCommandQueue(context_.get(), device_.device, qprops, &err));
    if (err != CL_SUCCESS) throw ClError(err, "clCreateCommandQueue");
    return;
  }
  cl_context queue_context = nullptr;
  cl_device_id queue_device = nullptr;
  cl_command_queue_properties props = 0;
  checkApp(clGetCommandQueueInfo(options.app_queue, CL_QUEUE_CONTEXT, sizeof(queue_context),
                                 &queue_context, nullptr),
           "the OpenCL queue is not a valid cl_command_queue");
  checkApp(clGetCommandQueueInfo(options.app_queue, CL_QUEUE_DEVICE, sizeof(queue_device),
                                 &queue_device, nullptr),
           "the OpenCL queue's device cannot be read");
  checkApp(
      clGetCommandQueueInfo(options.app_queue, CL_QUEUE_PROPERTIES, sizeof(props), &props, nullptr),
      "the OpenCL queue's properties cannot be read");
  if (queue_context != options.app_context)
    throw InvalidArgument("the OpenCL queue belongs to another context");
  if (queue_device != options.app_device)
    throw InvalidArgument("the OpenCL queue is on another device than " + device_.name);
  if ((props & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE) != 0)
    throw InvalidArgument(
        "the OpenCL queue is out-of-order: BANet-CL needs an in-order queue (its launches "
        "depend on each other)");
  if (options.profiling && (props & CL_QUEUE_PROFILING_ENABLE) == 0)
    throw Unsupported(
        "profiling needs a queue created with CL_QUEUE_PROFILING_ENABLE; the application's "
        "queue has none");
  checkApp(clRetainCommandQueue(options.app_queue),
           "clRetainCommandQueue of the application's queue");
  queue_ = QueueHandle(options.app_queue);
}

void Runtime::waitFor(cl_uint count, const cl_event* events) {
  if (count == 0) return;
  if (events == nullptr)
    throw InvalidArgument("a wait list of " + std::to_string(count) + " events is NULL");
  const cl_int err = clEnqueueBarrierWithWaitList(queue_.get(), count, events, nullptr);
  if (err == CL_INVALID_EVENT_WAIT_LIST || err == CL_INVALID_CONTEXT)
    throw InvalidArgument("the wait list holds an invalid event or one of another context (" +
                          clErrorName(err) + ")");
  if (err != CL_SUCCESS) throw ClError(err, "clEnqueueBarrierWithWaitList");
}

EventHandle Runtime::marker() {
  cl_event event = nullptr;
  BANET_CL_CHECK(clEnqueueMarkerWithWaitList(queue_.get(), 0, nullptr, &event));
  return EventHandle(event);
}

KernelConfig Runtime::defaultConfig(int max_cb) const {
  KernelConfig automatic = autoConfig(device_);
  if (max_cb > 0 && automatic.storage == Storage::kBuffer && automatic.cb > max_cb)
    automatic.cb = max_cb;
  return parseConfigSpec(options_.config, automatic);
}

KernelConfig Runtime::resolve(const KernelConfig& config) const {
  KernelConfig c = config;
  c.validate();
  if (c.muladd == MulAdd::kAuto) c.muladd = device_.fma_native ? MulAdd::kFma : MulAdd::kMad;
  if (c.tiles == TileClass::kAuto) c.tiles = autoConfig(device_).tiles;
  if (c.precision == Precision::kF16 && !c.fp16_emulated && !device_.fp16_compute)
    throw Unsupported("fp16 arithmetic needs the cl_khr_fp16 extension, which " + device_.name +
                      " (" + device_.platform_name + ") does not have; use fp16-storage or fp32");
  if (c.storage == Storage::kImage && !device_.image_support)
    throw Unsupported("image storage needs image support, which " + device_.name + " (" +
                      device_.platform_name + ") does not have; use buffer storage");
  return c;
}

cl_program Runtime::program(const std::string& family, const std::string& options) {
  const KernelSource src = loadKernelSource(family, options_.kernel_dir);
  const auto key = std::make_pair(src.hash, options);
  auto it = programs_.find(key);
  if (it != programs_.end()) return it->second.get();

  // -w (standard OpenCL): PoCL prints its compiler's warnings on stderr, e.g. -Wpsabi for
  // float16 on AVX2, "N warnings generated." per program in the users' terminal. The
  // kernels are held warning-free by clang -Werror in the fp16_offline tests instead.
  const std::string full_options = "-cl-std=CL1.2 -w " + options;
  ProgramHandle program;
  std::string cache_key;
  if (binary_cache_.enabled()) {
    cache_key = binaryCacheKey(device_, family, src.hash, full_options);
    program = programFromCache(cache_key, full_options);
  }
  if (!program) {
    program = buildFromSource(context_.get(), device_.device, family, src.text, full_options);
    ++program_builds_;
    if (binary_cache_.enabled()) storeInCache(cache_key, program.get());
  }
  cl_program raw = program.get();
  programs_.emplace(key, std::move(program));
  return raw;
}

ProgramHandle Runtime::programFromCache(const std::string& key, const std::string& options) {
  std::string problem;
  const auto binary = binary_cache_.load(key, problem);
  ProgramHandle program;
  if (binary) {
    program = buildFromBinary(context_.get(), device_.device, *binary, options, problem);
    if (!problem.empty()) problem = binary_cache_.pathFor(key) + " rejected: " + problem;
  }
  if (program) {
    ++cache_stats_.loaded;
  } else if (!problem.empty()) {
    ++cache_stats_.rejected;
    cache_stats_.last_problem = problem;
  }
  return program;
}

void Runtime::storeInCache(const std::string& key, cl_program program) {
  std::string problem;
  const std::vector<unsigned char> binary = programBinary(program, problem);
  if (!binary.empty() && binary_cache_.store(key, binary, problem)) {
    ++cache_stats_.stored;
    return;
  }
  cache_stats_.last_problem = problem;
}

Kernel Runtime::kernel(const std::string& family, const std::string& name,
                       const KernelConfig& config, const KernelDefines& defines) {
  const KernelConfig resolved = resolve(config);
  cl_program prog = program(family, kernelBuildOptions(resolved, defines));
  std::string variant;
  for (const auto& [key, value] : defines.values())
    variant += (variant.empty() ? "" : " ") + key + "=" + std::to_string(value);
  const auto key = std::make_pair(prog, name);
  auto it = kernels_.find(key);
  if (it == kernels_.end()) {
    cl_int err = CL_SUCCESS;
    KernelHandle handle(clCreateKernel(prog, name.c_str(), &err));
    if (err != CL_SUCCESS) throw ClError(err, "clCreateKernel(" + family + ".cl, " + name + ")");
    KernelLimits limits;
    BANET_CL_CHECK(clGetKernelWorkGroupInfo(handle.get(), device_.device, CL_KERNEL_WORK_GROUP_SIZE,
                                            sizeof(limits.max_work_group), &limits.max_work_group,
                                            nullptr));
    BANET_CL_CHECK(clGetKernelWorkGroupInfo(
        handle.get(), device_.device, CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE,
        sizeof(limits.preferred_multiple), &limits.preferred_multiple, nullptr));
    BANET_CL_CHECK(
        clGetKernelWorkGroupInfo(handle.get(), device_.device, CL_KERNEL_COMPILE_WORK_GROUP_SIZE,
                                 sizeof(limits.required_local), limits.required_local, nullptr));
    it = kernels_.emplace(key, KernelEntry{std::move(handle), limits}).first;
  }
  return Kernel(it->second.handle.get(), name, variant, resolved, it->second.limits);
}

Buffer Runtime::createBuffer(std::size_t bytes, cl_mem_flags flags, const void* src) {
  if (bytes == 0) throw InvalidArgument("cannot allocate a zero-byte device buffer");
  if (bytes > device_.max_alloc_bytes)
    throw InvalidArgument("buffer of " + std::to_string(bytes) + " bytes exceeds the device's " +
                          "max allocation of " + std::to_string(device_.max_alloc_bytes));
  cl_int err = CL_SUCCESS;
  MemHandle mem(clCreateBuffer(context_.get(), flags, bytes, const_cast<void*>(src), &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateBuffer(" + std::to_string(bytes) + " bytes)");
  allocated_bytes_ += bytes;
  return Buffer(std::move(mem), bytes);
}

Buffer Runtime::allocate(std::size_t bytes) {
  Buffer buffer = createBuffer(bytes, CL_MEM_READ_WRITE, nullptr);
  fillZero(buffer);
  return buffer;
}

Buffer Runtime::subBuffer(const Buffer& parent, std::size_t offset, std::size_t bytes) {
  if (bytes == 0 || offset + bytes > parent.bytes() || offset + bytes < offset)
    throw InvalidArgument("sub-buffer of " + std::to_string(bytes) + " bytes at " +
                          std::to_string(offset) + " outside its buffer of " +
                          std::to_string(parent.bytes()));
  const cl_buffer_region region{offset, bytes};
  cl_int err = CL_SUCCESS;
  MemHandle mem(clCreateSubBuffer(parent.get(), CL_MEM_READ_WRITE, CL_BUFFER_CREATE_TYPE_REGION,
                                  &region, &err));
  if (err != CL_SUCCESS)
    throw ClError(err, "clCreateSubBuffer(" + std::to_string(bytes) + " bytes at " +
                           std::to_string(offset) + ")");
  return Buffer(std::move(mem), bytes);
}

Buffer Runtime::upload(const void* src, std::size_t bytes) {
  if (src == nullptr) throw InvalidArgument("upload from a null host pointer");
  return createBuffer(bytes, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, src);
}

Buffer Runtime::createImage(std::size_t width, std::size_t height, bool half, cl_mem_flags flags,
                            const void* src) {
  if (!device_.image_support)
    throw Unsupported("image storage needs image support, which " + device_.name + " lacks");
  if (width == 0 || height == 0 || width > device_.image2d_max_width ||
      height > device_.image2d_max_height)
    throw InvalidArgument("image of " + std::to_string(width) + " x " + std::to_string(height) +
                          " texels is outside the device's image2d limit of " +
                          std::to_string(device_.image2d_max_width) + " x " +
                          std::to_string(device_.image2d_max_height) +
                          " (use buffer storage for this size)");
  const cl_image_format format{CL_RGBA,
                               static_cast<cl_channel_type>(half ? CL_HALF_FLOAT : CL_FLOAT)};
  cl_image_desc desc{};
  desc.image_type = CL_MEM_OBJECT_IMAGE2D;
  desc.image_width = width;
  desc.image_height = height;
  cl_int err = CL_SUCCESS;
  MemHandle mem(clCreateImage(context_.get(), flags, &format, &desc, const_cast<void*>(src), &err));
  const std::size_t bytes = width * height * 4 * (half ? 2 : 4);
  if (err != CL_SUCCESS)
    throw ClError(err, "clCreateImage(" + std::to_string(width) + " x " + std::to_string(height) +
                           (half ? " half" : " float") + " RGBA)");
  allocated_bytes_ += bytes;
  return Buffer(std::move(mem), bytes);
}

Buffer Runtime::allocateImage(std::size_t width, std::size_t height, bool half) {
  Buffer image = createImage(width, height, half, CL_MEM_READ_WRITE, nullptr);
  const cl_float4 zero{{0.0f, 0.0f, 0.0f, 0.0f}};
  const std::size_t origin[3] = {0, 0, 0}, region[3] = {width, height, 1};
  BANET_CL_CHECK(
      clEnqueueFillImage(queue_.get(), image.get(), &zero, origin, region, 0, nullptr, nullptr));
  return image;
}

Buffer Runtime::uploadImage(std::size_t width, std::size_t height, bool half, const void* src) {
  if (src == nullptr) throw InvalidArgument("image upload from a null host pointer");
  return createImage(width, height, half, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, src);
}

void Runtime::writeImage(const Buffer& image, std::size_t width, std::size_t height,
                         const void* src) {
  if (src == nullptr) throw InvalidArgument("image write from a null host pointer");
  const std::size_t origin[3] = {0, 0, 0}, region[3] = {width, height, 1};
  BANET_CL_CHECK(clEnqueueWriteImage(queue_.get(), image.get(), CL_TRUE, origin, region, 0, 0, src,
                                     0, nullptr, nullptr));
}

void Runtime::readImage(const Buffer& image, std::size_t width, std::size_t height, void* dst) {
  if (dst == nullptr) throw InvalidArgument("image read into a null host pointer");
  const std::size_t origin[3] = {0, 0, 0}, region[3] = {width, height, 1};
  BANET_CL_CHECK(clEnqueueReadImage(queue_.get(), image.get(), CL_TRUE, origin, region, 0, 0, dst,
                                    0, nullptr, nullptr));
}

void Runtime::fillBytes(const Buffer& buffer, unsigned char value, std::size_t bytes) {
  bytes = std::min(bytes, buffer.bytes());
  if (options_.whole_writes) {
    const std::vector<unsigned char> filled(bytes, value);
    BANET_CL_CHECK(clEnqueueWriteBuffer(queue_.get(), buffer.get(), CL_TRUE, 0, filled.size(),
                                        filled.data(), 0, nullptr, nullptr));
    return;
  }
  const cl_uchar pattern = value;
  BANET_CL_CHECK(clEnqueueFillBuffer(queue_.get(), buffer.get(), &pattern, sizeof(pattern), 0,
                                     bytes, 0, nullptr, nullptr));
}

void Runtime::write(const Buffer& dst, const void* src, std::size_t bytes, std::size_t offset) {
  if (src == nullptr) throw InvalidArgument("write from a null host pointer");
  if (offset + bytes > dst.bytes())
    throw InvalidArgument("write of " + std::to_string(bytes) + " bytes at " +
                          std::to_string(offset) + " overruns a buffer of " +
                          std::to_string(dst.bytes()));
  BANET_CL_CHECK(clEnqueueWriteBuffer(queue_.get(), dst.get(), CL_TRUE, offset, bytes, src, 0,
                                      nullptr, nullptr));
}

void Runtime::writeAsync(const Buffer& dst, const void* src, std::size_t bytes) {
  if (src == nullptr) throw InvalidArgument("write from a null host pointer");
  if (bytes > dst.bytes())
    throw InvalidArgument("write of " + std::to_string(bytes) + " bytes overruns a buffer of " +
                          std::to_string(dst.bytes()));
  BANET_CL_CHECK(
      clEnqueueWriteBuffer(queue_.get(), dst.get(), CL_FALSE, 0, bytes, src, 0, nullptr, nullptr));
}

EventHandle Runtime::readRowsAsync(const Buffer& src, void* dst, std::size_t row_bytes,
                                   std::size_t rows, std::size_t dst_stride) {
  if (dst == nullptr) throw InvalidArgument("read into a null host pointer");
  if (dst_stride < row_bytes) throw InvalidArgument("row stride less than a row");
  if (row_bytes * rows > src.bytes())
    throw InvalidArgument("read of " + std::to_string(rows) + " rows of " +
                          std::to_string(row_bytes) + " bytes past a buffer of " +
                          std::to_string(src.bytes()));
  cl_event event = nullptr;
  if (dst_stride == row_bytes) {
    BANET_CL_CHECK(clEnqueueReadBuffer(queue_.get(), src.get(), CL_FALSE, 0, row_bytes * rows, dst,
                                       0, nullptr, &event));
  } else {
    const std::size_t origin[3] = {0, 0, 0};
    const std::size_t region[3] = {row_bytes, rows, 1};
    BANET_CL_CHECK(clEnqueueReadBufferRect(queue_.get(), src.get(), CL_FALSE, origin, origin,
                                           region, row_bytes, 0, dst_stride, 0, dst, 0, nullptr,
                                           &event));
  }
  return EventHandle(event);
}

void Runtime::wait(const EventHandle& event, const std::string& what) {
  cl_event e = event.get();
  if (e == nullptr) throw InvalidArgument("wait for no event (" + what + ")");
  // A failed command makes clWaitForEvents report CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST;
  // the event's own status then says what failed.
  const cl_int waited = clWaitForEvents(1, &e);
  cl_int status = CL_COMPLETE;
  BANET_CL_CHECK(
      clGetEventInfo(e, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof(status), &status, nullptr));
  if (status < 0) throw ClError(status, what + " (a command of the pass failed on the device)");
  if (waited != CL_SUCCESS) throw ClError(waited, "clWaitForEvents(" + what + ")");
}

void Runtime::flush() {
  BANET_CL_CHECK(clFlush(queue_.get()));
}

void Runtime::read(const Buffer& src, void* dst, std::size_t bytes, std::size_t offset) {
  if (dst == nullptr) throw InvalidArgument("read into a null host pointer");
  if (offset + bytes > src.bytes())
    throw InvalidArgument("read of " + std::to_string(bytes) + " bytes at " +
                          std::to_string(offset) + " overruns a buffer of " +
                          std::to_string(src.bytes()));
  BANET_CL_CHECK(clEnqueueReadBuffer(queue_.get(), src.get(), CL_TRUE, offset, bytes, dst, 0,
                                     nullptr, nullptr));
}

void Runtime::launch(const Kernel& kernel, Range global, Range cpu_local,
                     const std::string& label) {
  if (global.dims != cpu_local.dims) throw InvalidArgument("global and local ranks differ");
  for (std::size_t i = 0; i < global.dims; ++i)
    if (cpu_local.size[i] == 0) throw InvalidArgument("local size of zero");
  const Range local = chooseLocalSize(device_, kernel, global, cpu_local);
  for (std::size_t i = 0; i < global.dims; ++i)
    global.size[i] = (global.size[i] + local.size[i] - 1) / local.size[i] * local.size[i];
  const bool record = options_.profiling;
  const bool by_host = record && host_timing_;
  cl_event event = nullptr;
  if (by_host) finish();  // time this launch alone
  const auto start = std::chrono::steady_clock::now();
  const cl_int err = clEnqueueNDRangeKernel(
      queue_.get(), kernel.get(), static_cast<cl_uint>(global.dims), nullptr, global.size,
      local.size, 0, nullptr, record && !by_host ? &event : nullptr);
  if (err != CL_SUCCESS) throw ClError(err, "clEnqueueNDRangeKernel(" + kernel.name() + ")");
  if (!record) return;
  LaunchRecord r{kernel.name(), label, kernel.variant(),   kernel.config(), global,
                 local,         NAN,   TimingSource::kNone};
  if (by_host) {
    finish();
    r.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    r.source = TimingSource::kHost;
  }
  pending_.push_back({std::move(r), EventHandle(event)});
}

void Runtime::finish() {
  BANET_CL_CHECK(clFinish(queue_.get()));
}

std::vector<LaunchRecord> Runtime::takeLaunchRecords() {
  finish();
  std::vector<LaunchRecord> out;
  bool plausible = true;
  cl_ulong previous_end = 0;
  for (auto& p : pending_) {
    if (p.event) {
      cl_ulong start = 0, end = 0;
      BANET_CL_CHECK(clGetEventProfilingInfo(p.event.get(), CL_PROFILING_COMMAND_START,
                                             sizeof(start), &start, nullptr));
      BANET_CL_CHECK(clGetEventProfilingInfo(p.event.get(), CL_PROFILING_COMMAND_END, sizeof(end),
                                             &end, nullptr));
      // An in-order queue runs launches one after another: each has a length, and none
      // starts before the previous one ended. No device finishes a launch in under
      // kMinLaunchNs (launch overhead alone is microseconds), which also catches rusticl's
      // fixed 2 -> 3 ns timestamps when a batch holds a single launch.
      if (end <= start || end - start < kMinLaunchNs || start < previous_end) plausible = false;
      previous_end = end;
      p.record.milliseconds = static_cast<double>(end - start) * 1e-6;
      p.record.source = TimingSource::kDevice;
    }
    out.push_back(p.record);
  }
  if (!plausible) {
    for (auto& r : out)
      if (r.source == TimingSource::kDevice) r.milliseconds = NAN, r.source = TimingSource::kNone;
    host_timing_ = true;
  }
  pending_.clear();
  return out;
}

}  // namespace banet::runtime

// One OpenCL device in use: context, in-order queue, program cache, buffers and launches.
// A Runtime is not thread-safe; use one per thread (they share nothing).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "host/runtime/binary_cache.h"
#include "host/runtime/buffer.h"
#include "host/runtime/cl_handle.h"
#include "host/runtime/device.h"
#include "host/runtime/kernel.h"
#include "host/runtime/kernel_config.h"

namespace banet::runtime {

struct RuntimeOptions {
  std::string device;      // selectDevice() spec; empty = env BANET_DEVICE, then auto
  bool profiling = false;  // CL_QUEUE_PROFILING_ENABLE and a record of every launch
  std::string kernel_dir;  // development override of the embedded kernels; empty = env
                           // BANET_KERNEL_DIR, then the embedded copies
  std::string cache_dir;   // program binaries are kept here across runs; empty = none
  std::string config;      // parseConfigSpec() overrides of defaultConfig(); empty = env
                           // BANET_CONFIG, then none (e.g. "gpu", "cb=4,storage=image")
  // Every host-to-buffer transfer as one whole clEnqueueWriteBuffer (also env
  // BANET_WHOLE_WRITES=1): zero fills write zeros, strided uploads are packed on the host
  // first. For Oclgrind --uninitialized, whose shadow memory sees neither fills nor the
  // rows of a rectangular write (tests/oclgrind). Slower; nothing else needs it.
  bool whole_writes = false;
  // An application's OpenCL objects to run on (banet_create_cl) instead of a context of the
  // Runtime's own: its context and a device of it, and optionally an in-order queue on them
  // (null: the Runtime creates one there). Retained for the Runtime's life, never released
  // beyond that; `device` is then ignored. Invalid objects throw InvalidArgument, an
  // out-of-order queue too; profiling needs the queue's CL_QUEUE_PROFILING_ENABLE.
  cl_context app_context = nullptr;
  cl_device_id app_device = nullptr;
  cl_command_queue app_queue = nullptr;
};

// What the on-disk binary cache did for this Runtime's programs.
struct BinaryCacheStats {
  std::size_t loaded = 0;    // programs built from a cached binary
  std::size_t rejected = 0;  // cache files found but unusable, rebuilt from source
  std::size_t stored = 0;    // binaries written after a source build
  std::string last_problem;  // why the last file was rejected or not written; "" if none
};

// Work sizes of up to three dimensions.
struct Range {
  std::size_t dims = 1;
  std::size_t size[3] = {1, 1, 1};
  Range(std::size_t x) : dims(1), size{x, 1, 1} {}
  Range(std::size_t x, std::size_t y) : dims(2), size{x, y, 1} {}
  Range(std::size_t x, std::size_t y, std::size_t z) : dims(3), size{x, y, z} {}
};

// Where a launch's time came from: the device's profiling events, the host clock around a
// waited-for launch (when the driver's timestamps are implausible), or nowhere.
enum class TimingSource { kDevice, kHost, kNone };
const char* timingSourceName(TimingSource s);  // "device", "host", "n/a"

// One kernel launch as measured (profiling only).
struct LaunchRecord {
  std::string kernel;
  std::string label;    // the caller's name for it (e.g. the layer)
  std::string variant;  // the kernel's specialisation macros
  KernelConfig config;  // the resolved config it was built for
  Range global{1};
  Range local{1};
  double milliseconds = 0;  // NaN when source is kNone
  TimingSource source = TimingSource::kNone;
};

class Runtime {
 public:
  explicit Runtime(const RuntimeOptions& options = {});
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  const DeviceInfo& device() const { return device_; }
  cl_context context() const { return context_.get(); }
  cl_command_queue queue() const { return queue_.get(); }
  // The configuration `auto` picks from the device's capabilities (autoConfig(), in
  // host/runtime/auto_config.h), its buffer channel block capped at `max_cb` when given (a
  // network's preference: model::preferredChannelBlock), then RuntimeOptions::config / env
  // BANET_CONFIG overrides (parseConfigSpec).
  KernelConfig defaultConfig(int max_cb = 0) const;
  // `config` with every kAuto filled in for this device. Throws Unsupported for what the
  // device cannot run (fp16 arithmetic without cl_khr_fp16, images without image support).
  KernelConfig resolve(const KernelConfig& config) const;

  // Built program for (family, options): from the in-process cache when possible, else
  // from the binary cache (cache_dir), else from source. Source build failures throw
  // ClError carrying the build log; binary-cache trouble never fails, it is counted.
  cl_program program(const std::string& family, const std::string& options);
  // The kernel `name` of `family` built for `config` (resolved here) and the op's
  // specialisation `defines`; one cl_kernel per (program, name), shared by its callers.
  Kernel kernel(const std::string& family, const std::string& name, const KernelConfig& config,
                const KernelDefines& defines = {});
  // Kernel objects created so far (one per program and kernel name).
  std::size_t kernelObjects() const { return kernels_.size(); }
  // Programs compiled from source (cache misses included).
  std::size_t programBuilds() const { return program_builds_; }
  const BinaryCacheStats& binaryCacheStats() const { return cache_stats_; }
  bool binaryCacheEnabled() const { return binary_cache_.enabled(); }

  Buffer allocate(std::size_t bytes);  // zero-filled
  // `bytes` of `parent` from `offset` (a multiple of DeviceInfo::base_addr_align_bytes) as a
  // buffer of its own: the memory plan's arena (host/model/arena_plan.h). Not an
  // allocation: allocatedBytes() does not count it.
  Buffer subBuffer(const Buffer& parent, std::size_t offset, std::size_t bytes);
  // A read-only buffer created holding a copy of `bytes` bytes of `src` (weights): one
  // call, where allocate + write would be three.
  Buffer upload(const void* src, std::size_t bytes);
  // An RGBA image2d of CL_FLOAT or CL_HALF_FLOAT texels, zero-filled; its bytes() are
  // width·height·4·(4 or 2). Throws InvalidArgument past the device's image limits.
  Buffer allocateImage(std::size_t width, std::size_t height, bool half);
  // A read-only image created holding tightly packed texels of `src`.
  Buffer uploadImage(std::size_t width, std::size_t height, bool half, const void* src);
  // Whole-image transfers of tightly packed texels (row after row).
  void writeImage(const Buffer& image, std::size_t width, std::size_t height, const void* src);
  void readImage(const Buffer& image, std::size_t width, std::size_t height, void* dst);
  void write(const Buffer& dst, const void* src, std::size_t bytes, std::size_t offset = 0);
  void read(const Buffer& src, void* dst, std::size_t bytes, std::size_t offset = 0);
  // Sets the first `bytes` of a buffer (all of it by default) to `value` / to zero;
  // enqueued, no wait (except with whole_writes).
  void fillBytes(const Buffer& buffer, unsigned char value, std::size_t bytes = SIZE_MAX);
  void fillZero(const Buffer& buffer, std::size_t bytes = SIZE_MAX) { fillBytes(buffer, 0, bytes); }
  // Enqueues a barrier on the events (an application's wait list) before what follows.
  void waitFor(cl_uint count, const cl_event* events);
  // A marker after everything enqueued so far: its event completes with them.
  EventHandle marker();

  // Non-blocking transfers, for frames in flight: each returns once the command is enqueued.
  // writeAsync reads `src` until the queue has passed it (wait for a later command, or
  // finish()). readRowsAsync reads `rows` rows of `row_bytes` bytes from the start of `src`
  // into `dst`, rows `dst_stride` bytes apart, and returns the read's event: `dst` holds
  // them once wait() on it returns.
  void writeAsync(const Buffer& dst, const void* src, std::size_t bytes);
  EventHandle readRowsAsync(const Buffer& src, void* dst, std::size_t row_bytes, std::size_t rows,
                            std::size_t dst_stride);
  // Waits for `event`; throws ClError (naming `what`) when its command, or one it waited
  // for, failed on the device.
  void wait(const EventHandle& event, const std::string& what);
  // Submits what is enqueued to the device without waiting (GPUs start no work before it).
  void flush();

  // Enqueues without waiting. `cpu_local` is the op's work-group for CPU-class kernels;
  // the local size used is chooseLocalSize()'s (launch_size.h). The global size is rounded
  // up to a multiple of it, so kernels must guard their ids.
  void launch(const Kernel& kernel, Range global, Range cpu_local, const std::string& label = {});
  void finish();

  // Launch records since the last call (profiling only); waits for the queue first. Device
  // timestamps that are implausible (under 100 ns, or overlapping on this in-order queue, as
  // rusticl's fixed 0/1/2/3 ns) are discarded (source kNone) and later launches are timed
  // on the host instead (each one waited for).
  std::vector<LaunchRecord> takeLaunchRecords();
  bool hostTiming() const { return host_timing_; }
  std::uint64_t allocatedBytes() const { return allocated_bytes_; }

 private:
  // A buffer / image as created, contents as `src` gives them (with CL_MEM_COPY_HOST_PTR)
  // or undefined; counted in allocatedBytes().
  Buffer createBuffer(std::size_t bytes, cl_mem_flags flags, const void* src);
  Buffer createImage(std::size_t width, std::size_t height, bool half, cl_mem_flags flags,
                     const void* src);
  void adoptApplicationObjects(const RuntimeOptions& options);
  ProgramHandle programFromCache(const std::string& key, const std::string& options);
  void storeInCache(const std::string& key, cl_program program);

  struct PendingLaunch {
    LaunchRecord record;
    EventHandle event;  // null when the launch was timed on the host
  };
  RuntimeOptions options_;
  DeviceInfo device_;
  ContextHandle context_;
  QueueHandle queue_;
  std::map<std::pair<std::uint64_t, std::string>, ProgramHandle> programs_;
  struct KernelEntry {
    KernelHandle handle;
    KernelLimits limits;
  };
  std::map<std::pair<cl_program, std::string>, KernelEntry> kernels_;
  bool host_timing_ = false;
  std::size_t program_builds_ = 0;
  BinaryCache binary_cache_;
  BinaryCacheStats cache_stats_;
  std::vector<PendingLaunch> pending_;
  std::uint64_t allocated_bytes_ = 0;
};

}  // namespace banet::runtime

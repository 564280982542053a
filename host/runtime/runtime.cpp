#include "host/runtime/runtime.h"

#include <cstdlib>
#include <mutex>

#include "host/runtime/cl_error.h"
#include "host/runtime/kernel_source.h"
#include "host/runtime/program_build.h"

namespace banet::runtime {
namespace {

std::string envOr(const std::string& value, const char* env) {
  if (!value.empty()) return value;
  const char* v = std::getenv(env);
  return v != nullptr ? v : "";
}

}  // namespace

Runtime::Runtime(const RuntimeOptions& options)
    : options_(options), binary_cache_(options.cache_dir) {
  options_.kernel_dir = envOr(options.kernel_dir, "BANET_KERNEL_DIR");
  // Neither ocl-icd nor PoCL 3.1 set up platforms, devices and their first context
  // thread-safely (two threads creating their first Runtimes at once: one found no
  // platform, or PoCL returned a NULL device string). Creation is serialised; everything
  // after it runs in parallel.
  static std::mutex creation;
  const std::lock_guard<std::mutex> lock(creation);
  device_ = selectDevice(options.device);
  cl_int err = CL_SUCCESS;
  cl_context_properties props[] = {CL_CONTEXT_PLATFORM,
                                   reinterpret_cast<cl_context_properties>(device_.platform), 0};
  context_ = ContextHandle(clCreateContext(props, 1, &device_.device, nullptr, nullptr, &err));
  BANET_CL_CHECK(err);
  const cl_command_queue_properties qprops = options.profiling ? CL_QUEUE_PROFILING_ENABLE : 0;
  // clCreateCommandQueue is the 1.2 entry point; Adreno drivers of that era lack the 2.0 one.
  queue_ = QueueHandle(clCreateCommandQueue(context_.get(), device_.device, qprops, &err));
  BANET_CL_CHECK(err);
}

KernelConfig Runtime::defaultConfig() const {
  KernelConfig config;
  // GPUs: one RGBA texel per block. CPUs: 16, measured fastest for the whole network
  // even on AVX2 (bench_layout, docs/layout.md).
  config.cb = device_.isGpu() ? 4 : 16;
  return config;
}

cl_program Runtime::program(const std::string& family, const std::string& options) {
  const KernelSource src = loadKernelSource(family, options_.kernel_dir);
  const auto key = std::make_pair(src.hash, options);
  auto it = programs_.find(key);
  if (it != programs_.end()) return it->second.get();

  const std::string full_options = "-cl-std=CL1.2 " + options;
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
                       const KernelConfig& config, const std::string& extra_options) {
  std::string options = config.buildOptions();
  if (!extra_options.empty()) options += " " + extra_options;
  cl_program prog = program(family, options);
  cl_int err = CL_SUCCESS;
  KernelHandle handle(clCreateKernel(prog, name.c_str(), &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateKernel(" + family + ".cl, " + name + ")");
  return Kernel(std::move(handle), name);
}

Buffer Runtime::allocate(std::size_t bytes) {
  if (bytes == 0) throw InvalidArgument("cannot allocate a zero-byte device buffer");
  if (bytes > device_.max_alloc_bytes)
    throw InvalidArgument("buffer of " + std::to_string(bytes) + " bytes exceeds the device's " +
                          "max allocation of " + std::to_string(device_.max_alloc_bytes));
  cl_int err = CL_SUCCESS;
  MemHandle mem(clCreateBuffer(context_.get(), CL_MEM_READ_WRITE, bytes, nullptr, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateBuffer(" + std::to_string(bytes) + " bytes)");
  Buffer buffer(std::move(mem), bytes);
  fillZero(buffer);
  allocated_bytes_ += bytes;
  return buffer;
}

void Runtime::fillZero(const Buffer& buffer) {
  const cl_uchar zero = 0;
  BANET_CL_CHECK(clEnqueueFillBuffer(queue_.get(), buffer.get(), &zero, sizeof(zero), 0,
                                     buffer.bytes(), 0, nullptr, nullptr));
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

void Runtime::read(const Buffer& src, void* dst, std::size_t bytes, std::size_t offset) {
  if (dst == nullptr) throw InvalidArgument("read into a null host pointer");
  if (offset + bytes > src.bytes())
    throw InvalidArgument("read of " + std::to_string(bytes) + " bytes at " +
                          std::to_string(offset) + " overruns a buffer of " +
                          std::to_string(src.bytes()));
  BANET_CL_CHECK(clEnqueueReadBuffer(queue_.get(), src.get(), CL_TRUE, offset, bytes, dst, 0,
                                     nullptr, nullptr));
}

void Runtime::launch(const Kernel& kernel, Range global, Range local, const std::string& label) {
  if (global.dims != local.dims) throw InvalidArgument("global and local ranks differ");
  for (std::size_t i = 0; i < global.dims; ++i) {
    if (local.size[i] == 0) throw InvalidArgument("local size of zero");
    global.size[i] = (global.size[i] + local.size[i] - 1) / local.size[i] * local.size[i];
  }
  cl_event event = nullptr;
  const bool record = options_.profiling;
  const cl_int err =
      clEnqueueNDRangeKernel(queue_.get(), kernel.get(), static_cast<cl_uint>(global.dims), nullptr,
                             global.size, local.size, 0, nullptr, record ? &event : nullptr);
  if (err != CL_SUCCESS) throw ClError(err, "clEnqueueNDRangeKernel(" + kernel.name() + ")");
  if (record) pending_.push_back({{kernel.name(), label, global, local, 0.0}, EventHandle(event)});
}

void Runtime::finish() {
  BANET_CL_CHECK(clFinish(queue_.get()));
}

std::vector<LaunchRecord> Runtime::takeLaunchRecords() {
  finish();
  std::vector<LaunchRecord> out;
  for (auto& p : pending_) {
    cl_ulong start = 0, end = 0;
    BANET_CL_CHECK(clGetEventProfilingInfo(p.event.get(), CL_PROFILING_COMMAND_START, sizeof(start),
                                           &start, nullptr));
    BANET_CL_CHECK(clGetEventProfilingInfo(p.event.get(), CL_PROFILING_COMMAND_END, sizeof(end),
                                           &end, nullptr));
    p.record.milliseconds = static_cast<double>(end - start) * 1e-6;
    out.push_back(p.record);
  }
  pending_.clear();
  return out;
}

}  // namespace banet::runtime

// The C functions of include/banet/banet.h over banet::model::Network. Each one catches
// every exception (host/api/error_status.h) and try-locks the context it uses
// (host/api/context.h), so a second thread gets BANET_BUSY at once.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "banet/banet.h"
#include "host/api/arguments.h"
#include "host/api/context.h"
#include "host/api/enum_value.h"
#include "host/api/error_status.h"
#include "host/api/struct_versions.h"
#include "host/api/test_hooks.h"

using banet::api::ContextLock;
using banet::api::fail;
using banet::api::guarded;

banet_context::banet_context(std::unique_ptr<banet::runtime::Runtime> rt, bool profiled,
                             const banet::KernelConfig& config,
                             const banet::model::SafeTensors& weights)
    : runtime(std::move(rt)),
      model(banet::model::Network::load(*runtime, weights, config)),
      profiling(profiled) {
  timings.struct_size = sizeof(timings);
  timings.source = BANET_TIMING_NONE;
}

banet_context::~banet_context() {
  // Frames in flight write the caller's outputs: they end before the context does.
  if (frames_in_flight.empty()) return;
  try {
    runtime->finish();
  } catch (const banet::Error&) {  // a broken queue: nothing more can be done here
  }
}

namespace banet::api {

void requireContext(const banet_context* context) {
  if (context == nullptr) throw InvalidArgument("context is NULL");
}

// Runtime creation is serialised inside Runtime itself (host/runtime/runtime.cpp). The
// configuration starts from the device's auto choice for the file's network (and env
// BANET_CONFIG), takes the options, and is resolved before anything is built: a device
// that cannot run it throws Unsupported.
banet_status createContext(const model::SafeTensors& weights, const ContextOptions& options,
                           banet_context** out) {
  auto rt = std::make_unique<runtime::Runtime>(options.runtime);
  const KernelConfig base = rt->defaultConfig(model::preferredChannelBlock(weights));
  const KernelConfig config = rt->resolve(requestedConfig(base, options.config));
  auto context =
      std::make_unique<banet_context>(std::move(rt), options.runtime.profiling, config, weights);
  context->max_frames_in_flight = static_cast<std::size_t>(options.max_frames_in_flight);
  *out = context.release();
  return BANET_OK;
}

std::string framesInFlight(const banet_context& c) {
  const std::size_t n = c.frames_in_flight.size();
  return std::to_string(n) + (n == 1 ? " frame is" : " frames are") +
         " in flight: banet_wait for them first";
}

namespace {

// banet_stage and model::Stage list the stages in one order.
static_assert(BANET_STAGE_COUNT == model::kStageCount);
static_assert(BANET_STAGE_FEATURES == static_cast<int>(model::Stage::kFeatures));
static_assert(BANET_STAGE_CORRELATION == static_cast<int>(model::Stage::kCorrelation));
static_assert(BANET_STAGE_ATTENTION == static_cast<int>(model::Stage::kAttention));
static_assert(BANET_STAGE_DETAIL_AGGREGATION == static_cast<int>(model::Stage::kDetailAggregation));
static_assert(BANET_STAGE_SMOOTH_AGGREGATION == static_cast<int>(model::Stage::kSmoothAggregation));
static_assert(BANET_STAGE_REGRESSION_UPSAMPLE ==
              static_cast<int>(model::Stage::kRegressionUpsample));

#define BANET_STRINGIFY2(x) #x
#define BANET_STRINGIFY(x) BANET_STRINGIFY2(x)
constexpr const char* kVersion = BANET_STRINGIFY(BANET_VERSION_MAJOR) "." BANET_STRINGIFY(
    BANET_VERSION_MINOR) "." BANET_STRINGIFY(BANET_VERSION_PATCH);

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Into a fixed char array of a public struct, truncated and zero-padded.
template <std::size_t N>
void copyString(char (&dst)[N], const std::string& src) {
  const std::size_t n = std::min(src.size(), sizeof(dst) - 1);
  std::memcpy(dst, src.data(), n);
  std::memset(dst + n, 0, sizeof(dst) - n);
}

// Stage times are sums of their launches' times; a stage with a launch of unknown time
// (runtime::TimingSource::kNone, NaN) is NaN. The pass's source is the one its timed
// launches share (the runtime switches from device to host timing between passes only).
void recordTimings(banet_context& c, double total_ms) {
  banet_timings t{};
  t.struct_size = sizeof(t);
  t.total_ms = total_ms;
  t.source = BANET_TIMING_NONE;
  if (c.profiling) {
    bool device = false, host = false;
    for (const runtime::LaunchRecord& r : c.runtime->takeLaunchRecords()) {
      double& stage = t.stage_ms[static_cast<int>(c.model.graph().stageOf(r.label))];
      if (r.source == runtime::TimingSource::kNone || std::isnan(r.milliseconds))
        stage = NAN;
      else
        stage += r.milliseconds;
      device = device || r.source == runtime::TimingSource::kDevice;
      host = host || r.source == runtime::TimingSource::kHost;
    }
    t.source = host ? BANET_TIMING_HOST : device ? BANET_TIMING_DEVICE : BANET_TIMING_NONE;
  }
  c.timings = t;
}

banet_precision precisionEnum(Precision p) {
  switch (p) {
    case Precision::kF32:
      return BANET_PRECISION_FP32;
    case Precision::kF16Storage:
      return BANET_PRECISION_FP16_STORAGE;
    case Precision::kF16:
      return BANET_PRECISION_FP16;
  }
  return BANET_PRECISION_FP32;
}

}  // namespace

void test::setComputeHook(banet_context* context, std::function<void()> hook) {
  context->compute_hook = std::move(hook);
}

}  // namespace banet::api

extern "C" {

void banet_options_init(banet_options* options) {
  if (options == nullptr) return;
  std::memset(options, 0, sizeof(*options));
  options->struct_size = sizeof(*options);
  options->device = BANET_DEVICE_AUTO;
  options->precision = BANET_PRECISION_FP32;
  options->cache_dir = nullptr;
  options->max_frames_in_flight = banet::api::kDefaultFramesInFlight;
}

void banet_outputs_init(banet_outputs* outputs) {
  if (outputs == nullptr) return;
  std::memset(outputs, 0, sizeof(*outputs));
  outputs->struct_size = sizeof(*outputs);
}

banet_status banet_create(const char* model_path, const banet_options* options,
                          banet_context** context) {
  if (context != nullptr) *context = nullptr;
  return guarded("banet_create", [&] {
    if (context == nullptr)
      throw banet::InvalidArgument("context is NULL (it receives the new one)");
    if (model_path == nullptr) throw banet::InvalidArgument("model_path is NULL");
    const banet::api::ContextOptions parsed = banet::api::contextOptions(options);
    return banet::api::createContext(banet::model::SafeTensors::fromFile(model_path), parsed,
                                     context);
  });
}

banet_status banet_create_from_memory(const void* data, size_t size, const banet_options* options,
                                      banet_context** context) {
  if (context != nullptr) *context = nullptr;
  return guarded("banet_create_from_memory", [&] {
    if (context == nullptr)
      throw banet::InvalidArgument("context is NULL (it receives the new one)");
    if (data == nullptr) throw banet::InvalidArgument("data is NULL");
    if (size == 0) throw banet::InvalidArgument("size is 0");
    const banet::api::ContextOptions parsed = banet::api::contextOptions(options);
    return banet::api::createContext(banet::model::SafeTensors::fromMemory(data, size), parsed,
                                     context);
  });
}

banet_status banet_compute(banet_context* context, const banet_image* left,
                           const banet_image* right, const banet_outputs* outputs) {
  return guarded("banet_compute", [&] {
    banet::api::requireContext(context);
    const ContextLock lock(*context);
    if (!lock.owned()) return fail(BANET_BUSY, std::string("banet_compute: ") + banet::api::kBusy);
    if (!context->frames_in_flight.empty())
      return fail(BANET_BUSY, "banet_compute: " + banet::api::framesInFlight(*context));
    if (context->compute_hook) context->compute_hook();
    const auto start = std::chrono::steady_clock::now();
    const banet::ops::HostImage l = banet::api::hostImage(left, "left");
    const banet::ops::HostImage r = banet::api::hostImage(right, "right");
    banet::api::requireSameSize(l, r);
    const banet::model::NetworkOutputs planes = banet::api::outputPlanes(outputs, l.width);
    // Drops the records of an earlier pass that failed half-way.
    if (context->profiling) context->runtime->takeLaunchRecords();
    context->model.compute(l, r, planes);
    banet::api::recordTimings(*context, banet::api::millisecondsSince(start));
    return BANET_OK;
  });
}

banet_status banet_submit(banet_context* context, const banet_image* left, const banet_image* right,
                          const banet_outputs* outputs, uint64_t* frame_id) {
  return guarded("banet_submit", [&] {
    banet::api::requireContext(context);
    const ContextLock lock(*context);
    if (!lock.owned()) return fail(BANET_BUSY, std::string("banet_submit: ") + banet::api::kBusy);
    if (context->frames_in_flight.size() >= context->max_frames_in_flight)
      return fail(BANET_BUSY, "banet_submit: " + banet::api::framesInFlight(*context) +
                                  " (options.max_frames_in_flight)");
    if (context->compute_hook) context->compute_hook();
    banet_context::FrameInFlight frame;
    frame.submitted = std::chrono::steady_clock::now();
    if (!context->spare_passes.empty()) {
      frame.pass = std::move(context->spare_passes.back());
      context->spare_passes.pop_back();
    }
    const banet::ops::HostImage l = banet::api::hostImage(left, "left");
    const banet::ops::HostImage r = banet::api::hostImage(right, "right");
    banet::api::requireSameSize(l, r);
    const banet::model::NetworkOutputs planes = banet::api::outputPlanes(outputs, l.width);
    if (context->profiling && context->frames_in_flight.empty())
      context->runtime->takeLaunchRecords();  // drops the records of a pass that failed
    context->model.submit(l, r, planes, frame.pass);
    frame.id = context->next_frame_id++;
    context->frames_in_flight.push_back(std::move(frame));
    if (frame_id != nullptr) *frame_id = context->frames_in_flight.back().id;
    return BANET_OK;
  });
}

banet_status banet_wait(banet_context* context, uint64_t* frame_id) {
  return guarded("banet_wait", [&] {
    banet::api::requireContext(context);
    const ContextLock lock(*context);
    if (!lock.owned()) return fail(BANET_BUSY, std::string("banet_wait: ") + banet::api::kBusy);
    if (context->frames_in_flight.empty())
      throw banet::InvalidArgument("no frame in flight (banet_submit one first)");
    // Out of flight before waiting: a frame that fails is over all the same.
    banet_context::FrameInFlight frame = std::move(context->frames_in_flight.front());
    context->frames_in_flight.pop_front();
    if (frame_id != nullptr) *frame_id = frame.id;
    try {
      context->model.wait(frame.pass);
    } catch (...) {
      context->recycle(std::move(frame.pass));
      throw;
    }
    context->recycle(std::move(frame.pass));
    banet::api::recordTimings(*context, banet::api::millisecondsSince(frame.submitted));
    return BANET_OK;
  });
}

void banet_destroy(banet_context* context) {
  delete context;
}

banet_status banet_get_device_info(const banet_context* context, banet_device_info* info) {
  return guarded("banet_get_device_info", [&] {
    banet::api::requireContext(context);
    if (info == nullptr) throw banet::InvalidArgument("info is NULL");
    banet::api::requireStructSize(info->struct_size, sizeof(banet_device_info), "info");
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_get_device_info: ") + banet::api::kBusy);
    const banet::runtime::DeviceInfo& d = context->runtime->device();
    // Only the fields of this version: a larger struct keeps its other bytes.
    banet::api::copyString(info->name, d.name);
    banet::api::copyString(info->vendor, d.vendor);
    banet::api::copyString(info->version, d.device_version);
    banet::api::copyString(info->driver, d.driver_version);
    info->is_gpu = d.isGpu() ? 1 : 0;
    info->compute_units = static_cast<int>(d.compute_units);
    info->global_memory_bytes = d.global_mem_bytes;
    info->fp16_compute = d.fp16_compute ? 1 : 0;
    return BANET_OK;
  });
}

banet_status banet_get_timings(const banet_context* context, banet_timings* timings) {
  return guarded("banet_get_timings", [&] {
    banet::api::requireContext(context);
    if (timings == nullptr) throw banet::InvalidArgument("timings is NULL");
    banet::api::requireStructSize(timings->struct_size, {banet::api::kTimingsSizeV0_1},
                                  sizeof(banet_timings), "timings");
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_get_timings: ") + banet::api::kBusy);
    timings->total_ms = context->timings.total_ms;
    std::copy(std::begin(context->timings.stage_ms), std::end(context->timings.stage_ms),
              timings->stage_ms);
    if (banet::api::holds(timings->struct_size, offsetof(banet_timings, source) + sizeof(int)))
      timings->source = context->timings.source;
    return BANET_OK;
  });
}

banet_status banet_get_cache_info(const banet_context* context, banet_cache_info* info) {
  return guarded("banet_get_cache_info", [&] {
    banet::api::requireContext(context);
    if (info == nullptr) throw banet::InvalidArgument("info is NULL");
    banet::api::requireStructSize(info->struct_size, sizeof(banet_cache_info), "info");
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_get_cache_info: ") + banet::api::kBusy);
    const banet::runtime::Runtime& rt = *context->runtime;
    const banet::runtime::BinaryCacheStats& stats = rt.binaryCacheStats();
    const auto count = [](std::size_t n) {
      return static_cast<int>(std::min<std::size_t>(n, INT_MAX));
    };
    info->enabled = rt.binaryCacheEnabled() ? 1 : 0;
    info->programs_loaded = count(stats.loaded);
    info->programs_compiled = count(rt.programBuilds());
    info->files_rejected = count(stats.rejected);
    info->files_written = count(stats.stored);
    const std::size_t n = std::min(stats.last_problem.size(), sizeof(info->last_problem) - 1);
    std::memcpy(info->last_problem, stats.last_problem.data(), n);
    info->last_problem[n] = '\0';
    return BANET_OK;
  });
}

banet_status banet_get_config_info(const banet_context* context, banet_config_info* info) {
  return guarded("banet_get_config_info", [&] {
    banet::api::requireContext(context);
    if (info == nullptr) throw banet::InvalidArgument("info is NULL");
    banet::api::requireStructSize(info->struct_size, sizeof(banet_config_info), "info");
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_get_config_info: ") + banet::api::kBusy);
    const banet::KernelConfig& c = context->model.config();
    info->precision = banet::api::precisionEnum(c.precision);
    info->fp16_emulated = c.fp16_emulated ? 1 : 0;
    info->storage =
        c.storage == banet::Storage::kImage ? BANET_STORAGE_IMAGE : BANET_STORAGE_BUFFER;
    info->channel_block = c.cb;
    info->muladd = c.muladd == banet::MulAdd::kFma   ? BANET_MULADD_FMA
                   : c.muladd == banet::MulAdd::kMad ? BANET_MULADD_MAD
                                                     : BANET_MULADD_AUTO;
    info->tiles = c.tiles == banet::TileClass::kGpu   ? BANET_TILES_GPU
                  : c.tiles == banet::TileClass::kCpu ? BANET_TILES_CPU
                                                      : BANET_TILES_AUTO;
    banet::api::copyString(info->name, c.name());
    return BANET_OK;
  });
}

banet_status banet_get_model_info(const banet_context* context, banet_model_info* info) {
  return guarded("banet_get_model_info", [&] {
    banet::api::requireContext(context);
    if (info == nullptr) throw banet::InvalidArgument("info is NULL");
    banet::api::requireStructSize(info->struct_size, sizeof(banet_model_info), "info");
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_get_model_info: ") + banet::api::kBusy);
    const std::string& name = context->model.graph().network;
    info->network = name == "banet-3d" ? BANET_NETWORK_3D : BANET_NETWORK_2D;
    banet::api::copyString(info->name, name);
    info->max_disparity = banet::model::Network::kMaxDisparity;
    info->disparity_planes = banet::model::Network::kDisparities;
    info->weight_values = context->model.weightValues();
    return BANET_OK;
  });
}

const char* banet_last_error(void) {
  return banet::api::lastError();
}

const char* banet_status_name(banet_status status) {
  switch (banet::api::enumValue(status)) {
    case BANET_OK:
      return "BANET_OK";
    case BANET_INVALID_ARGUMENT:
      return "BANET_INVALID_ARGUMENT";
    case BANET_MODEL_FILE:
      return "BANET_MODEL_FILE";
    case BANET_MODEL_FORMAT:
      return "BANET_MODEL_FORMAT";
    case BANET_DEVICE_NOT_FOUND:
      return "BANET_DEVICE_NOT_FOUND";
    case BANET_OPENCL_ERROR:
      return "BANET_OPENCL_ERROR";
    case BANET_OUT_OF_MEMORY:
      return "BANET_OUT_OF_MEMORY";
    case BANET_BUSY:
      return "BANET_BUSY";
    case BANET_INTERNAL:
      return "BANET_INTERNAL";
    case BANET_UNSUPPORTED:
      return "BANET_UNSUPPORTED";
    default:
      return "BANET_UNKNOWN_STATUS";
  }
}

const char* banet_stage_name(banet_stage stage) {
  const int value = banet::api::enumValue(stage);
  if (value < 0 || value >= BANET_STAGE_COUNT) return "unknown";
  return banet::model::stageName(static_cast<banet::model::Stage>(value));
}

const char* banet_precision_name(banet_precision precision) {
  switch (banet::api::enumValue(precision)) {
    case BANET_PRECISION_FP32:
      return "fp32";
    case BANET_PRECISION_FP16_STORAGE:
      return "fp16-storage";
    case BANET_PRECISION_FP16:
      return "fp16";
    default:
      return "unknown";
  }
}

const char* banet_storage_name(banet_storage storage) {
  switch (banet::api::enumValue(storage)) {
    case BANET_STORAGE_AUTO:
      return "auto";
    case BANET_STORAGE_BUFFER:
      return "buffer";
    case BANET_STORAGE_IMAGE:
      return "image";
    default:
      return "unknown";
  }
}

const char* banet_muladd_name(banet_muladd muladd) {
  switch (banet::api::enumValue(muladd)) {
    case BANET_MULADD_AUTO:
      return "auto";
    case BANET_MULADD_FMA:
      return "fma";
    case BANET_MULADD_MAD:
      return "mad";
    default:
      return "unknown";
  }
}

const char* banet_tiles_name(banet_tiles tiles) {
  switch (banet::api::enumValue(tiles)) {
    case BANET_TILES_AUTO:
      return "auto";
    case BANET_TILES_CPU:
      return "cpu";
    case BANET_TILES_GPU:
      return "gpu";
    default:
      return "unknown";
  }
}

const char* banet_timing_source_name(banet_timing_source source) {
  switch (banet::api::enumValue(source)) {
    case BANET_TIMING_DEVICE:
      return "device";
    case BANET_TIMING_HOST:
      return "host";
    default:
      return "n/a";
  }
}

const char* banet_version(void) {
  return banet::api::kVersion;
}

}  // extern "C"

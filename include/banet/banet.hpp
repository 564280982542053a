// BANet-CL C++ wrapper: header-only RAII over the C API of banet.h. Failures throw
// banet::Exception, which carries the banet_status and the message of banet_last_error().
//
//   banet::Context ctx = banet::Context::create("models/banet2d.safetensors");
//   std::vector<float> disparity = ctx.compute(left, right);  // banet_image pair
//
// A Context is movable, not copyable, and like the C context not re-entrant: a call while
// another thread uses it throws an Exception with status BANET_BUSY.
#ifndef BANET_BANET_HPP
#define BANET_BANET_HPP

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "banet/banet.h"

namespace banet {

class Exception : public std::runtime_error {
 public:
  Exception(banet_status status, const std::string& message)
      : std::runtime_error(std::string(banet_status_name(status)) + ": " + message),
        status_(status) {}
  banet_status status() const noexcept { return status_; }

 private:
  banet_status status_;
};

// Throws an Exception for any status but BANET_OK.
inline void check(banet_status status) {
  if (status != BANET_OK) throw Exception(status, banet_last_error());
}

inline banet_options defaultOptions() {
  banet_options options;
  banet_options_init(&options);
  return options;
}

// The dense planes of one compute(): width · height floats each, row after row.
struct Result {
  int width = 0, height = 0;
  std::vector<float> disparity;
  std::vector<float> confidence;  // empty unless asked for
  std::vector<float> attention;   // empty unless asked for
};

class Context {
 public:
  static Context create(const std::string& model_path,
                        const banet_options& options = defaultOptions()) {
    banet_context* raw = nullptr;
    check(banet_create(model_path.c_str(), &options, &raw));
    return Context(raw);
  }
  // The bytes are copied; the caller may free them on return.
  static Context createFromMemory(const void* data, std::size_t size,
                                  const banet_options& options = defaultOptions()) {
    banet_context* raw = nullptr;
    check(banet_create_from_memory(data, size, &options, &raw));
    return Context(raw);
  }

  // Takes ownership of a context from the C API (NULL gives an empty Context).
  explicit Context(banet_context* context) noexcept : context_(context) {}
  Context(Context&& other) noexcept : context_(std::exchange(other.context_, nullptr)) {}
  Context& operator=(Context&& other) noexcept {
    if (this != &other) {
      banet_destroy(context_);
      context_ = std::exchange(other.context_, nullptr);
    }
    return *this;
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context() { banet_destroy(context_); }

  // Into caller-allocated planes (banet_compute).
  void compute(const banet_image& left, const banet_image& right, const banet_outputs& outputs) {
    check(banet_compute(context_, &left, &right, &outputs));
  }
  // Into new dense planes; confidence and attention only when asked for.
  Result compute(const banet_image& left, const banet_image& right, bool confidence = false,
                 bool attention = false) {
    Result r;
    r.width = left.width;
    r.height = left.height;
    const std::size_t n =
        left.width > 0 && left.height > 0 ? static_cast<std::size_t>(left.width) * left.height : 0;
    const std::ptrdiff_t stride =
        static_cast<std::ptrdiff_t>(left.width > 0 ? left.width : 0) * sizeof(float);
    banet_outputs outputs;
    banet_outputs_init(&outputs);
    r.disparity.resize(n);
    outputs.disparity = {r.disparity.data(), stride};
    if (confidence) {
      r.confidence.resize(n);
      outputs.confidence = {r.confidence.data(), stride};
    }
    if (attention) {
      r.attention.resize(n);
      outputs.attention = {r.attention.data(), stride};
    }
    compute(left, right, outputs);
    return r;
  }

  // Asynchronous frames (banet_submit / banet_wait): the outputs' planes must outlive the
  // frame's wait. submit returns the frame's number; a full pipeline throws BANET_BUSY.
  std::uint64_t submit(const banet_image& left, const banet_image& right,
                       const banet_outputs& outputs) {
    std::uint64_t id = 0;
    check(banet_submit(context_, &left, &right, &outputs, &id));
    return id;
  }
  // Waits for the oldest frame in flight and returns its number; throws its failure.
  std::uint64_t wait() {
    std::uint64_t id = 0;
    check(banet_wait(context_, &id));
    return id;
  }

  banet_timings timings() const {
    banet_timings t{};
    t.struct_size = sizeof(t);
    check(banet_get_timings(context_, &t));
    return t;
  }
  banet_device_info deviceInfo() const {
    banet_device_info info{};
    info.struct_size = sizeof(info);
    check(banet_get_device_info(context_, &info));
    return info;
  }

  // The kernel configuration in use (the options resolved on the device).
  banet_config_info configInfo() const {
    banet_config_info info{};
    info.struct_size = sizeof(info);
    check(banet_get_config_info(context_, &info));
    return info;
  }

  // The network the model file holds (BANet-2D or BANet-3D) and its disparity range.
  banet_model_info modelInfo() const {
    banet_model_info info{};
    info.struct_size = sizeof(info);
    check(banet_get_model_info(context_, &info));
    return info;
  }

  banet_cache_info cacheInfo() const {
    banet_cache_info info{};
    info.struct_size = sizeof(info);
    check(banet_get_cache_info(context_, &info));
    return info;
  }

  banet_context* get() const noexcept { return context_; }
  // Gives up ownership: the caller must banet_destroy() the result.
  banet_context* release() noexcept { return std::exchange(context_, nullptr); }
  explicit operator bool() const noexcept { return context_ != nullptr; }

 private:
  banet_context* context_ = nullptr;
};

}  // namespace banet

#endif  // BANET_BANET_HPP

#include "stereo/stereo_net.h"

#include <cmath>
#include <cstdio>

#include "stereo/exit_codes.h"

namespace banet::stereo {
namespace {

banet_plane planeOf(cv::Mat& m) {
  banet_plane plane;
  plane.data = m.ptr<float>();
  plane.stride = static_cast<ptrdiff_t>(m.step);
  return plane;
}

}  // namespace

StereoNet::StereoNet(const std::string& model_path, const Options& options) {
  banet_options api;
  banet_options_init(&api);
  api.device = options.device.kind;
  api.platform_index = options.device.platform;
  api.device_index = options.device.device;
  api.precision = options.precision;
  api.channel_block = options.channel_block;
  api.storage = options.storage;
  api.muladd = options.muladd;
  api.tiles = options.tiles;
  api.config = options.config.c_str();  // "" is none
  api.profiling = options.timings ? 1 : 0;
  api.cache_dir = options.cache_dir.c_str();  // "" is no cache
  banet_context* context = nullptr;
  const banet_status status = banet_create(model_path.c_str(), &api, &context);
  // The tool checks its flags' syntax; what banet_create still rejects as an argument is
  // a configuration (--config, --cb with --storage, BANET_CONFIG): a usage error.
  if (status == BANET_INVALID_ARGUMENT)
    throw ToolError(kExitUsage,
                    std::string("the kernel configuration is not usable: ") + banet_last_error());
  check(status, "cannot load " + model_path);
  context_.reset(context);
}

StereoResult StereoNet::compute(const StereoPair& pair, bool confidence, bool attention) {
  StereoResult result;
  const cv::Size size = pair.left.size();
  result.disparity.create(size, CV_32FC1);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = planeOf(result.disparity);
  if (confidence) {
    result.confidence.create(size, CV_32FC1);
    outputs.confidence = planeOf(result.confidence);
  }
  if (attention) {
    result.attention.create(size, CV_32FC1);
    outputs.attention = planeOf(result.attention);
  }
  const banet_image left = toBanetImage(pair.left);
  const banet_image right = toBanetImage(pair.right);
  check(banet_compute(context_.get(), &left, &right, &outputs), "stereo computation failed");
  return result;
}

StereoResult StereoNet::submit(const StereoPair& pair) {
  StereoResult result;
  result.disparity.create(pair.left.size(), CV_32FC1);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = planeOf(result.disparity);
  const banet_image left = toBanetImage(pair.left);
  const banet_image right = toBanetImage(pair.right);
  check(banet_submit(context_.get(), &left, &right, &outputs, nullptr),
        "stereo computation failed");
  return result;  // cv::Mat shares its pixels: the planes stay where the frame writes them
}

void StereoNet::wait() {
  check(banet_wait(context_.get(), nullptr), "stereo computation failed");
}

std::string StereoNet::cacheReport(std::string* problem) const {
  banet_cache_info info{};
  info.struct_size = sizeof(info);
  check(banet_get_cache_info(context_.get(), &info), "cannot query the kernel cache");
  if (problem != nullptr) *problem = info.last_problem;
  if (info.enabled == 0) return {};
  return std::to_string(info.programs_loaded) + " program(s) loaded, " +
         std::to_string(info.programs_compiled) + " compiled" +
         (info.files_rejected > 0 ? ", " + std::to_string(info.files_rejected) + " rejected"
                                  : std::string());
}

void printCacheReport(const char* tool, const StereoNet& net, const std::string& cache_dir,
                      bool quiet) {
  if (cache_dir.empty()) return;
  std::string problem;
  const std::string report = net.cacheReport(&problem);
  if (!quiet)
    std::fprintf(stderr, "%s: kernel cache %s: %s\n", tool, cache_dir.c_str(), report.c_str());
  if (!problem.empty())
    std::fprintf(stderr, "%s: warning: kernel cache: %s\n", tool, problem.c_str());
}

std::string StereoNet::deviceDescription() const {
  banet_device_info info{};
  info.struct_size = sizeof info;
  check(banet_get_device_info(context_.get(), &info), "cannot query the device");
  return std::string(info.name) + " (" + info.vendor + ", " + info.version + ")";
}

std::string StereoNet::configDescription() const {
  banet_config_info c{};
  c.struct_size = sizeof c;
  check(banet_get_config_info(context_.get(), &c), "cannot query the configuration");
  return describeConfig(c);
}

banet_model_info StereoNet::modelInfo() const {
  banet_model_info m{};
  m.struct_size = sizeof m;
  check(banet_get_model_info(context_.get(), &m), "cannot query the model");
  return m;
}

std::string StereoNet::networkName() const {
  return modelInfo().network == BANET_NETWORK_3D ? "BANet-3D" : "BANet-2D";
}

std::string StereoNet::modelDescription() const {
  const banet_model_info m = modelInfo();
  char weights[32];
  std::snprintf(weights, sizeof weights, "%.1f M weights",
                static_cast<double>(m.weight_values) / 1e6);
  return networkName() + " (D = " + std::to_string(m.disparity_planes) + ", max disparity " +
         std::to_string(m.max_disparity) + " px, " + weights + ")";
}

std::string describeConfig(const banet_config_info& c) {
  std::string precision = banet_precision_name(c.precision);
  if (c.fp16_emulated) precision += " (emulated)";
  return precision + ", " + banet_storage_name(c.storage) + " storage, cb " +
         std::to_string(c.channel_block) + ", " + banet_muladd_name(c.muladd) + ", " +
         banet_tiles_name(c.tiles) + " tiles";
}

std::string StereoNet::lastTimings() const {
  banet_timings t{};
  t.struct_size = sizeof t;
  check(banet_get_timings(context_.get(), &t), "cannot read the timings");
  return formatTimings(t);
}

std::string formatTimings(const banet_timings& t) {
  char text[64];
  std::snprintf(text, sizeof text, "total %.1f ms", t.total_ms);
  std::string line = text;
  for (int s = 0; s < BANET_STAGE_COUNT; ++s) {
    const double ms = t.stage_ms[s];
    const char* name = banet_stage_name(static_cast<banet_stage>(s));
    if (std::isfinite(ms) && t.source != BANET_TIMING_NONE)
      std::snprintf(text, sizeof text, "%s %s %.1f ms", s == 0 ? ";" : ",", name, ms);
    else
      std::snprintf(text, sizeof text, "%s %s n/a", s == 0 ? ";" : ",", name);
    line += text;
  }
  switch (t.source) {
    case BANET_TIMING_DEVICE:
      return line + " (stage times: device timestamps)";
    case BANET_TIMING_HOST:
      return line + " (stage times: host clock, each launch waited for)";
    case BANET_TIMING_NONE:
      break;
  }
  return line + " (stage times: n/a, the driver gave no usable timestamps)";
}

}  // namespace banet::stereo

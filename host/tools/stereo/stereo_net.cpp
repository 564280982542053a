#include "stereo/stereo_net.h"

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
  api.profiling = options.timings ? 1 : 0;
  banet_context* context = nullptr;
  check(banet_create(model_path.c_str(), &api, &context), "cannot load " + model_path);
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

std::string StereoNet::deviceDescription() const {
  banet_device_info info{};
  info.struct_size = sizeof info;
  check(banet_get_device_info(context_.get(), &info), "cannot query the device");
  return std::string(info.name) + " (" + info.vendor + ", " + info.version + ")";
}

std::string StereoNet::lastTimings() const {
  banet_timings t{};
  t.struct_size = sizeof t;
  check(banet_get_timings(context_.get(), &t), "cannot read the timings");
  char text[64];
  std::snprintf(text, sizeof text, "total %.1f ms", t.total_ms);
  std::string line = text;
  for (int s = 0; s < BANET_STAGE_COUNT; ++s) {
    std::snprintf(text, sizeof text, "%s %s %.1f ms", s == 0 ? ";" : ",",
                  banet_stage_name(static_cast<banet_stage>(s)), t.stage_ms[s]);
    line += text;
  }
  return line;
}

}  // namespace banet::stereo

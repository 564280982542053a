// The network as banet_stereo uses it: one banet_context (public C API) and its calls,
// with every failure turned into a ToolError carrying the exit code of its status.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "banet/banet.h"
#include "stereo/image_io.h"
#include "stereo/options.h"

namespace banet::stereo {

struct StereoResult {
  cv::Mat disparity;   // CV_32FC1, pixels of the network's input
  cv::Mat confidence;  // CV_32FC1 in [0, 1] when asked for, else empty
  cv::Mat attention;   // CV_32FC1 in [0, 1] when asked for, else empty
};

class StereoNet {
 public:
  // Loads `model_path` on the device and precision of `options`.
  StereoNet(const std::string& model_path, const Options& options);

  StereoResult compute(const StereoPair& pair, bool confidence, bool attention);

  // "NAME (VENDOR, VERSION)" of the context's device.
  std::string deviceDescription() const;
  // "total 123.4 ms; features 50.1 ms, ..." of the last compute (stages with profiling).
  std::string lastTimings() const;

 private:
  struct Destroy {
    void operator()(banet_context* c) const { banet_destroy(c); }
  };
  std::unique_ptr<banet_context, Destroy> context_;
};

}  // namespace banet::stereo

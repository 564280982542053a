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
  // Asynchronous frames (banet_submit / banet_wait): submit enqueues the pair and returns
  // its result's planes, which wait() fills, oldest frame first. At most framesInFlight()
  // may be submitted and not yet waited for.
  StereoResult submit(const StereoPair& pair);
  void wait();
  static constexpr int framesInFlight() { return 2; }  // banet_options' default

  // "3 program(s) loaded, 8 compiled" when a cache_dir is in use, else ""; *problem gets
  // why the cache could not be used fully ("" if it could).
  std::string cacheReport(std::string* problem) const;
  // "NAME (VENDOR, VERSION)" of the context's device.
  std::string deviceDescription() const;
  // The configuration in use: "fp32, image storage, cb 4, mad, gpu tiles".
  std::string configDescription() const;
  // "BANet-3D (D = 48, max disparity 192 px, 3.7 M weights)": the network the model file
  // holds; networkName() is "BANet-2D" or "BANet-3D".
  std::string modelDescription() const;
  std::string networkName() const;
  // formatTimings() of the last compute (stages with profiling).
  std::string lastTimings() const;

 private:
  banet_model_info modelInfo() const;
  struct Destroy {
    void operator()(banet_context* c) const { banet_destroy(c); }
  };
  std::unique_ptr<banet_context, Destroy> context_;
};

// "fp32, image storage, cb 4, mad, gpu tiles" ("fp16 (emulated), ..." for emulation).
std::string describeConfig(const banet_config_info& config);

// "total 123.4 ms; features 50.1 ms, ... (stage times: device timestamps)": a stage whose
// time is unknown (NaN, or no source) is "n/a"; the source is "device timestamps",
// "host clock, ..." or "n/a, ...".
std::string formatTimings(const banet_timings& timings);

// After loading with a --cache-dir: "TOOL: kernel cache DIR: ..." unless quiet, and a
// warning (always) when the cache could not be used fully.
void printCacheReport(const char* tool, const StereoNet& net, const std::string& cache_dir,
                      bool quiet);

}  // namespace banet::stereo

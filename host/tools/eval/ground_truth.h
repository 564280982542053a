// Ground-truth disparity files and the --scale rule for them (docs/eval.md, "Ground truth").
// Every failure throws stereo::ToolError(kExitInput) naming the file.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "eval/eval_options.h"

namespace banet::eval {

struct GroundTruth {
  cv::Mat disparity;                  // CV_32FC1 in pixels, NaN where unknown
  GtFormat format = GtFormat::kAuto;  // the format it was read as (never kAuto)
};

// pfm: float pixels; kitti: 16-bit PNG, value / 256; png8: 8-bit PNG, value / png8_scale.
// kAuto picks by the file: .pfm, else a 16-bit one-channel image is kitti and an 8-bit
// one-channel image png8. 0, inf, NaN and negative values become NaN (unknown).
GroundTruth readGroundTruth(const std::string& path, GtFormat format, double png8_scale);

// The ground truth of an image pair evaluated at `scale`: resized to `size` with
// INTER_NEAREST and multiplied by `scale` (disparities shrink with the image). Each output
// pixel copies one input pixel, so unknown stays unknown and never mixes with known values.
cv::Mat scaleGroundTruth(const cv::Mat& gt, cv::Size size, double scale);

// Throws unless `gt` has the size of the left image as read (before --scale).
void checkGroundTruthSize(const cv::Mat& gt, cv::Size left, const std::string& gt_path,
                          const std::string& left_path);

}  // namespace banet::eval

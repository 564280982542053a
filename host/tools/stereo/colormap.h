// Colour pictures of a disparity map: the turbo colour map with a legend bar whose ticks
// are labelled in pixels, so a reader sees which colour is how many pixels.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereo/options.h"

namespace banet::stereo {

// The finite values' range rounded out to whole pixels (at least 1 px wide); {0, 1} if
// no value is finite.
ColorRange autoRange(const cv::Mat& disparity);

// BGR8 of `disparity` (CV_32FC1): lo blue ... hi red, clamped outside; black where the
// value is not finite.
cv::Mat colorize(const cv::Mat& disparity, ColorRange range);

// `colored` with a white column on the right: the colour bar from range.lo (bottom) to
// range.hi (top), 3 to 6 round-valued ticks and the title above it. The picture grows
// downwards for a short image so the legend stays legible.
cv::Mat withLegend(const cv::Mat& colored, ColorRange range, const std::string& title);

// Tick values for the legend: multiples of 1, 2 or 5 x 10^k inside [lo, hi], at most
// `max_ticks` of them, at least 2 when the range allows.
std::vector<double> legendTicks(ColorRange range, int max_ticks);

}  // namespace banet::stereo

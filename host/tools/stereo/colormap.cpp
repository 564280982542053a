#include "stereo/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace banet::stereo {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(0, 0, 0);
const cv::Scalar kPaper(255, 255, 255);

std::string tickLabel(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return text;
}

// Maps each value to 0..255 of the colour map; `valid` is 0 where the value is not finite.
cv::Mat levels(const cv::Mat& values, ColorRange range, cv::Mat* valid) {
  cv::Mat level(values.size(), CV_8UC1);
  *valid = cv::Mat(values.size(), CV_8UC1);
  const float span = range.hi - range.lo;
  for (int y = 0; y < values.rows; ++y) {
    const float* v = values.ptr<float>(y);
    auto* l = level.ptr<std::uint8_t>(y);
    auto* ok = valid->ptr<std::uint8_t>(y);
    for (int x = 0; x < values.cols; ++x) {
      ok[x] = std::isfinite(v[x]) ? 255 : 0;
      const float t = ok[x] ? std::clamp((v[x] - range.lo) / span, 0.f, 1.f) : 0.f;
      l[x] = static_cast<std::uint8_t>(std::lround(t * 255.f));
    }
  }
  return level;
}

}  // namespace

ColorRange autoRange(const cv::Mat& disparity) {
  CV_Assert(disparity.type() == CV_32FC1);
  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (!std::isfinite(d[x])) continue;
      lo = std::min(lo, d[x]);
      hi = std::max(hi, d[x]);
    }
  }
  if (!(lo <= hi)) return {0.f, 1.f};
  ColorRange range{std::floor(lo), std::ceil(hi)};
  if (range.hi <= range.lo) range.hi = range.lo + 1.f;
  return range;
}

cv::Mat colorize(const cv::Mat& disparity, ColorRange range) {
  CV_Assert(disparity.type() == CV_32FC1 && range.hi > range.lo);
  cv::Mat valid;
  const cv::Mat level = levels(disparity, range, &valid);
  cv::Mat colored;
  cv::applyColorMap(level, colored, cv::COLORMAP_TURBO);
  colored.setTo(cv::Scalar(0, 0, 0), valid == 0);
  return colored;
}

std::vector<double> legendTicks(ColorRange range, int max_ticks) {
  const double span = static_cast<double>(range.hi) - range.lo;
  const double raw = span / std::max(1, max_ticks - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade * 10;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (decade * m >= raw) {
      step = decade * m;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(range.lo / step - 1e-9) * step; t <= range.hi + step * 1e-9; t += step)
    ticks.push_back(t);
  return ticks;
}

cv::Mat withLegend(const cv::Mat& colored, ColorRange range, const std::string& title) {
  CV_Assert(colored.type() == CV_8UC3);
  // Text grows with the picture; at least ~10 px high so it stays legible when small.
  const double font_scale = std::clamp(colored.rows / 900.0, 0.4, 1.2);
  const int thickness = font_scale >= 0.7 ? 2 : 1;
  int baseline = 0;
  const cv::Size digit = cv::getTextSize("0", kFont, font_scale, thickness, &baseline);
  const int text_h = digit.height;
  const int pad = std::max(6, text_h);
  const int bar_w = std::max(12, 2 * text_h);
  const int tick_w = std::max(4, text_h / 2);

  const int height = std::max(colored.rows, 12 * text_h + 4 * pad);
  const int bar_top = 2 * pad + text_h;  // below the title
  const int bar_bottom = height - pad - text_h / 2;
  const int bar_h = bar_bottom - bar_top;

  const std::vector<double> ticks = legendTicks(range, std::clamp(bar_h / (3 * text_h), 2, 6));
  int label_w = 0;
  for (double t : ticks)
    label_w = std::max(
        label_w, cv::getTextSize(tickLabel(t), kFont, font_scale, thickness, &baseline).width);
  const int title_w = cv::getTextSize(title, kFont, font_scale, thickness, &baseline).width;
  const int column_w = std::max(title_w, bar_w + tick_w + pad / 2 + label_w) + 2 * pad;

  cv::Mat canvas(height, colored.cols + column_w, CV_8UC3, kPaper);
  colored.copyTo(canvas(cv::Rect(0, 0, colored.cols, colored.rows)));

  const int x0 = colored.cols + pad;
  cv::putText(canvas, title, cv::Point(x0, pad + text_h), kFont, font_scale, kInk, thickness,
              cv::LINE_AA);
  // The bar: the colour map from hi (top row) to lo (bottom row).
  cv::Mat ramp(bar_h, 1, CV_8UC1);
  for (int r = 0; r < bar_h; ++r)
    ramp.at<std::uint8_t>(r) =
        static_cast<std::uint8_t>(std::lround(255.0 * (bar_h - 1 - r) / std::max(1, bar_h - 1)));
  cv::Mat ramp_colored;
  cv::applyColorMap(ramp, ramp_colored, cv::COLORMAP_TURBO);
  cv::resize(ramp_colored, ramp_colored, cv::Size(bar_w, bar_h), 0, 0, cv::INTER_NEAREST);
  ramp_colored.copyTo(canvas(cv::Rect(x0, bar_top, bar_w, bar_h)));
  cv::rectangle(canvas, cv::Rect(x0 - 1, bar_top - 1, bar_w + 2, bar_h + 2), kInk,
                1);  // a frame around

  const double span = static_cast<double>(range.hi) - range.lo;
  for (double t : ticks) {
    const int y = bar_top + static_cast<int>(std::lround((range.hi - t) / span * (bar_h - 1)));
    cv::line(canvas, cv::Point(x0 + bar_w, y), cv::Point(x0 + bar_w + tick_w, y), kInk, thickness);
    cv::putText(canvas, tickLabel(t), cv::Point(x0 + bar_w + tick_w + pad / 2, y + text_h / 2),
                kFont, font_scale, kInk, thickness, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace banet::stereo

#include "bench/banet_bench/plot.h"

#include <stdexcept>

#ifdef BANET_BENCH_HAVE_OPENCV
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "bench/banet_bench/layer_cost.h"
#endif

namespace banet::bench {

#ifndef BANET_BENCH_HAVE_OPENCV

bool plotAvailable() {
  return false;
}
void writePlot(const BenchResult&, const std::string&) {
  throw std::runtime_error("banet_bench was built without OpenCV: no --plot");
}

#else

namespace {

constexpr int kWidth = 1400, kLabelWidth = 330, kBarHeight = 26, kTopKernels = 12;
const cv::Scalar kInk(30, 30, 30), kGrid(210, 210, 210);
// One colour per stage (BGR), readable on white.
const cv::Scalar kStageColours[kStages] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},
                                           {40, 39, 214},  {189, 103, 148}, {75, 86, 140}};

void text(cv::Mat& img, const std::string& s, int x, int y, double scale = 0.5,
          cv::Scalar colour = kInk) {
  cv::putText(img, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

int stageIndex(const std::string& name) {
  for (int i = 0; i < kStages; ++i)
    if (name == stageName(i)) return i;
  return kStages - 1;
}

}  // namespace

bool plotAvailable() {
  return true;
}

void writePlot(const BenchResult& b, const std::string& path) {
  const int n = static_cast<int>(b.sizes.size());
  const int height = 120 + n * (kBarHeight + 12) + 60 + n * (40 + kTopKernels * (kBarHeight - 6));
  cv::Mat img(height, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int plot_w = kWidth - kLabelWidth - 40;
  text(img,
       "banet_bench: " + b.device + ", " + b.config +
           ", times: " + timingSourceText(b.timing_source),
       20, 28, 0.6);
  text(img, "stages: share of the summed kernel time (label: median wall ms of compute)", 20, 56);
  int x = kLabelWidth;
  for (int i = 0; i < kStages; ++i) {  // legend
    cv::rectangle(img, {x, 68}, {x + 14, 82}, kStageColours[i], cv::FILLED);
    text(img, stageName(i), x + 18, 81, 0.42);
    x += 20 + static_cast<int>(std::string(stageName(i)).size()) * 8;
  }
  int y = 100;
  for (const SizeResult& s : b.sizes) {
    text(img, s.name() + fmt("  %.0f ms", s.median_ms), 20, y + 18);
    int x0 = kLabelWidth;
    for (const StageStat& g : s.stages) {
      // Unknown times (NaN) draw nothing.
      const int w = s.kernel_sum_ms > 0 && std::isfinite(g.ms)
                        ? static_cast<int>(plot_w * g.ms / s.kernel_sum_ms)
                        : 0;
      cv::rectangle(img, {x0, y}, {x0 + w, y + kBarHeight}, kStageColours[stageIndex(g.name)],
                    cv::FILLED);
      if (w > 40)
        text(img, fmt("%.0f%%", 100 * g.ms / s.kernel_sum_ms), x0 + 4, y + 18, 0.45,
             cv::Scalar(255, 255, 255));
      x0 += w;
    }
    y += kBarHeight + 12;
  }
  y += 30;
  for (const SizeResult& s : b.sizes) {
    text(img, s.name() + ": slowest launches (ms), colour = stage", 20, y);
    y += 14;
    std::vector<const KernelStat*> slow;
    for (const KernelStat& k : s.kernels) slow.push_back(&k);
    auto known = [](const KernelStat* k) { return std::isnan(k->median_ms) ? -1.0 : k->median_ms; };
    std::stable_sort(slow.begin(), slow.end(),
                     [&](const KernelStat* a, const KernelStat* c) { return known(a) > known(c); });
    const double longest = slow.empty() || !(known(slow.front()) > 0) ? 1 : slow.front()->median_ms;
    for (int i = 0; i < kTopKernels && i < static_cast<int>(slow.size()); ++i) {
      const KernelStat& k = *slow[i];
      const int w =
          std::max(1, static_cast<int>((plot_w - 80) * std::max(0.0, known(&k)) / longest));
      const int bar = kBarHeight - 8;
      text(img, k.label.substr(0, 40), 20, y + bar - 4, 0.42);
      cv::line(img, {kLabelWidth, y + bar + 1}, {kLabelWidth + plot_w, y + bar + 1}, kGrid);
      cv::rectangle(img, {kLabelWidth, y}, {kLabelWidth + w, y + bar},
                    kStageColours[stageIndex(k.stage)], cv::FILLED);
      text(img, std::isnan(k.median_ms) ? std::string("n/a") : fmt("%.2f", k.median_ms),
           kLabelWidth + w + 6, y + bar - 4, 0.42);
      y += bar + 2;
    }
    y += 26;
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write the plot to " + path);
}

#endif

}  // namespace banet::bench

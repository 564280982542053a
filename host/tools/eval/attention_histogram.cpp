#include "eval/attention_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace banet::eval {
namespace {

int binIndexOfEdge(double edge) {
  return std::clamp(static_cast<int>(std::lround(edge * AttentionHistogram::kBins)), 0,
                    AttentionHistogram::kBins);
}

}  // namespace

void AttentionHistogram::add(const cv::Mat& attention) {
  if (attention.type() != CV_32FC1)
    throw std::invalid_argument("attention histogram: the map is not one float channel");
  for (int y = 0; y < attention.rows; ++y) {
    const float* row = attention.ptr<float>(y);
    for (int x = 0; x < attention.cols; ++x) {
      const float a = row[x];
      if (std::isnan(a)) {
        ++nans_;
        continue;
      }
      const int bin = std::clamp(static_cast<int>(a * kBins), 0, kBins - 1);
      ++counts_[bin];
      sum_ += a;
    }
  }
  pixels_ += static_cast<long long>(attention.total());
}

AttentionHistogram& AttentionHistogram::operator+=(const AttentionHistogram& other) {
  for (int b = 0; b < kBins; ++b) counts_[b] += other.counts_[b];
  sum_ += other.sum_;
  pixels_ += other.pixels_;
  nans_ += other.nans_;
  return *this;
}

double AttentionHistogram::mean() const {
  const long long numbers = pixels_ - nans_;
  return numbers ? sum_ / numbers : 0.0;
}

double AttentionHistogram::share(int bin) const {
  return pixels_ ? 100.0 * counts_.at(bin) / pixels_ : 0.0;
}

double AttentionHistogram::shareBelow(double a) const {
  double s = 0;
  for (int b = 0; b < binIndexOfEdge(a); ++b) s += share(b);
  return s;
}

double AttentionHistogram::shareAbove(double a) const {
  double s = 0;
  for (int b = binIndexOfEdge(a); b < kBins; ++b) s += share(b);
  return s;
}

std::string describe(const AttentionHistogram& h) {
  char text[64];
  std::snprintf(text, sizeof text, "mean %.3f; < 0.1: %.1f %%, > 0.9: %.1f %%; bins", h.mean(),
                h.shareBelow(0.1), h.shareAbove(0.9));
  std::string line = text;
  for (int b = 0; b < AttentionHistogram::kBins; ++b) {
    std::snprintf(text, sizeof text, " %.1f", h.share(b));
    line += text;
  }
  if (h.nans() > 0) line += "; NaN: " + std::to_string(h.nans()) + " px";
  return line;
}

}  // namespace banet::eval

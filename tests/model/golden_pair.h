// The golden-test pair of the model tests: a reference file of tools/make_fixtures.py or
// tools/make_model_golden.py (left/right as float NCHW integers 0..255, disp, disp_f64) with
// its images as 8-bit RGB, a forward run of it, and error statistics.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "host/model/network.h"
#include "host/model/safetensors.h"
#include "tests/support/fixture_image.h"

namespace banet::model::test_golden {

inline std::string dataPath(const std::string& file) {
  return std::string(BANET_TEST_DATA_DIR) + "/" + file;
}

struct Pair {
  std::string size;  // "64x96": a label for messages
  SafeTensors file;
  int height = 0, width = 0;
  std::vector<std::uint8_t> left, right;  // tightly packed R, G, B

  // A fixture pair of tests/data by its size, banet2d_fixture_<size>.safetensors.
  explicit Pair(const std::string& s)
      : Pair(s, dataPath("banet2d_fixture_" + s + ".safetensors")) {}
  Pair(const std::string& label, const std::string& path)
      : size(label), file(SafeTensors::fromFile(path)) {
    const auto& shape = file.entry("left").shape;  // [1, 3, H, W]
    height = static_cast<int>(shape[2]);
    width = static_cast<int>(shape[3]);
    left = test::fixtureRgb8(file.floats("left"), height, width);
    right = test::fixtureRgb8(file.floats("right"), height, width);
  }
  ops::HostImage image(const std::vector<std::uint8_t>& rgb) const {
    return {width, height, static_cast<std::ptrdiff_t>(width) * 3, ops::PixelFormat::kRGB8,
            rgb.data()};
  }
};

inline std::vector<float> runDisparity(Network& model, const Pair& p) {
  std::vector<float> disp(static_cast<std::size_t>(p.height) * p.width);
  model.compute(p.image(p.left), p.image(p.right), disp.data(),
                static_cast<std::ptrdiff_t>(p.width * sizeof(float)));
  return disp;
}

struct ErrorStats {
  double max_abs = 0, mean_abs = 0;
};
inline ErrorStats errorStats(const std::vector<float>& actual, const std::vector<float>& expected) {
  ErrorStats s;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    const double e = std::fabs(static_cast<double>(actual[i]) - expected[i]);
    s.max_abs = std::max(s.max_abs, std::isnan(e) ? INFINITY : e);
    s.mean_abs += e;
  }
  s.mean_abs /= static_cast<double>(actual.size());
  return s;
}

inline double maxAbs(const std::vector<float>& v) {
  double m = 0;
  for (float x : v) m = std::max(m, std::fabs(static_cast<double>(x)));
  return m;
}

// An intermediate the golden tests compare, with its tolerance (a fraction of the
// reference's largest magnitude) and why it is that.
struct Check {
  const char* name;
  double tol;
  const char* why;
};

}  // namespace banet::model::test_golden

// The model the product ships (models/banet2d.safetensors, docs/training.md): it loads
// through the library, gives the PyTorch reference's numbers on a synthetic pair
// (tests/data/banet2d_shipped_golden.safetensors, tools/make_model_golden.py), and is a
// trained model, not random weights.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "host/model/network.h"
#include "tests/model/golden_pair.h"
#include "tests/support/test_support.h"

namespace banet::model {
namespace {

using test_golden::dataPath;
using test_golden::errorStats;
using test_golden::Pair;
using test_golden::runDisparity;

std::string shippedModelPath() {
  return std::string(BANET_TEST_DATA_DIR) + "/../../models/banet2d.safetensors";
}

const Pair& goldenPair() {
  static const Pair pair("shipped", dataPath("banet2d_shipped_golden.safetensors"));
  return pair;
}

Network& shippedModel() {
  return test::testLifetime("shipped f32_cb8", [] {
    return Network::load(test::testRuntime(), shippedModelPath(), {Precision::kF32, 8});
  });
}

// Max abs error <= 1e-3 px, as for the fixture weights (test_banet2d_golden.cpp): the
// reference is float32 and differs from its own float64 run by ~1e-5 px on this pair
// (make_model_golden.py prints it); ours differs from it by summation order only.
TEST(ShippedModel, DisparityMatchesPyTorch) {
  const Pair& p = goldenPair();
  const std::vector<float> disp = runDisparity(shippedModel(), p);
  const std::vector<float> want = p.file.floats("disp");
  const auto e = errorStats(disp, want);
  std::cout << "[shipped] " << p.height << "x" << p.width
            << " disparity vs PyTorch float32: max abs " << e.max_abs << " px, mean abs "
            << e.mean_abs << " px\n";
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {1e-3, 0}));
}

// Against the pair's ground truth (pixels with 0 < gt < 192, as in training): the shipped
// model scores 3.7 px on this pair (make_model_golden.py prints it), the untrained fixture
// weights 28.2 px, the earlier shipped models 11.8 px (2 400 steps) and 6.1 px (5 700 steps).
// The limit sits between the shipped model and the one before it: it fails for random or
// broken weights and for a regression to a shorter schedule, and leaves 1.3 px for the
// run-to-run spread of a retrained model.
constexpr double kShippedEpeLimitPx = 5.0;

TEST(ShippedModel, IsTrained) {
  const Pair& p = goldenPair();
  const std::vector<float> disp = runDisparity(shippedModel(), p);
  const std::vector<float> gt = p.file.floats("gt");
  double sum = 0;
  long valid = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (!(gt[i] > 0 && gt[i] < 192)) continue;
    sum += std::fabs(static_cast<double>(disp[i]) - gt[i]);
    ++valid;
  }
  ASSERT_GT(valid, 0);
  const double epe = sum / static_cast<double>(valid);
  std::cout << "[shipped] EPE against ground truth: " << epe << " px over " << valid << " pixels\n";
  EXPECT_LE(epe, kShippedEpeLimitPx);
}

// fp16 arithmetic (emulated: every multiply-add, epilogue and store rounded to half) with
// the trained model, whose activations are larger than the fixture weights', on the golden
// pair, on it with a flat grey band over the left 40% (textureless: the cost volume is flat
// and the softmax spreads) and on a pair that is flat everywhere. Every disparity must be
// finite, and close to the fp32 run of the same input. Measured (PoCL, f16e cb 8 against
// f32 cb 8, 2026-12-25, the model of run 3 in docs/training.md): max abs 0.19 / 0.39 /
// 0.12 px, mean abs 0.017 / 0.011 / 0.026 px (golden / flat band / all flat): the trained
// weights lose less to half's rounding than the untrained fixture weights
// (Banet2dGoldenF16: up to 2.4 px), and flat input adds no outliers. The limits are about
// 2.6x (max) and 2.8x (mean) the worst of the three.
constexpr double kF16ShippedMaxPx = 1.0;
constexpr double kF16ShippedMeanPx = 0.075;

TEST(ShippedModel, EmulatedFp16IsFiniteAndCloseAlsoOnFlatRegions) {
  KernelConfig f16 = {Precision::kF16, 8};
  f16.fp16_emulated = true;
  Network half = Network::load(test::testRuntime(), shippedModelPath(), f16);
  Pair banded = goldenPair(), flat = goldenPair();
  const int band = banded.width * 2 / 5;
  for (int y = 0; y < banded.height; ++y)
    for (int x = 0; x < band; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const std::size_t i = (static_cast<std::size_t>(y) * banded.width + x) * 3 + ch;
        banded.left[i] = banded.right[i] = 128;
      }
  std::fill(flat.left.begin(), flat.left.end(), std::uint8_t{128});
  std::fill(flat.right.begin(), flat.right.end(), std::uint8_t{128});

  struct Case {
    const char* name;
    const Pair* pair;
  };
  for (const Case& c :
       {Case{"golden pair", &goldenPair()}, Case{"flat band", &banded}, Case{"all flat", &flat}}) {
    const std::vector<float> want = runDisparity(shippedModel(), *c.pair);
    const std::vector<float> got = runDisparity(half, *c.pair);
    for (float d : got) ASSERT_TRUE(std::isfinite(d)) << c.name << ": fp16 gave " << d;
    const auto e = errorStats(got, want);
    double band_max = 0;  // the flat band alone (the first 40% of columns)
    for (int y = 0; y < c.pair->height; ++y)
      for (int x = 0; x < band; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * c.pair->width + x;
        band_max = std::max(band_max, std::fabs(static_cast<double>(got[i]) - want[i]));
      }
    std::cout << "[shipped] fp16-emulated vs fp32, " << c.name << ": max abs " << e.max_abs
              << " px (left 40%: " << band_max << "), mean abs " << e.mean_abs << " px\n";
    EXPECT_LE(e.max_abs, kF16ShippedMaxPx) << c.name;
    EXPECT_LE(e.mean_abs, kF16ShippedMeanPx) << c.name;
  }
}

}  // namespace
}  // namespace banet::model

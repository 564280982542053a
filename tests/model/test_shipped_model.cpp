// The model the product ships (models/banet2d.safetensors, docs/training.md): it loads
// through the library, gives the PyTorch reference's numbers on a synthetic pair
// (tests/data/banet2d_shipped_golden.safetensors, tools/make_model_golden.py), and is a
// trained model, not random weights.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "host/model/banet2d.h"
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

Banet2d& shippedModel() {
  return test::testLifetime("shipped f32_cb8", [] {
    return Banet2d::load(test::testRuntime(), shippedModelPath(), {Precision::kF32, 8});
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
// model scores 6.1 px on this pair (make_model_golden.py prints it), the untrained fixture
// weights 28.2 px, the first shipped model (2 400 steps) 11.8 px. The limit sits between
// the shipped and the first: it fails for random or broken weights and for a regression to
// the shorter schedule, and leaves room for the run-to-run spread of a retrained model.
constexpr double kShippedEpeLimitPx = 10.0;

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

}  // namespace
}  // namespace banet::model

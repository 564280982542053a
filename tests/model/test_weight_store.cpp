// Tests of the weight binding helpers (host/model/weight_store.cpp): key spellings and
// BatchNorm folding against a direct evaluation of conv → BN.
#include "host/model/weight_store.h"

#include <gtest/gtest.h>

#include <cmath>

namespace banet::model {
namespace {

TEST(WeightStore, CanonicalKeys) {
  EXPECT_EQ(canonicalKey("module.fnet.conv_stem.weight", false), "fnet.conv_stem.weight");
  EXPECT_EQ(canonicalKey("fnet.conv_stem.weight", false), "fnet.conv_stem.weight");
  EXPECT_EQ(canonicalKey("module.fnet.block3.0.2.bn1.bias", true), "fnet.block3.3.2.bn1.bias");
  EXPECT_EQ(canonicalKey("fnet.block3.1.0.conv_pw.weight", true), "fnet.block3.4.0.conv_pw.weight");
  EXPECT_EQ(canonicalKey("fnet.block3.1.0.conv_pw.weight", false),
            "fnet.block3.1.0.conv_pw.weight");
  EXPECT_EQ(canonicalKey("fnet.block3.12.x", true), "fnet.block3.12.x");  // not a stage index
  EXPECT_EQ(canonicalKey("cost_agg0.conv1.pwconv.0.weight", true),
            "cost_agg0.conv1.pwconv.0.weight");
}

// out[o] = Σ_i w[o][i]·x[i] + b[o], then BN per output channel, evaluated in double.
double convBn(const std::vector<float>& w, const std::vector<float>& b, const BatchNorm& bn,
              const std::vector<float>& x, int o, int n_in) {
  double acc = b.empty() ? 0.0 : b[o];
  for (int i = 0; i < n_in; ++i) acc += static_cast<double>(w[o * n_in + i]) * x[i];
  return (acc - bn.mean[o]) / std::sqrt(static_cast<double>(bn.var[o]) + kBatchNormEps) *
             bn.gamma[o] +
         bn.beta[o];
}

const BatchNorm kBn{{0.5f, 2.0f}, {0.25f, -1.0f}, {0.1f, -0.3f}, {4.0f, 0.0f}};  // var 0 allowed

TEST(WeightStore, FoldsBatchNormAlongConvOutputs) {
  // conv weight [cout = 2][cin = 3][1][1] with its own bias
  std::vector<float> w = {1, 2, 3, -1, 0.5f, 4};
  std::vector<float> b = {0.5f, -2};
  const std::vector<float> w0 = w, b0 = b, x = {0.3f, -1.2f, 2.0f};
  foldBatchNorm(w, {2, 3, 1, 1}, 0, b, kBn, "bn");
  for (int o = 0; o < 2; ++o) {
    double folded = b[o];
    for (int i = 0; i < 3; ++i) folded += static_cast<double>(w[o * 3 + i]) * x[i];
    const double want = convBn(w0, b0, kBn, x, o, 3);
    EXPECT_NEAR(folded, want, 1e-6 * (1 + std::fabs(want)));  // float32 rounding of w', b'
  }
}

TEST(WeightStore, FoldsBatchNormAlongTransposedConvOutputs) {
  // transposed weight [cin = 3][cout = 2][1][1], no bias: BN runs along dimension 1
  std::vector<float> w = {1, -1, 2, 0.5f, 3, 4};
  std::vector<float> b;
  const std::vector<float> w0 = w, x = {0.3f, -1.2f, 2.0f};
  foldBatchNorm(w, {3, 2, 1, 1}, 1, b, kBn, "bn");
  ASSERT_EQ(b.size(), 2u);
  for (int o = 0; o < 2; ++o) {
    // as a plain conv: w_conv[o][i] = w_t[i][o]
    std::vector<float> wc(6);
    for (int i = 0; i < 3; ++i) wc[o * 3 + i] = w0[i * 2 + o];
    double folded = b[o];
    for (int i = 0; i < 3; ++i) folded += static_cast<double>(w[i * 2 + o]) * x[i];
    const double want = convBn(wc, {}, kBn, x, o, 3);
    EXPECT_NEAR(folded, want, 1e-6 * (1 + std::fabs(want)));
  }
}

TEST(WeightStore, RejectsNegativeVariance) {
  std::vector<float> w = {1, 2}, b;
  BatchNorm bn{{1, 1}, {0, 0}, {0, 0}, {1, -0.5f}};
  EXPECT_THROW(foldBatchNorm(w, {2, 1, 1, 1}, 0, b, bn, "x.bn"), ModelFormatError);
}

}  // namespace
}  // namespace banet::model

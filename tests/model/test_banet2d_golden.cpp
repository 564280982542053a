// Golden tests of BANet-2D (host/model/network.cpp) against the PyTorch reference
// (tools/banet_ref.py) on the fixtures of tests/data (tools/make_fixtures.py): the weights
// are loaded through the real safetensors path, each pair runs from its 8-bit images, and
// the disparity and the intermediates are compared with the reference's float32 run.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>

#include "host/model/network.h"
#include "tests/model/golden_pair.h"
#include "tests/support/test_support.h"

namespace banet::model {
namespace {

using test_golden::Check;
using test_golden::dataPath;
using test_golden::errorStats;
using test_golden::ErrorStats;
using test_golden::maxAbs;
using test_golden::Pair;
using test_golden::runDisparity;

const char* const kWeights = "banet2d_fixture_weights.safetensors";

// Softmax over the 9 channels of [9][H][W] logits, as the reference's up_weights.
std::vector<float> softmax9(const std::vector<float>& logits, std::size_t hw) {
  std::vector<float> w(logits.size());
  for (std::size_t i = 0; i < hw; ++i) {
    double m = -INFINITY, sum = 0;
    for (int k = 0; k < 9; ++k) m = std::max(m, static_cast<double>(logits[k * hw + i]));
    for (int k = 0; k < 9; ++k) sum += std::exp(logits[k * hw + i] - m);
    for (int k = 0; k < 9; ++k)
      w[k * hw + i] = static_cast<float>(std::exp(logits[k * hw + i] - m) / sum);
  }
  return w;
}

Shape nchwShape(const TensorEntry& e) {
  return {static_cast<int>(e.shape[1]), static_cast<int>(e.shape[2]), static_cast<int>(e.shape[3])};
}

const std::vector<std::string> kPairs = {"64x96", "70x100", "75x209"};

// The network, loaded once for all the golden tests (its kernels build once), with the
// default memory plan; released at the end of the run, before the runtime.
Network& goldenModel() {
  return test::testLifetime("golden f32_cb8", [] {
    return Network::load(test::testRuntime(), dataPath(kWeights), {Precision::kF32, 8});
  });
}

// The same network keeping the tensors the golden tests compare readable after a run.
Network& inspectableModel();

class Banet2dGolden : public ::testing::TestWithParam<std::string> {
 protected:
  Network& model_ = goldenModel();
};

// Max abs error <= 1e-3 px over every pixel. The reference itself is float32; its distance
// to the float64 run of the same weights is 1.2e-4 .. 2.2e-4 px (tools/README.md), and ours
// differs from it by summation order only, so 1e-3 leaves a margin of about 4x.
TEST_P(Banet2dGolden, DisparityMatchesPyTorch) {
  const Pair p(GetParam());
  const std::vector<float> disp = runDisparity(model_, p);
  const std::vector<float> want = p.file.floats("disp");
  const ErrorStats vs32 = errorStats(disp, want);
  const ErrorStats vs64 = errorStats(disp, p.file.floats("disp_f64"));
  std::cout << "[golden] " << p.size << " f32_cb8 disparity vs PyTorch float32: max abs "
            << vs32.max_abs << " px, mean abs " << vs32.mean_abs << " px; vs float64: max abs "
            << vs64.max_abs << " px, mean abs " << vs64.mean_abs << " px\n";
  RecordProperty("max_abs_error_px", std::to_string(vs32.max_abs));
  RecordProperty("mean_abs_error_px", std::to_string(vs32.mean_abs));
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {1e-3, 0}));
}

// Each intermediate with the tolerance it needs and why, as a fraction of the tensor's
// largest magnitude (`scale`): the float32 rounding of another summation order grows with
// the depth of the network before a tensor, not with its units. Measured worst relative
// errors over the three pairs are 0 (inputs), 8e-7 (s2), 2-6e-6 (F4..F16, corr, cv, attn,
// up_weights) and 8e-6 (agg0/agg1, d0, disp_padded); the limits leave a margin of 10-20x.
const Check kChecks[] = {
    {"left_padded", 0, "integers, padded by replication: exact"},
    {"right_padded", 0, "integers, padded by replication: exact"},
    {"s2_left", 1e-5, "two convs"},
    {"f4_left", 5e-5, "about 40 layers deep"},
    {"f4_right", 5e-5, "as f4_left"},
    {"f8_left", 5e-5, "about 35 layers deep"},
    {"f16_left", 5e-5, "about 30 layers deep"},
    {"corr", 5e-5, "F4 error through desc and a 32-channel product sum"},
    {"cv", 5e-5, "corr error through one conv"},
    {"attn", 1e-4, "sigmoid of the attention branch; scale is ~1, so relative = absolute"},
    {"agg0", 1e-4, "about 100 more layers (the aggregation branch)"},
    {"agg1", 1e-4, "as agg0"},
    {"d0", 1e-4, "softmax regression of agg0/agg1 (1/4-resolution pixels)"},
    {"up_weights", 5e-5, "softmax of spx.0, computed on the host from up_logits"},
    {"disp_padded", 1e-4, "4·Σ w·d0 over the padded image; the crop is held to 1e-3 px"},
};

Network& inspectableModel() {
  return test::testLifetime("golden f32_cb8 inspectable", [] {
    NetworkOptions options;
    for (const Check& c : kChecks) options.keep.insert(c.name);
    options.keep.erase("up_weights");
    options.keep.insert("up_logits");
    return Network::load(test::testRuntime(), dataPath(kWeights), {Precision::kF32, 8}, options);
  });
}

TEST_P(Banet2dGolden, IntermediatesMatchPyTorch) {
  const Pair p(GetParam());
  Network& model = inspectableModel();
  runDisparity(model, p);
  for (const Check& c : kChecks) {
    SCOPED_TRACE(std::string(c.name) + ": " + c.why);
    const Shape shape = nchwShape(p.file.entry(c.name));
    const std::vector<float> want = p.file.floats(c.name);
    std::vector<float> got;
    if (std::string(c.name) == "up_weights") {
      ASSERT_EQ(model.intermediateShape("up_logits"), shape);
      got = softmax9(model.intermediate("up_logits"), static_cast<std::size_t>(shape.h) * shape.w);
    } else {
      ASSERT_EQ(model.intermediateShape(c.name), shape);
      got = model.intermediate(c.name);
    }
    const double scale = maxAbs(want);
    const ErrorStats e = errorStats(got, want);
    std::cout << "[golden] " << p.size << " " << c.name << ": max abs " << e.max_abs << " (scale "
              << scale << ", relative " << e.max_abs / std::max(scale, 1e-30) << "), mean abs "
              << e.mean_abs << "\n";
    EXPECT_TRUE(test::allClose(got, want, shape, {c.tol * scale, 0}));
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, Banet2dGolden, ::testing::ValuesIn(kPairs),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return "pair_" + info.param;
                         });

// fp16 storage (every tensor and folded weight rounded to half, fp32 arithmetic), the mode
// for GPUs. Each stored value is off by up to 2^-12 relative, and the ~150 tensors in a row
// compound it: measured, the relative error against the float32 reference grows from 9e-4
// (s2, two layers) through 6e-3 (F4) to 1.4e-2 (F16, A, agg1) with no single layer standing
// out, and the disparity ends 0.27 / 0.42 / 0.68 px off at worst, 0.03 / 0.05 / 0.06 px on
// average (64x96 / 70x100 / 75x209). The limits are about twice that.
constexpr double kF16StorageMaxPx = 1.5;
constexpr double kF16StorageMeanPx = 0.15;

TEST_P(Banet2dGolden, F16StorageDisparityIsClose) {
  Network& model = test::testLifetime("golden f16s_cb8", [] {
    return Network::load(test::testRuntime(), dataPath(kWeights), {Precision::kF16Storage, 8});
  });
  const Pair p(GetParam());
  const std::vector<float> disp = runDisparity(model, p);
  const std::vector<float> want = p.file.floats("disp");
  const ErrorStats e = errorStats(disp, want);
  std::cout << "[golden] " << p.size << " f16storage_cb8 disparity vs PyTorch float32: max abs "
            << e.max_abs << " px, mean abs " << e.mean_abs << " px\n";
  RecordProperty("f16_max_abs_error_px", std::to_string(e.max_abs));
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {kF16StorageMaxPx, 0}));
  EXPECT_LE(e.mean_abs, kF16StorageMeanPx);
}

// The GPU block (cb 4) and the AVX-512 block (cb 16, where F4's 24-channel concat offset
// falls inside a block) on the smallest pair: float32 throughout, so the same 1e-3 px.
class Banet2dGoldenLayouts : public ::testing::TestWithParam<KernelConfig> {};

TEST_P(Banet2dGoldenLayouts, DisparityMatchesPyTorch) {
  NetworkOptions options;
  options.poison_memory = true;  // a read of unwritten memory (padding lanes) would give NaN
  Network model = Network::load(test::testRuntime(), dataPath(kWeights), GetParam(), options);
  const Pair p("64x96");
  const std::vector<float> disp = runDisparity(model, p);
  const std::vector<float> want = p.file.floats("disp");
  const ErrorStats e = errorStats(disp, want);
  std::cout << "[golden] " << p.size << " " << GetParam().name()
            << " disparity vs PyTorch float32: max abs " << e.max_abs << " px, mean abs "
            << e.mean_abs << " px\n";
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {1e-3, 0}));
}

// Every fp32 configuration of test::allConfigs(): GPU-class tiles, image storage where the
// device has images, mad() instead of fma(). All float32, so the same 1e-3 px. The dense
// 3×3 convs run by Winograd with CPU-class tiles and directly with GPU-class ones (auto,
// ops::useWinograd); two more configurations take the other algorithm: the CPU block of 8
// direct and the GPU images by Winograd.
std::vector<KernelConfig> fp32Configs() {
  std::vector<KernelConfig> out;
  for (const KernelConfig& c : test::allConfigs())
    if (c.precision == Precision::kF32 && !(c.cb == 8 && c.muladd == MulAdd::kAuto))
      out.push_back(c);
  KernelConfig direct;
  direct.cb = 8, direct.tiles = TileClass::kCpu, direct.conv3x3 = Conv3x3::kDirect;
  out.push_back(direct);
  if (test::testRuntime().device().image_support)
    out.push_back(parseConfigSpec("gpu,conv3x3=winograd", KernelConfig{}));
  return out;
}

INSTANTIATE_TEST_SUITE_P(Configs, Banet2dGoldenLayouts, ::testing::ValuesIn(fp32Configs()),
                         test::configName);

// fp16 arithmetic, emulated on this fp32 device: every multiply-add, epilogue and stored
// value rounded to half (cl_kernels/common.clh), softmax, regression and context upsampling
// in fp32 as the fp16 mode keeps them. Half's 2^-11 rounding at every one of the thousands
// of multiply-adds per output, through ~150 layers of these untrained fixture weights,
// measured (PoCL, 2026-12-18): max abs 1.23 / 1.61 / 2.43 px, mean abs 0.10 / 0.14 / 0.19 px
// for 64x96 / 70x100 / 75x209 (fp16 storage alone: 0.68 px max). The limits are about 1.6x
// the max and 2.6x the mean; every disparity must also be finite (no inf/NaN).
constexpr double kF16MaxPx = 4.0;
constexpr double kF16MeanPx = 0.5;

class Banet2dGoldenF16 : public ::testing::TestWithParam<std::tuple<KernelConfig, std::string>> {};

TEST_P(Banet2dGoldenF16, EmulatedFp16DisparityIsClose) {
  const auto& [config, size] = GetParam();
  Network model = Network::load(test::testRuntime(), dataPath(kWeights), config);
  const Pair p(size);
  const std::vector<float> disp = runDisparity(model, p);
  for (float d : disp) ASSERT_TRUE(std::isfinite(d)) << "fp16 produced a non-finite disparity";
  const std::vector<float> want = p.file.floats("disp");
  const ErrorStats e = errorStats(disp, want);
  std::cout << "[golden] " << p.size << " " << config.name()
            << " disparity vs PyTorch float32: max abs " << e.max_abs << " px, mean abs "
            << e.mean_abs << " px\n";
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {kF16MaxPx, 0}));
  EXPECT_LE(e.mean_abs, kF16MeanPx);
}

std::vector<KernelConfig> fp16Configs() {
  std::vector<KernelConfig> out;
  for (const KernelConfig& c : test::allConfigs())
    if (c.precision == Precision::kF16) out.push_back(c);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Configs, Banet2dGoldenF16,
                         ::testing::Combine(::testing::ValuesIn(fp16Configs()),
                                            ::testing::ValuesIn(kPairs)),
                         [](const ::testing::TestParamInfo<Banet2dGoldenF16::ParamType>& info) {
                           return std::get<0>(info.param).name() + "_pair_" +
                                  std::get<1>(info.param);
                         });

// Two runs of one input give the same bits, also after a run at another size (which
// reallocates every tensor), and with every tensor in memory of its own.
TEST(Banet2dGoldenRepeat, RunsAreBitIdentical) {
  Network& model = goldenModel();
  const Pair big("75x209"), small("64x96");
  const std::vector<float> first = runDisparity(model, big);
  const std::vector<float> second = runDisparity(model, big);
  runDisparity(model, small);
  const std::vector<float> third = runDisparity(model, big);
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(first.data(), third.data(), first.size() * sizeof(float)), 0);
  NetworkOptions keep_all;
  keep_all.keep_all_tensors = true;
  Network unshared =
      Network::load(test::testRuntime(), dataPath(kWeights), {Precision::kF32, 8}, keep_all);
  const std::vector<float> fourth = runDisparity(unshared, big);
  EXPECT_EQ(std::memcmp(first.data(), fourth.data(), first.size() * sizeof(float)), 0);
  std::cout << "[golden] tensor memory at 96x224 f32_cb8: " << model.tensorBytes() / 1e6
            << " MB shared by lifetime, " << unshared.tensorBytes() / 1e6
            << " MB with one buffer per tensor\n";

  // Wall clock of one forward at 96x224 (the 75x209 pair padded), kernels already built;
  // the minimum of a few runs, as other processes share the machine.
  double best = INFINITY, total = 0;
  const int runs = 5;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    runDisparity(model, big);
    const double t =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, t);
    total += t;
  }
  const double ms = best;
  std::cout << "[golden] forward 75x209 (padded 96x224) f32_cb8 on "
            << test::testRuntime().device().name << ": " << best << " ms per pair (wall clock, "
            << "best of " << runs << "; mean " << total / runs << " ms)\n";
  RecordProperty("forward_96x224_ms", std::to_string(ms));
}

// With buffer storage a size is one device allocation, the arena of the memory plan
// (host/model/tensor_plan.h planArena): the tensors, the images' staging and the crop's
// plane. A new size allocates exactly the bytes the network reports, and the same size
// again allocates nothing.
TEST(Banet2dGoldenRepeat, ASizeIsOneAllocationOfTheArena) {
  runtime::Runtime& rt = test::testRuntime();
  Network model = Network::load(rt, dataPath(kWeights), {Precision::kF32, 16});
  const Pair big("75x209"), small("64x96");
  for (const Pair* p : {&big, &small}) {
    const std::uint64_t before = rt.allocatedBytes();
    runDisparity(model, *p);
    EXPECT_EQ(rt.allocatedBytes() - before, model.tensorBytes());
    const std::uint64_t again = rt.allocatedBytes();
    runDisparity(model, *p);
    EXPECT_EQ(rt.allocatedBytes(), again);
  }
}

}  // namespace
}  // namespace banet::model

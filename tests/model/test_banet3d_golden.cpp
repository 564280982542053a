// Golden tests of BANet-3D (host/model/network.cpp running host/model/banet3d_graph.cpp)
// against the PyTorch reference (tools/banet3d_ref.py) on the fixtures of tests/data
// (tools/make_fixtures_3d.py): the weights load through the real safetensors path (the
// network from the file's metadata), each pair runs from its 8-bit images, and the
// disparity (all three pairs) and the intermediates (64x96) are compared with the
// reference's float32 run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include "host/model/network.h"
#include "host/tensor/volume.h"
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

const char* const kWeights = "banet3d_fixture_weights.safetensors";

Pair pair3d(const std::string& size) {
  return Pair(size, dataPath("banet3d_fixture_" + size + ".safetensors"));
}

// A fixture tensor's shape as the tensor that holds it: [1, C, H, W] or a volume
// [1, C, D, H, W] as C × (D·H) × W, one channel as D × H × W (host/tensor/volume.h).
Shape heldShape(const TensorEntry& e) {
  const auto dim = [&](std::size_t i) { return static_cast<int>(e.shape[i]); };
  if (e.shape.size() == 5) return VolumeShape{dim(1), dim(2), dim(3), dim(4)}.planes();
  return {dim(1), dim(2), dim(3)};
}

// Each intermediate with the tolerance it needs, as a fraction of the tensor's largest
// magnitude: the float32 rounding of another summation order, which grows with the depth
// of the network before a tensor (as for BANet-2D: tests/model/test_banet2d_golden.cpp).
// Measured (PoCL, f32_cb8_cpu, 2026-12-21): 8e-7 (s2), 1.5-5.7e-6 (F4..F32, corr, cv),
// 3.7-6.6e-6 (attn, agg0, agg1), 1.3-2e-6 (d0, disp_padded); the limits leave 10-30x.
const Check kChecks[] = {
    {"left_padded", 0, "integers: exact"},
    {"s2_left", 1e-5, "two convs"},
    {"f4_left", 5e-5, "about 45 layers deep"},
    {"f4_right", 5e-5, "as f4_left"},
    {"f8_left", 5e-5, "about 40 layers deep"},
    {"f16_left", 5e-5, "about 35 layers deep"},
    {"f32_left", 5e-5, "the backbone's end, about 30 layers deep"},
    {"corr", 1e-4, "F4 through conv, desc, the norms and a 48-channel mean"},
    {"cv", 1e-4, "corr through one 3-D conv"},
    {"attn", 1e-4, "sigmoid of the attention branch; scale ~1"},
    {"agg0", 2e-4, "about 20 3-D layers on cv, with six excitations"},
    {"agg1", 2e-4, "as agg0"},
    {"d0", 2e-4, "softmax regression over D of the fused agg0/agg1"},
    {"disp_padded", 2e-4, "4·Σ w·d0; the crop is held to 1e-3 px"},
};

// The network in `config`, loaded once per configuration for the pairs (its kernels build
// once), keeping the tensors the intermediate checks read.
Network& goldenModel(const KernelConfig& config) {
  return test::testLifetime("golden 3d " + config.name(), [&] {
    NetworkOptions options;
    for (const Check& c : kChecks) options.keep.insert(c.name);
    options.poison_memory = true;  // a read of unwritten memory would give NaN
    return Network::load(test::testRuntime(), dataPath(kWeights), config, options);
  });
}

void expectIntermediatesMatch(Network& model, const Pair& p) {
  for (const Check& c : kChecks) {
    SCOPED_TRACE(std::string(c.name) + ": " + c.why);
    const Shape shape = heldShape(p.file.entry(c.name));
    ASSERT_EQ(model.intermediateShape(c.name), shape);
    const std::vector<float> got = model.intermediate(c.name);
    const std::vector<float> want = p.file.floats(c.name);
    const double scale = maxAbs(want);
    const ErrorStats e = errorStats(got, want);
    std::cout << "[golden 3d] " << p.size << " " << c.name << ": max abs " << e.max_abs
              << " (scale " << scale << ", relative " << e.max_abs / std::max(scale, 1e-30)
              << ")\n";
    EXPECT_TRUE(test::allClose(got, want, shape, {c.tol * scale, 0}));
  }
}

// Parameterised by configuration and pair (Configs/Banet3dGolden/<config>: one process per
// configuration, tests/cmake/register_config_groups.cmake).
class Banet3dGolden : public ::testing::TestWithParam<std::tuple<KernelConfig, std::string>> {};

// Max abs error <= 1e-3 px, BANet-2D's bound: the reference is float32, 0.9e-4 .. 2.1e-4 px
// from its float64 run (tools/README.md), and ours differs from it by summation order only.
// The pair that carries intermediates (64x96) checks them too; a second run gives the same
// bits.
TEST_P(Banet3dGolden, DisparityMatchesPyTorch) {
  const auto& [config, size] = GetParam();
  Network& model = goldenModel(config);
  EXPECT_EQ(model.graph().network, "banet-3d");
  const Pair p = pair3d(size);
  const std::vector<float> disp = runDisparity(model, p);
  const std::vector<float> want = p.file.floats("disp");
  const ErrorStats vs32 = errorStats(disp, want);
  const ErrorStats vs64 = errorStats(disp, p.file.floats("disp_f64"));
  std::cout << "[golden 3d] " << p.size << " " << config.name()
            << " disparity vs PyTorch float32: max abs " << vs32.max_abs << " px, mean abs "
            << vs32.mean_abs << " px; vs float64: max abs " << vs64.max_abs << " px\n";
  EXPECT_TRUE(test::allClose(disp, want, {1, p.height, p.width}, {1e-3, 0}));
  if (p.file.contains("cv")) expectIntermediatesMatch(model, p);
  EXPECT_EQ(runDisparity(model, p), disp);
}

std::vector<KernelConfig> goldenConfigs() {
  std::vector<KernelConfig> out;
  for (const KernelConfig& c : test::allConfigs())
    if (c.name() == "f32_cb8_cpu") out.push_back(c);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Configs, Banet3dGolden,
                         ::testing::Combine(::testing::ValuesIn(goldenConfigs()),
                                            ::testing::Values("64x96", "70x100", "75x209")),
                         [](const ::testing::TestParamInfo<Banet3dGolden::ParamType>& info) {
                           return std::get<0>(info.param).name() + "_pair_" +
                                  std::get<1>(info.param);
                         });

// fp16 on the 64x96 pair against the float32 reference. fp16 storage rounds every tensor
// and folded weight to half (2^-12 relative each, compounding over ~100 layers); emulated
// fp16 arithmetic also rounds every multiply-add (softmax and regression stay fp32, as in
// that mode). Measured (PoCL, 2-core AMD EPYC, 2026-12-22), the same on cb 8 buffers and
// cb 4 images: storage max abs 0.49 px, mean 0.047 px; arithmetic max 1.38 px, mean 0.13
// px. The limits are about twice that (BANet-2D's: tests/model/test_banet2d_golden.cpp).
constexpr double kF16StorageMaxPx = 1.0;
constexpr double kF16StorageMeanPx = 0.1;
constexpr double kF16MaxPx = 3.0;
constexpr double kF16MeanPx = 0.3;

// Other float32 configurations on the 64x96 pair: the AVX-512 block (cb 16, where the
// 8-channel volumes fill half a block and the plan zeroes partial blocks), GPU-class tiles
// over buffers, and the GPU configuration (images, cb 4); float32 throughout, so the same
// 1e-3 px. Left out, each a network build (13-38 s cold on PoCL) for no host or kernel
// path of its own: f32_cb4_cpu and f32_cb8_mad_cpu (measured 2026-12-22: 1.5e-4 px, as
// these), which the operator groups cover.
class Banet3dGoldenLayouts : public ::testing::TestWithParam<KernelConfig> {};

TEST_P(Banet3dGoldenLayouts, DisparityMatchesPyTorch) {
  NetworkOptions options;
  options.poison_memory = true;  // cb 16: the volumes' padding lanes must be zeroed, not NaN
  Network model = Network::load(test::testRuntime(), dataPath(kWeights), GetParam(), options);
  const Pair p = pair3d("64x96");
  const std::vector<float> disp = runDisparity(model, p);
  const ErrorStats e = errorStats(disp, p.file.floats("disp"));
  std::cout << "[golden 3d] " << p.size << " " << GetParam().name()
            << " disparity vs PyTorch float32: max abs " << e.max_abs << " px, mean abs "
            << e.mean_abs << " px\n";
  EXPECT_TRUE(test::allClose(disp, p.file.floats("disp"), {1, p.height, p.width}, {1e-3, 0}));
}

std::vector<KernelConfig> otherFp32Configs() {
  std::vector<KernelConfig> out;
  for (const KernelConfig& c : test::allConfigs())
    if (c.name() == "f32_cb16_cpu" || c.name() == "f32_cb4_gpu" || c.name() == "f32_cb4_img_gpu")
      out.push_back(c);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Configs, Banet3dGoldenLayouts, ::testing::ValuesIn(otherFp32Configs()),
                         test::configName);

// fp16 storage and emulated fp16 arithmetic on the 64x96 pair, in the GPU configuration
// (images, cb 4: the mode a phone runs); the cb 8 buffer forms measured the same (above),
// and f16e_cb8_cpu's build is the slowest of all (38 s cold).
class Banet3dGoldenF16 : public ::testing::TestWithParam<KernelConfig> {};

TEST_P(Banet3dGoldenF16, DisparityIsClose) {
  const KernelConfig& config = GetParam();
  Network model = Network::load(test::testRuntime(), dataPath(kWeights), config);
  const Pair p = pair3d("64x96");
  const std::vector<float> disp = runDisparity(model, p);
  for (float d : disp) ASSERT_TRUE(std::isfinite(d)) << "fp16 produced a non-finite disparity";
  const ErrorStats e = errorStats(disp, p.file.floats("disp"));
  std::cout << "[golden 3d] " << p.size << " " << config.name()
            << " disparity vs PyTorch float32: max abs " << e.max_abs << " px, mean abs "
            << e.mean_abs << " px\n";
  const bool storage_only = config.precision == Precision::kF16Storage;
  EXPECT_TRUE(test::allClose(disp, p.file.floats("disp"), {1, p.height, p.width},
                             {storage_only ? kF16StorageMaxPx : kF16MaxPx, 0}));
  EXPECT_LE(e.mean_abs, storage_only ? kF16StorageMeanPx : kF16MeanPx);
}

std::vector<KernelConfig> fp16Configs() {
  std::vector<KernelConfig> out;
  for (const KernelConfig& c : test::allConfigs())
    if (c.precision != Precision::kF32 && c.storage == Storage::kImage) out.push_back(c);
  return out;
}

GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Banet3dGoldenF16);  // a device without images
INSTANTIATE_TEST_SUITE_P(Configs, Banet3dGoldenF16, ::testing::ValuesIn(fp16Configs()),
                         test::configName);

}  // namespace
}  // namespace banet::model

// Tests of ops::Elementwise (cl_kernels/elementwise.cl) against
// tests/reference/ref_elementwise.cpp.
#include "host/ops/elementwise.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_elementwise.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;
using ops::ElementwiseKind;

enum class Target { kSeparate, kInPlaceA, kInPlaceB };  // where the op writes

struct ElementwiseCase {
  const char* name;
  ElementwiseKind kind;
  Activation act;
  int c, h, w;
  Target target;
};

// Channel counts off every block (5, 20, 1) and on it (32), odd sizes, a block count that
// is not a multiple of the work-item tile, and in-place writes over either input.
const ElementwiseCase kCases[] = {
    {"mul_excitation", ElementwiseKind::kMultiply, Activation::kNone, 5, 7, 9, Target::kSeparate},
    {"mul_in_place_a", ElementwiseKind::kMultiply, Activation::kNone, 32, 3, 5, Target::kInPlaceA},
    {"add_relu_merge", ElementwiseKind::kAdd, Activation::kRelu, 20, 5, 3, Target::kSeparate},
    {"add_relu_in_place_a", ElementwiseKind::kAdd, Activation::kRelu, 1, 9, 13, Target::kInPlaceA},
    {"add_relu6_in_place_b", ElementwiseKind::kAdd, Activation::kRelu6, 9, 1, 7, Target::kInPlaceB},
    {"add_plain_single_pixel", ElementwiseKind::kAdd, Activation::kNone, 3, 1, 1,
     Target::kSeparate},
};

void PrintTo(const ElementwiseCase& c, std::ostream* os) {
  *os << c.name;
}

class ElementwiseTest : public ::testing::TestWithParam<std::tuple<KernelConfig, ElementwiseCase>> {
};

TEST_P(ElementwiseTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape shape{c.c, c.h, c.w};
  // Values up to ±4 so relu6 clamps some sums.
  const auto a = roundToStorage(randomValues(shape.elements(), 11, -4, 4), config.precision);
  const auto b = roundToStorage(randomValues(shape.elements(), 12, -4, 4), config.precision);
  ops::Elementwise op(rt, {c.kind, c.act}, config);
  DeviceTensor da = makeTensor(rt, shape, config, a);
  DeviceTensor db = makeTensor(rt, shape, config, b);
  DeviceTensor dout(rt, shape, config);
  fillRawBytes(rt, dout);  // garbage everywhere, padding lanes included
  DeviceTensor& target = c.target == Target::kInPlaceA   ? da
                         : c.target == Target::kInPlaceB ? db
                                                         : dout;
  if (config.storage == Storage::kImage && c.target != Target::kSeparate) {
    // One kernel cannot read and write an image: the op must refuse, not race.
    EXPECT_THROW(op.enqueue(da, db, target), InvalidArgument);
    return;
  }
  op.enqueue(da, db, target);
  const auto raw = downloadRaw(rt, target);
  const auto got = download(rt, target);

  EXPECT_TRUE(paddingLanesZero(raw, target));
  // One fp32 operation per value, correctly rounded: within 2^-24 relative of the exact
  // result, which the double reference rounds once more; 2^-22 covers both, while a
  // wrong operand or lane errs by far more than that.
  EXPECT_TRUE(allClose(got, ref::elementwise(a, b, c.kind, c.act), shape,
                       storageTolerance(config, {0.0, 2.4e-7})));
}

std::string caseName(const ::testing::TestParamInfo<ElementwiseTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ElementwiseTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

// A C×H×W plane applied to every depth slice of a C×D×H×W volume (BANet-3D's guided
// excitation): the same kernels as above (mul and add without activation), so no build of
// their own. Odd sizes and channels off the block, a depth of 1, in place over the volume.
struct BroadcastCase {
  const char* name;
  ElementwiseKind kind;
  VolumeShape shape;
  bool in_place;
};

const BroadcastCase kBroadcastCases[] = {
    {"mul_excitation", ElementwiseKind::kMultiply, {5, 3, 4, 7}, false},
    {"mul_in_place", ElementwiseKind::kMultiply, {16, 2, 3, 5}, true},
    {"add_depth_one", ElementwiseKind::kAdd, {3, 1, 1, 1}, false},
};

void PrintTo(const BroadcastCase& c, std::ostream* os) {
  *os << c.name;
}

class ElementwiseBroadcastTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, BroadcastCase>> {};

TEST_P(ElementwiseBroadcastTest, MatchesThePlaneRepeatedOverDepth) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const VolumeShape& v = c.shape;
  const Shape plane_shape{v.c, v.h, v.w};
  const auto a = roundToStorage(randomValues(v.elements(), 13, -4, 4), config.precision);
  const auto b = roundToStorage(randomValues(plane_shape.elements(), 14, -4, 4), config.precision);
  // The reference: the plane copied into every slice, then the same-shape op.
  std::vector<float> b_repeated;
  const std::size_t slice = static_cast<std::size_t>(v.h) * v.w;
  for (int ch = 0; ch < v.c; ++ch)
    for (int d = 0; d < v.d; ++d)
      b_repeated.insert(b_repeated.end(), b.begin() + ch * slice, b.begin() + (ch + 1) * slice);
  ops::Elementwise op(rt, {c.kind, Activation::kNone}, config);
  DeviceTensor da = makeTensor(rt, v.planes(), config, a);
  DeviceTensor db = makeTensor(rt, plane_shape, config, b);
  DeviceTensor dout(rt, v.planes(), config);
  fillRawBytes(rt, dout);
  DeviceTensor& target = c.in_place ? da : dout;
  if (config.storage == Storage::kImage && c.in_place) {
    EXPECT_THROW(op.enqueueBroadcast(da, v, db, target), InvalidArgument);
    return;
  }
  op.enqueueBroadcast(da, v, db, target);
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, target), target));
  // One fp32 operation per value, as MatchesNaiveReference.
  EXPECT_TRUE(allClose(download(rt, target),
                       ref::elementwise(a, b_repeated, c.kind, Activation::kNone), v.planes(),
                       storageTolerance(config, {0.0, 2.4e-7})));
}

std::string broadcastName(
    const ::testing::TestParamInfo<ElementwiseBroadcastTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ElementwiseBroadcastTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kBroadcastCases)),
                         broadcastName);

TEST(ElementwiseErrors, RejectsBadBroadcasts) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::Elementwise mul(rt, {ElementwiseKind::kMultiply, Activation::kNone}, config);
  const VolumeShape v{4, 3, 5, 6};
  DeviceTensor volume(rt, v.planes(), config);
  DeviceTensor plane(rt, {4, 5, 6}, config);
  DeviceTensor out(rt, v.planes(), config);
  DeviceTensor slice_rows_wrong(rt, {4, 3, 6}, config);
  DeviceTensor channels_wrong(rt, {5, 5, 6}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(mul.enqueueBroadcast(volume, {4, 0, 5, 6}, plane, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, {4, 5, 3, 6}, plane, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, slice_rows_wrong, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, channels_wrong, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, plane, plane), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(unallocated, v, plane, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, unallocated, out), InvalidArgument);
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, plane, unallocated), InvalidArgument);
  DeviceTensor other_layout(rt, {4, 5, 6}, otherLayout(config));
  EXPECT_THROW(mul.enqueueBroadcast(volume, v, other_layout, out), InvalidArgument);
  // A one-channel volume holds its slices as channels (host/tensor/volume.h): refused.
  const VolumeShape one{1, 4, 5, 6};
  DeviceTensor one_volume(rt, one.planes(), config);
  DeviceTensor one_plane(rt, {1, 5, 6}, config);
  EXPECT_THROW(mul.enqueueBroadcast(one_volume, one, one_plane, one_volume), InvalidArgument);
  mul.enqueueBroadcast(volume, v, plane, out);  // and the valid call still works
  rt.finish();
}

TEST(ElementwiseErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  // Sigmoid maps the zero padding lanes to 0.5.
  EXPECT_THROW(ops::Elementwise(rt, {ElementwiseKind::kAdd, Activation::kSigmoid}, config),
               InvalidArgument);
  EXPECT_THROW(ops::Elementwise(rt, {static_cast<ElementwiseKind>(7), Activation::kNone}, config),
               InvalidArgument);

  ops::Elementwise mul(rt, {ElementwiseKind::kMultiply, Activation::kNone}, config);
  DeviceTensor a(rt, {4, 6, 6}, config);
  DeviceTensor b(rt, {4, 6, 6}, config);
  DeviceTensor out(rt, {4, 6, 6}, config);
  DeviceTensor other_c(rt, {5, 6, 6}, config);
  DeviceTensor other_w(rt, {4, 6, 5}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(mul.enqueue(a, other_c, out), InvalidArgument);
  EXPECT_THROW(mul.enqueue(a, b, other_w), InvalidArgument);
  EXPECT_THROW(mul.enqueue(other_w, b, out), InvalidArgument);
  EXPECT_THROW(mul.enqueue(unallocated, b, out), InvalidArgument);
  EXPECT_THROW(mul.enqueue(a, unallocated, out), InvalidArgument);
  EXPECT_THROW(mul.enqueue(a, b, unallocated), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {4, 6, 6}, other);
  EXPECT_THROW(mul.enqueue(a, other_layout, out), InvalidArgument);
  EXPECT_THROW(mul.enqueue(a, b, other_layout), InvalidArgument);
  mul.enqueue(a, b, out);  // and the valid call still works, as do the in-place ones
  if (config.storage == Storage::kImage) {  // refused there: EpilogueCheck::imageRefuses
    EXPECT_THROW(mul.enqueue(a, b, a), InvalidArgument);
  } else {
    mul.enqueue(a, b, a);
    mul.enqueue(a, a, a);
  }
  rt.finish();
}

}  // namespace
}  // namespace banet::test

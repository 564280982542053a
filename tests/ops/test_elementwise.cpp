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

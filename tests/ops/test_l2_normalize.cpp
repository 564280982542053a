// Tests of ops::L2Normalize (cl_kernels/l2_normalize.cl) against
// tests/reference/ref_l2_normalize.cpp.
#include "host/ops/l2_normalize.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_l2_normalize.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct NormalizeCase {
  const char* name;
  int channels, h, w;
  bool in_place;
};

// BANet-3D's 48 channels, channels off the block and a single one, odd sizes, in place.
// Pixel (0, 0) is all zeros in every case: 0 / (0 + 1e-5) must stay 0. One kernel build a
// configuration.
const NormalizeCase kCases[] = {
    {"c48_banet3d", 48, 3, 7, false},
    {"c5_odd", 5, 5, 3, false},
    {"c1", 1, 2, 9, false},
    {"c20_in_place", 20, 3, 5, true},
};

void PrintTo(const NormalizeCase& c, std::ostream* os) {
  *os << c.name;
}

class L2NormalizeTest : public ::testing::TestWithParam<std::tuple<KernelConfig, NormalizeCase>> {};

TEST_P(L2NormalizeTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape shape{c.channels, c.h, c.w};
  auto in = randomValues(shape.elements(), 31, -3, 3);
  for (int ch = 0; ch < c.channels; ++ch) in[static_cast<std::size_t>(ch) * c.h * c.w] = 0.0f;
  in = roundToStorage(in, config.precision);
  ops::L2Normalize op(rt, {c.channels}, config);
  DeviceTensor din = makeTensor(rt, shape, config, in);
  DeviceTensor dout(rt, shape, config);
  fillRawBytes(rt, dout);  // garbage everywhere, padding lanes included
  DeviceTensor& target = c.in_place ? din : dout;
  if (config.storage == Storage::kImage && c.in_place) {
    EXPECT_THROW(op.enqueue(din, target), InvalidArgument);  // one kernel cannot do both
    return;
  }
  op.enqueue(din, target);
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, target), target));
  // fp32: the sum of C squares is within ~C·2^-24 relative, its square root half that, the
  // division one more rounding; results are at most 1 in magnitude, so 2e-7·C absolute
  // (1e-5 for C = 48) is a wide margin, while a wrong pixel's or channel's norm errs by
  // ~0.1 or more.
  EXPECT_TRUE(allClose(download(rt, target), ref::l2Normalize(in, shape), shape,
                       storageTolerance(config, {2e-7 * c.channels + 1e-7, 1e-6})));
}

std::string caseName(const ::testing::TestParamInfo<L2NormalizeTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, L2NormalizeTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(L2NormalizeErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  EXPECT_THROW(ops::L2Normalize(rt, {0}, config), InvalidArgument);
  ops::L2Normalize op(rt, {6}, config);
  DeviceTensor in(rt, {6, 4, 5}, config);
  DeviceTensor out(rt, {6, 4, 5}, config);
  DeviceTensor wrong_c(rt, {7, 4, 5}, config);
  DeviceTensor wrong_w(rt, {6, 4, 4}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(op.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, unallocated), InvalidArgument);
  EXPECT_THROW(op.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, wrong_w), InvalidArgument);
  DeviceTensor other_layout(rt, {6, 4, 5}, otherLayout(config));
  EXPECT_THROW(op.enqueue(in, other_layout), InvalidArgument);
  op.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test

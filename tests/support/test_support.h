// Shared test helpers: the test runtime, the kernel configurations every op test runs
// under, seeded random data and a tolerance check that reports where it failed.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "host/ops/op_common.h"
#include "host/runtime/runtime.h"
#include "host/tensor/tensor.h"

namespace banet {
// gtest prints parameters with this instead of raw bytes.
inline void PrintTo(const KernelConfig& config, std::ostream* os) {
  *os << config.name();
}
}  // namespace banet

namespace banet::test {

// One Runtime for the whole test binary (device: env BANET_DEVICE, else auto). Created on
// first use and released by a GoogleTest global environment's TearDown, after every
// testLifetime() object: OpenCL objects left to static destruction are released after the
// driver's own statics (LLVM's, under Oclgrind) are gone, which crashed at exit.
runtime::Runtime& testRuntime();

namespace detail {
// Owns the objects of testLifetime(); releases them, newest first, at the end of the run.
void* findTestLifetime(const std::string& key, const std::type_info& type);
void keepTestLifetime(const std::string& key, const std::type_info& type,
                      std::shared_ptr<void> object);
}  // namespace detail

// An object shared by many tests (e.g. a model loaded once, so its kernels build once),
// made by `make()` on first use under `key` and released at the end of the test run, before
// the Runtime. Use it instead of a function-local static for anything holding OpenCL objects.
template <typename Make>
auto& testLifetime(const std::string& key, Make make) {
  using T = decltype(make());
  if (void* found = detail::findTestLifetime(key, typeid(T))) return *static_cast<T*>(found);
  auto object = std::make_shared<T>(make());
  T& ref = *object;
  detail::keepTestLifetime(key, typeid(T), std::move(object));
  return ref;
}

// Every precision × layout the kernels must serve: fp32 with CB 4 (GPU texel), 8 and 16
// (CPU vectors), and fp16 storage with CB 8.
std::vector<KernelConfig> allConfigs();
// A layout that tensors of `config` must not be mistaken for (another channel block, in
// buffers, which every device has): for the ops' layout-mismatch checks.
KernelConfig otherLayout(const KernelConfig& config);
std::string configName(const ::testing::TestParamInfo<KernelConfig>& info);

std::vector<float> randomValues(std::size_t n, std::uint32_t seed, float lo = -1.0f,
                                float hi = 1.0f);
// The values as the device stores them (fp16 storage rounds), so a reference fed with
// these sees the same inputs as the kernel and only arithmetic differences remain.
std::vector<float> roundToStorage(std::vector<float> v, Precision storage);

DeviceTensor makeTensor(runtime::Runtime& rt, const Shape& shape, const KernelConfig& config,
                        const std::vector<float>& nchw);

// The output side of a conv-like op's test: an optional residual of the op's own shape
// and a wider output pre-filled with random values, so a write outside the op's channels
// (or a missing one) shows.
class EpilogueCheck {
 public:
  EpilogueCheck(runtime::Runtime& rt, const KernelConfig& config, const Shape& own, bool residual,
                int channel_offset, int out_channels);
  const std::vector<float>& residualValues() const { return residual_; }  // empty: none
  ops::Epilogue epilogue() const { return {residual_.empty() ? nullptr : &dres_, offset_}; }
  DeviceTensor& output() { return dout_; }
  const Shape& outputShape() const { return out_shape_; }
  // Image storage writes whole texels, so ops refuse an offset that is not a multiple of 4
  // and a partial texel ahead of another producer's channels (ops::requireOutput).
  bool imageRefuses() const;
  // The wide output as it should be when the op's own result is `ref` (NCHW of `own`).
  std::vector<float> expected(const std::vector<float>& ref) const;

 private:
  Shape own_, out_shape_;
  int offset_;
  bool image_;
  std::vector<float> residual_, prefill_;
  DeviceTensor dres_, dout_;
};

// |actual - expected| <= abs + rel * |expected| everywhere. Each caller writes why.
struct Tolerance {
  double abs;
  double rel;
};
::testing::AssertionResult allClose(const std::vector<float>& actual,
                                    const std::vector<float>& expected, const Shape& shape,
                                    Tolerance tol);

// Every value of `actual` equals `expected` bit for bit (NaNs count as differing); the
// message gives how many of how many differ. For fused ops against the launches they fuse.
::testing::AssertionResult bitIdentical(const std::vector<float>& actual,
                                        const std::vector<float>& expected);

// The arithmetic part of a kernel's error does not depend on storage; fp16 storage adds
// rounding of the stored result: half has an 11-bit significand, so 2^-11 relative.
Tolerance storageTolerance(const KernelConfig& config, Tolerance fp32);

}  // namespace banet::test

#include "tests/support/test_support.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

namespace banet::test {
namespace {

struct Kept {
  std::string key;
  const std::type_info* type;
  std::shared_ptr<void> object;
};

// Plain pointers, constant-initialised and never deleted: nothing here runs at static
// destruction, so whatever the environment did not release is leaked, never released late.
std::unique_ptr<runtime::Runtime>* g_runtime = nullptr;
std::vector<Kept>* g_kept = nullptr;

// Releases what the tests share while the OpenCL implementation is still whole.
class ReleaseOpenClObjects : public ::testing::Environment {
 public:
  void TearDown() override {
    while (g_kept != nullptr && !g_kept->empty()) g_kept->pop_back();  // newest first
    if (g_runtime != nullptr) g_runtime->reset();
  }
};

// Registered at start-up, the way GoogleTest documents for a binary that uses gtest_main.
[[maybe_unused]] ::testing::Environment* const kReleaseEnvironment =
    ::testing::AddGlobalTestEnvironment(new ReleaseOpenClObjects);

}  // namespace

runtime::Runtime& testRuntime() {
  if (g_runtime == nullptr) g_runtime = new std::unique_ptr<runtime::Runtime>;
  if (!*g_runtime) *g_runtime = std::make_unique<runtime::Runtime>(runtime::RuntimeOptions{});
  return **g_runtime;
}

namespace detail {

void* findTestLifetime(const std::string& key, const std::type_info& type) {
  if (g_kept == nullptr) return nullptr;
  for (const Kept& k : *g_kept) {
    if (k.key != key) continue;
    if (*k.type != type) throw std::logic_error("testLifetime('" + key + "') with another type");
    return k.object.get();
  }
  return nullptr;
}

void keepTestLifetime(const std::string& key, const std::type_info& type,
                      std::shared_ptr<void> object) {
  if (g_kept == nullptr) g_kept = new std::vector<Kept>;
  g_kept->push_back({key, &type, std::move(object)});
}

}  // namespace detail

KernelConfig otherLayout(const KernelConfig& config) {
  KernelConfig other = config;
  other.storage = Storage::kBuffer;
  other.cb = config.cb == 4 ? 8 : 4;
  return other;
}

std::vector<KernelConfig> allConfigs() {
  auto make = [](Precision p, int cb, Storage s, TileClass t, MulAdd m, bool emulated) {
    KernelConfig c;
    c.precision = p, c.cb = cb, c.storage = s, c.tiles = t, c.muladd = m,
    c.fp16_emulated = emulated;
    return c;
  };
  const auto kBuf = Storage::kBuffer;
  const auto kImg = Storage::kImage;
  const auto kCpu = TileClass::kCpu;
  const auto kGpu = TileClass::kGpu;
  const auto kAuto = MulAdd::kAuto;
  std::vector<KernelConfig> configs = {
      // CPU-class buffers: the CPU default (16), the AVX2-sized block and the GPU texel.
      make(Precision::kF32, 8, kBuf, kCpu, kAuto, false),
      make(Precision::kF32, 4, kBuf, kCpu, kAuto, false),
      make(Precision::kF32, 16, kBuf, kCpu, kAuto, false),
      make(Precision::kF16Storage, 8, kBuf, kCpu, kAuto, false),
      // mad() instead of fma(): what drivers without native FMA (rusticl) run.
      make(Precision::kF32, 8, kBuf, kCpu, MulAdd::kMad, false),
      // GPU-class tiles over buffers, and fp16 arithmetic as emulated rounding.
      make(Precision::kF32, 4, kBuf, kGpu, kAuto, false),
      make(Precision::kF16, 8, kBuf, kCpu, kAuto, true),
  };
  const runtime::DeviceInfo& device = testRuntime().device();
  if (device.image_support) {  // the GPU configuration: images, GPU tiles
    configs.push_back(make(Precision::kF32, 4, kImg, kGpu, kAuto, false));
    configs.push_back(make(Precision::kF16Storage, 4, kImg, kGpu, kAuto, false));
    configs.push_back(make(Precision::kF16, 4, kImg, kGpu, kAuto, true));
  }
  if (device.fp16_compute) configs.push_back(make(Precision::kF16, 4, kBuf, kGpu, kAuto, false));
  return configs;
}

std::string configName(const ::testing::TestParamInfo<KernelConfig>& info) {
  return info.param.name();
}

std::vector<float> randomValues(std::size_t n, std::uint32_t seed, float lo, float hi) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(gen);
  return v;
}

std::vector<float> roundToStorage(std::vector<float> v, Precision storage) {
  return fromStorage(toStorage(v, storage), storage);
}

DeviceTensor makeTensor(runtime::Runtime& rt, const Shape& shape, const KernelConfig& config,
                        const std::vector<float>& nchw) {
  DeviceTensor t(rt, shape, config);
  upload(rt, nchw, t);
  return t;
}

EpilogueCheck::EpilogueCheck(runtime::Runtime& rt, const KernelConfig& config, const Shape& own,
                             bool residual, int channel_offset, int out_channels)
    : own_(own),
      out_shape_{out_channels, own.h, own.w},
      offset_(channel_offset),
      image_(config.storage == Storage::kImage) {
  if (residual) {
    residual_ = roundToStorage(randomValues(own.elements(), 4), config.precision);
    dres_ = makeTensor(rt, own, config, residual_);
  }
  prefill_ = roundToStorage(randomValues(out_shape_.elements(), 5), config.precision);
  dout_ = makeTensor(rt, out_shape_, config, prefill_);
}

bool EpilogueCheck::imageRefuses() const {
  return image_ && (offset_ % 4 != 0 || (own_.c % 4 != 0 && offset_ + own_.c != out_shape_.c));
}

std::vector<float> EpilogueCheck::expected(const std::vector<float>& ref) const {
  std::vector<float> out = prefill_;
  std::copy(ref.begin(), ref.end(),
            out.begin() + static_cast<std::ptrdiff_t>(offset_) * own_.h * own_.w);
  return out;
}

::testing::AssertionResult allClose(const std::vector<float>& actual,
                                    const std::vector<float>& expected, const Shape& shape,
                                    Tolerance tol) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure()
           << "size " << actual.size() << " vs expected " << expected.size();
  std::size_t bad = 0, worst = 0;
  double worst_excess = -1, max_err = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    const double err = std::fabs(static_cast<double>(actual[i]) - expected[i]);
    const double limit = tol.abs + tol.rel * std::fabs(static_cast<double>(expected[i]));
    max_err = std::max(max_err, std::isnan(err) ? INFINITY : err);
    if (!(err <= limit)) {  // NaN fails too
      ++bad;
      const double excess = std::isnan(err) ? INFINITY : err - limit;
      if (excess > worst_excess) worst_excess = excess, worst = i;
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess() << "max abs error " << max_err;
  const std::size_t hw = static_cast<std::size_t>(shape.h) * shape.w;
  std::ostringstream os;
  os << bad << " of " << actual.size() << " values out of tolerance (abs " << tol.abs << ", rel "
     << tol.rel << "); worst at (c,y,x)=(" << worst / hw << "," << (worst % hw) / shape.w << ","
     << worst % shape.w << "): got " << actual[worst] << ", expected " << expected[worst]
     << "; max abs error " << max_err;
  return ::testing::AssertionFailure() << os.str();
}

::testing::AssertionResult bitIdentical(const std::vector<float>& actual,
                                        const std::vector<float>& expected) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure()
           << actual.size() << " values against " << expected.size() << " expected";
  std::size_t differing = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) differing += actual[i] != expected[i];
  if (differing == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differing << " of " << actual.size() << " values differ";
}

Tolerance storageTolerance(const KernelConfig& config, Tolerance fp32) {
  if (config.precision == Precision::kF32) return fp32;
  // Storage rounding of a half: 2^-11 relative when rounded to nearest (vstore_half_rte);
  // write_imagef to a half image rounds toward zero on rusticl (measured: 4.0039 stored as
  // 4.0), a whole half ulp, 2^-10.
  const double storage_rel = config.storage == Storage::kImage ? 1.0 / 1024.0 : 1.0 / 2048.0;
  if (config.precision == Precision::kF16Storage) return {fp32.abs + 1e-4, fp32.rel + storage_rel};
  // fp16 arithmetic: the fp32 bound's error analysis with half's unit roundoff (2^-11)
  // in place of float's (2^-24), i.e. 2^13 times the arithmetic part, plus the storage
  // rounding.
  const double ratio = 8192.0;
  return {fp32.abs * ratio + 1e-3, fp32.rel * ratio + storage_rel};
}

}  // namespace banet::test

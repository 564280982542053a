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

std::vector<KernelConfig> allConfigs() {
  return {{Precision::kF32, 8},
          {Precision::kF32, 4},
          {Precision::kF32, 16},
          {Precision::kF16Storage, 8}};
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
    : own_(own), out_shape_{out_channels, own.h, own.w}, offset_(channel_offset) {
  if (residual) {
    residual_ = roundToStorage(randomValues(own.elements(), 4), config.storage);
    dres_ = makeTensor(rt, own, config, residual_);
  }
  prefill_ = roundToStorage(randomValues(out_shape_.elements(), 5), config.storage);
  dout_ = makeTensor(rt, out_shape_, config, prefill_);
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

Tolerance storageTolerance(const KernelConfig& config, Tolerance fp32) {
  if (config.storage == Precision::kF32) return fp32;
  return {fp32.abs + 1e-4, fp32.rel + 1.0 / 2048.0};
}

}  // namespace banet::test

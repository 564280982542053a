// Bad input through the C API: every NULL pointer, size, stride, format and struct size,
// options that match no device, and broken model files, each with its status and a message
// in banet_last_error(); failed calls leave the outputs and the context as they were.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include <sys/mman.h>
#include <unistd.h>

#include "banet/banet.h"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

// `got` is `want`, and this thread's last error mentions `needle`.
::testing::AssertionResult fails(banet_status got, banet_status want, const std::string& needle) {
  const std::string message = banet_last_error();
  if (got != want)
    return ::testing::AssertionFailure() << banet_status_name(got) << " instead of "
                                         << banet_status_name(want) << " (" << message << ")";
  if (message.find(needle) == std::string::npos)
    return ::testing::AssertionFailure()
           << "last error '" << message << "' lacks '" << needle << "'";
  return ::testing::AssertionSuccess();
}

// A non-null value that must be replaced by NULL when a create fails.
banet_context* poisoned() {
  static int dummy;
  return reinterpret_cast<banet_context*>(&dummy);
}

TEST(ApiErrors, CreateRejectsNullPointersAndBadOptions) {
  const std::string path = weightsPath();
  banet_context* context = poisoned();
  EXPECT_TRUE(fails(banet_create(path.c_str(), nullptr, nullptr), BANET_INVALID_ARGUMENT,
                    "context is NULL"));
  EXPECT_TRUE(fails(banet_create(nullptr, nullptr, &context), BANET_INVALID_ARGUMENT,
                    "model_path is NULL"));
  EXPECT_EQ(context, nullptr);

  const std::vector<unsigned char> bytes = readBytes(path);
  context = poisoned();
  EXPECT_TRUE(fails(banet_create_from_memory(nullptr, 100, nullptr, &context),
                    BANET_INVALID_ARGUMENT, "data is NULL"));
  EXPECT_EQ(context, nullptr);
  EXPECT_TRUE(fails(banet_create_from_memory(bytes.data(), 0, nullptr, &context),
                    BANET_INVALID_ARGUMENT, "size is 0"));
  EXPECT_TRUE(fails(banet_create_from_memory(bytes.data(), bytes.size(), nullptr, nullptr),
                    BANET_INVALID_ARGUMENT, "context is NULL"));

  auto withOptions = [&](void (*edit)(banet_options&)) {
    banet_options options;
    banet_options_init(&options);
    edit(options);
    banet_context* c = poisoned();
    const banet_status s = banet_create(path.c_str(), &options, &c);
    EXPECT_EQ(c, nullptr);
    banet_destroy(s == BANET_OK ? c : nullptr);
    return s;
  };
  EXPECT_TRUE(fails(withOptions([](banet_options& o) { o.struct_size = 0; }),
                    BANET_INVALID_ARGUMENT, "options->struct_size 0"));
  EXPECT_TRUE(fails(withOptions([](banet_options& o) { o.struct_size = sizeof(o) - 1; }),
                    BANET_INVALID_ARGUMENT, "options->struct_size"));
  EXPECT_TRUE(fails(withOptions([](banet_options& o) { storeInt(o.device, 17); }),
                    BANET_INVALID_ARGUMENT, "options->device 17"));
  EXPECT_TRUE(fails(withOptions([](banet_options& o) {
                      o.device = BANET_DEVICE_EXPLICIT;
                      o.platform_index = -1;
                    }),
                    BANET_INVALID_ARGUMENT, "must not be negative"));
  EXPECT_TRUE(fails(withOptions([](banet_options& o) {
                      o.device = BANET_DEVICE_EXPLICIT;
                      o.platform_index = 99;
                    }),
                    BANET_DEVICE_NOT_FOUND, "99:0"));
  EXPECT_TRUE(fails(withOptions([](banet_options& o) { storeInt(o.precision, -2); }),
                    BANET_INVALID_ARGUMENT, "options->precision -2"));
}

class ApiComputeErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = createContext();
    ASSERT_TRUE(context_);
    banet_outputs_init(&outputs_);
    outputs_.disparity = out_.plane();
  }
  banet_status compute(const banet_image& l, const banet_image& r) {
    return banet_compute(context_.get(), &l, &r, &outputs_);
  }
  const Pair& pair_ = fixture("64x96").pair;
  ContextPtr context_;
  Plane out_{pair_.width, pair_.height};
  banet_outputs outputs_;
  const banet_image left_ = pair_.leftImage(), right_ = pair_.rightImage();
};

TEST_F(ApiComputeErrors, NullPointers) {
  EXPECT_TRUE(fails(banet_compute(nullptr, &left_, &right_, &outputs_), BANET_INVALID_ARGUMENT,
                    "context is NULL"));
  EXPECT_TRUE(fails(banet_compute(context_.get(), nullptr, &right_, &outputs_),
                    BANET_INVALID_ARGUMENT, "left image is NULL"));
  EXPECT_TRUE(fails(banet_compute(context_.get(), &left_, nullptr, &outputs_),
                    BANET_INVALID_ARGUMENT, "right image is NULL"));
  EXPECT_TRUE(fails(banet_compute(context_.get(), &left_, &right_, nullptr), BANET_INVALID_ARGUMENT,
                    "outputs is NULL"));
  banet_image no_data = right_;
  no_data.data = nullptr;
  EXPECT_TRUE(fails(compute(left_, no_data), BANET_INVALID_ARGUMENT, "right image data is NULL"));
  outputs_.disparity.data = nullptr;
  EXPECT_TRUE(fails(compute(left_, right_), BANET_INVALID_ARGUMENT, "disparity is required"));
  outputs_.disparity = out_.plane();

  banet_timings timings{};
  timings.struct_size = sizeof(timings);
  EXPECT_TRUE(
      fails(banet_get_timings(nullptr, &timings), BANET_INVALID_ARGUMENT, "context is NULL"));
  EXPECT_TRUE(
      fails(banet_get_timings(context_.get(), nullptr), BANET_INVALID_ARGUMENT, "timings is NULL"));
  banet_device_info info{};
  info.struct_size = sizeof(info);
  EXPECT_TRUE(
      fails(banet_get_device_info(nullptr, &info), BANET_INVALID_ARGUMENT, "context is NULL"));
  EXPECT_TRUE(fails(banet_get_device_info(context_.get(), nullptr), BANET_INVALID_ARGUMENT,
                    "info is NULL"));
  banet_destroy(nullptr);  // ignored

  EXPECT_TRUE(out_.dense() == Plane(pair_.width, pair_.height).dense()) << "a failed call wrote";
  EXPECT_EQ(compute(left_, right_), BANET_OK) << banet_last_error();
}

TEST_F(ApiComputeErrors, SizesStridesFormatsAndMismatchedPairs) {
  for (const auto& [w, h] : {std::pair<int, int>{0, 64},
                             {96, 0},
                             {-96, 64},
                             {96, -1},
                             {31, 64},
                             {96, 31},
                             {32769, 64}}) {
    banet_image l = left_, r = right_;
    l.width = r.width = w;
    l.height = r.height = h;
    EXPECT_TRUE(fails(compute(l, r), BANET_INVALID_ARGUMENT, "each side must be 32 to 32768"))
        << w << "x" << h;
  }
  for (const std::ptrdiff_t stride :
       {std::ptrdiff_t{3 * 96 - 1}, std::ptrdiff_t{0}, std::ptrdiff_t{-288}}) {
    banet_image l = left_;
    l.stride = stride;
    EXPECT_TRUE(fails(compute(l, right_), BANET_INVALID_ARGUMENT,
                      "left image stride " + std::to_string(stride) + " is less than a row"));
  }
  banet_image gray = left_;
  gray.format = BANET_PIXEL_GRAY8;
  gray.stride = 95;
  EXPECT_TRUE(fails(compute(gray, gray), BANET_INVALID_ARGUMENT, "96 gray8 pixels (96 bytes)"));

  for (const int format : {5, -1, 1000}) {
    banet_image r = right_;
    storeInt(r.format, format);
    EXPECT_TRUE(fails(compute(left_, r), BANET_INVALID_ARGUMENT,
                      "pixel format " + std::to_string(format) + ", not a banet_pixel_format"));
  }

  // A right image one pixel narrower (its data and stride are valid for that size).
  banet_image narrow = right_;
  narrow.width = pair_.width - 1;
  EXPECT_TRUE(fails(compute(left_, narrow), BANET_INVALID_ARGUMENT, "they must have one size"));
  banet_image shorter = right_;
  shorter.height = pair_.height - 1;
  EXPECT_TRUE(fails(compute(left_, shorter), BANET_INVALID_ARGUMENT, "they must have one size"));

  const std::ptrdiff_t row = pair_.width * 4;
  outputs_.disparity.stride = row - 1;
  EXPECT_TRUE(
      fails(compute(left_, right_), BANET_INVALID_ARGUMENT, "outputs->disparity.stride 383"));
  outputs_.disparity.stride = row;
  Plane extra(pair_.width, pair_.height);
  outputs_.confidence = {extra.values.data(), row - 4};
  EXPECT_TRUE(fails(compute(left_, right_), BANET_INVALID_ARGUMENT, "outputs->confidence.stride"));
  outputs_.confidence = {nullptr, 0};
  outputs_.attention = {extra.values.data(), -row};
  EXPECT_TRUE(fails(compute(left_, right_), BANET_INVALID_ARGUMENT, "outputs->attention.stride"));
  outputs_.attention = {nullptr, 0};
  outputs_.struct_size = 8;
  EXPECT_TRUE(fails(compute(left_, right_), BANET_INVALID_ARGUMENT, "outputs->struct_size 8"));
  banet_outputs_init(&outputs_);
  outputs_.disparity = out_.plane();

  banet_timings timings{};
  EXPECT_TRUE(fails(banet_get_timings(context_.get(), &timings), BANET_INVALID_ARGUMENT,
                    "timings->struct_size 0"));
  banet_device_info info{};
  info.struct_size = sizeof(info) / 2;
  EXPECT_TRUE(fails(banet_get_device_info(context_.get(), &info), BANET_INVALID_ARGUMENT,
                    "info->struct_size"));

  EXPECT_TRUE(out_.dense() == Plane(pair_.width, pair_.height).dense()) << "a failed call wrote";
  EXPECT_TRUE(extra.dense() == Plane(pair_.width, pair_.height).dense()) << "a failed call wrote";
  EXPECT_EQ(compute(left_, right_), BANET_OK) << banet_last_error();
}

// BANET_DEVICE_GPU on a machine without a GPU (the test machine's PoCL CPU).
// Address space that reads as zeros and costs nothing until touched (MAP_NORESERVE): the
// inputs and output of a pair too large to allocate for real.
class UntouchedMemory {
 public:
  explicit UntouchedMemory(std::size_t bytes) : bytes_(bytes) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    data_ = p == MAP_FAILED ? nullptr : p;
  }
  ~UntouchedMemory() {
    if (data_ != nullptr) munmap(data_, bytes_);
  }
  UntouchedMemory(const UntouchedMemory&) = delete;
  UntouchedMemory& operator=(const UntouchedMemory&) = delete;
  void* data() const { return data_; }

 private:
  std::size_t bytes_;
  void* data_ = nullptr;
};

// The documented maximum, 32768 x 32768, needs about 1 TB of tensors: no device has that,
// and the pair is refused as out of memory before anything is allocated (it was
// BANET_INVALID_ARGUMENT; 4096^2 in a small memory cgroup was OOM-killed). The context
// then computes a pair that fits.
TEST_F(ApiComputeErrors, APairTooLargeForTheDeviceIsOutOfMemoryAndTheContextStaysUsable) {
  constexpr int kSide = 32768;
  const std::size_t pixels = static_cast<std::size_t>(kSide) * kSide;
  const UntouchedMemory in(pixels), out(pixels * sizeof(float));
  ASSERT_NE(in.data(), nullptr);
  ASSERT_NE(out.data(), nullptr);
  const banet_image big{kSide, kSide, kSide, BANET_PIXEL_GRAY8,
                        static_cast<const uint8_t*>(in.data())};
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = {static_cast<float*>(out.data()),
                       static_cast<ptrdiff_t>(kSide * sizeof(float))};
  EXPECT_TRUE(fails(banet_compute(context_.get(), &big, &big, &outputs), BANET_OUT_OF_MEMORY,
                    "of tensors, more than"));
  EXPECT_EQ(compute(left_, right_), BANET_OK) << banet_last_error();
}

TEST_F(ApiComputeErrors, GpuRequestWithoutAGpu) {
  banet_device_info info{};
  info.struct_size = sizeof(info);
  ASSERT_EQ(banet_get_device_info(context_.get(), &info), BANET_OK);
  if (info.is_gpu) GTEST_SKIP() << "this machine has a GPU";
  banet_options options;
  banet_options_init(&options);
  options.device = BANET_DEVICE_GPU;
  banet_context* c = poisoned();
  EXPECT_TRUE(fails(banet_create(weightsPath().c_str(), &options, &c), BANET_DEVICE_NOT_FOUND,
                    "no OpenCL device matches 'gpu'"));
  EXPECT_EQ(c, nullptr);
}

// Model files: every broken one is rejected with BANET_MODEL_FILE (cannot read) or
// BANET_MODEL_FORMAT (not a BANet-2D checkpoint) and a message that names the problem.
banet_status createFromBytes(const std::vector<unsigned char>& bytes) {
  banet_context* context = poisoned();
  const banet_status s = banet_create_from_memory(bytes.data(), bytes.size(), nullptr, &context);
  if (s == BANET_OK) banet_destroy(context);
  EXPECT_TRUE(s == BANET_OK || context == nullptr);
  return s;
}

banet_status createFromPath(const std::string& path) {
  banet_context* context = poisoned();
  const banet_status s = banet_create(path.c_str(), nullptr, &context);
  if (s == BANET_OK) banet_destroy(context);
  EXPECT_TRUE(s == BANET_OK || context == nullptr);
  return s;
}

// Unique per process: other build trees may run this test at the same time.
std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "banet_api_" + std::to_string(getpid()) + "_" + name;
}

TEST(ApiModelErrors, MissingFileOrDirectory) {
  const std::string missing = weightsPath() + ".absent";
  EXPECT_TRUE(fails(createFromPath(missing), BANET_MODEL_FILE, missing));
  EXPECT_TRUE(fails(createFromPath(""), BANET_MODEL_FILE, "cannot open model file ''"));
  EXPECT_TRUE(fails(createFromPath(BANET_TEST_DATA_DIR), BANET_MODEL_FILE, "is a directory"));
}

TEST(ApiModelErrors, TruncatedFileAndBuffer) {
  std::vector<unsigned char> bytes = readBytes(weightsPath());
  bytes.resize(bytes.size() / 2);
  const std::string path = tempPath("truncated.safetensors");
  writeBytes(path, bytes);
  EXPECT_TRUE(fails(createFromPath(path), BANET_MODEL_FORMAT, "truncated"));
  std::remove(path.c_str());
  bytes.resize(5);
  EXPECT_TRUE(fails(createFromBytes(bytes), BANET_MODEL_FORMAT, "too short"));
  const std::string empty = tempPath("empty.safetensors");
  writeBytes(empty, {});
  EXPECT_TRUE(fails(createFromPath(empty), BANET_MODEL_FORMAT, "too short"));
  std::remove(empty.c_str());
}

TEST(ApiModelErrors, CorruptHeaderOrNoSafetensorsAtAll) {
  std::vector<unsigned char> bytes = readBytes(weightsPath());
  bytes[8 + 1] = '#';  // inside the JSON, after the opening brace
  EXPECT_TRUE(fails(createFromBytes(bytes), BANET_MODEL_FORMAT, "header is not valid JSON"));
  const std::string text = "this is a PNG, honestly";
  EXPECT_TRUE(
      fails(createFromBytes({text.begin(), text.end()}), BANET_MODEL_FORMAT, "header length"));
}

TEST(ApiModelErrors, WrongShapeAndMissingKey) {
  SafetensorsFile f = fixtureWeights();
  f.header["fnet.conv_stem.weight"]["shape"] = {32, 3, 9, 1};  // same size, other shape
  EXPECT_TRUE(fails(createFromBytes(f.bytes()), BANET_MODEL_FORMAT,
                    "fnet.conv_stem.weight: expected [32, 3, 3, 3], file has [32, 3, 9, 1]"));
  SafetensorsFile g = fixtureWeights();
  g.header.erase("spa_att.attn.weight");
  EXPECT_TRUE(fails(createFromBytes(g.bytes()), BANET_MODEL_FORMAT, "spa_att.attn.weight"));
}

// An I64 tensor where a BatchNorm variance should be: a valid safetensors entry (its 8-byte
// elements appended to the data section), not a weight.
TEST(ApiModelErrors, IntegerTensorWhereAWeightShouldBe) {
  SafetensorsFile f = fixtureWeights();
  const std::string key = "spx_4.1.bn.running_var";
  const std::size_t elements = static_cast<std::size_t>(f.shape(key).at(0));
  const std::size_t begin = f.data.size();
  f.data.resize(begin + 8 * elements, 0);
  f.header[key]["dtype"] = "I64";
  f.header[key]["data_offsets"] = {begin, begin + 8 * elements};
  EXPECT_TRUE(fails(createFromBytes(f.bytes()), BANET_MODEL_FORMAT, "has dtype I64"));
}

TEST(ApiModelErrors, NanInAWeight) {
  SafetensorsFile f = fixtureWeights();
  const std::size_t at = f.begin("cost_agg1.conv2.3.dwconv.0.weight") + 2 * 7;  // element 7
  f.data[at] = 0x00;                                                            // F16 0x7e00: NaN
  f.data[at + 1] = 0x7e;
  EXPECT_TRUE(
      fails(createFromBytes(f.bytes()), BANET_MODEL_FORMAT,
            "'cost_agg1.conv2.3.dwconv.0.weight' holds a non-finite value (nan) at element 7"));
}

TEST(ApiModelErrors, AnotherDisparityCount) {
  // cost_stem for D = 40 (max_disp 160): fewer bytes, the rest of its range left unused.
  SafetensorsFile f = fixtureWeights();
  auto& stem = f.header["cost_stem.conv.weight"];
  const std::size_t begin = stem["data_offsets"][0].get<std::size_t>();
  stem["shape"] = {32, 40, 3, 3};
  stem["data_offsets"] = {begin, begin + 32 * 40 * 9 * 2};
  EXPECT_TRUE(fails(createFromBytes(f.bytes()), BANET_MODEL_FORMAT, "needs D = 48 (max_disp 192)"));
  SafetensorsFile m = fixtureWeights();
  m.header["__metadata__"]["max_disp"] = "256";
  EXPECT_TRUE(fails(createFromBytes(m.bytes()), BANET_MODEL_FORMAT, "max_disp = 256"));
}

}  // namespace
}  // namespace banet_api_test

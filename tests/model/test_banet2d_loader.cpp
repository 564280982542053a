// Tests of loading BANet-2D checkpoints (host/model/network.cpp, weight_store.cpp): the key
// spellings of the authors' files are accepted, and every broken file is rejected with a
// ModelFormatError (or ModelFileError) that names the problem. Also the argument checks of
// Network::compute and inputs of sizes other than the fixtures'.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "host/model/network.h"
#include "host/tensor/half.h"
#include "tests/model/editable_safetensors.h"
#include "tests/support/test_support.h"

namespace banet::model {
namespace {

const std::string kWeightsPath =
    std::string(BANET_TEST_DATA_DIR) + "/banet2d_fixture_weights.safetensors";
const KernelConfig kConfig{Precision::kF32, 8};

using test_files::expectRejected;
using test_files::loadBytes;
using test_files::readBytes;

const std::vector<unsigned char>& weightBytes() {
  static const std::vector<unsigned char> bytes = readBytes(kWeightsPath);
  return bytes;
}

// The fixture weights, to be edited.
struct EditableFile : test_files::EditableFile {
  EditableFile() : test_files::EditableFile(weightBytes()) {}
};

// A deterministic stereo-like pair of any size: textured left, right shifted by 5 px.
struct SyntheticPair {
  int width, height;
  std::vector<std::uint8_t> left, right;
  SyntheticPair(int w, int h) : width(w), height(h), left(3u * w * h), right(3u * w * h) {
    auto value = [](int x, int y, int c) {
      return static_cast<std::uint8_t>((x * 37 + y * 91 + c * 53 + (x * y) % 29) % 256);
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          left[(static_cast<std::size_t>(y) * w + x) * 3 + c] = value(x, y, c);
          right[(static_cast<std::size_t>(y) * w + x) * 3 + c] = value(x + 5, y, c);
        }
  }
  ops::HostImage image(const std::vector<std::uint8_t>& rgb) const {
    return {width, height, static_cast<std::ptrdiff_t>(width) * 3, ops::PixelFormat::kRGB8,
            rgb.data()};
  }
  std::vector<float> run(Network& model) const {
    std::vector<float> disp(static_cast<std::size_t>(width) * height);
    model.compute(image(left), image(right), disp.data(),
                  static_cast<std::ptrdiff_t>(width * sizeof(float)));
    return disp;
  }
};

Network& plainModel() {
  return test::testLifetime(
      "loader plain", [] { return Network::load(test::testRuntime(), kWeightsPath, kConfig); });
}

TEST(Banet2dGoldenWeights, ModulePrefixedKeysLoadAndGiveTheSameBits) {
  EditableFile f;
  f.renameKeys([](const std::string& k) { return "module." + k; });
  Network prefixed = loadBytes(f.bytes());
  const SyntheticPair pair(96, 64);
  const std::vector<float> a = pair.run(prefixed), b = pair.run(plainModel());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

TEST(Banet2dGoldenWeights, AcceptsBlock3NumberedAsInTheNote) {
  // The architecture note writes fnet.block3.0/1; the authors' files have 3/4.
  EditableFile f;
  f.renameKeys([](std::string k) {
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"fnet.block3.3.", "fnet.block3.0."},
          {"fnet.block3.4.", "fnet.block3.1."}})
      if (k.rfind(from, 0) == 0) k = to + k.substr(from.size());
    return k;
  });
  EXPECT_NO_THROW(loadBytes(f.bytes()));
}

TEST(Banet2dGoldenWeights, RejectsTruncatedFile) {
  auto bytes = weightBytes();
  bytes.resize(bytes.size() / 2);
  const std::string path = ::testing::TempDir() + "banet2d_truncated.safetensors";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
  try {
    Network::load(test::testRuntime(), path, kConfig);
    FAIL() << "a truncated file loaded";
  } catch (const ModelFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(Banet2dGoldenWeights, RejectsMissingFile) {
  EXPECT_THROW(Network::load(test::testRuntime(), kWeightsPath + ".absent", kConfig),
               ModelFileError);
}

TEST(Banet2dGoldenWeights, RejectsCorruptHeader) {
  auto bytes = weightBytes();
  bytes[8 + 1] = '#';  // inside the JSON: after the opening brace
  expectRejected(bytes, {"header is not valid JSON"});
}

TEST(Banet2dGoldenWeights, RejectsWrongShapedTensor) {
  EditableFile f;
  f.header["fnet.conv_stem.weight"]["shape"] = {32, 3, 9, 1};  // same size, other shape
  expectRejected(f.bytes(), {"mis-shaped", "fnet.conv_stem.weight", "expected [32, 3, 3, 3]",
                             "file has [32, 3, 9, 1]"});
}

TEST(Banet2dGoldenWeights, RejectsMissingAndUnexpectedKeys) {
  EditableFile f;
  f.header.erase("spa_att.attn.weight");
  f.renameKeys([](const std::string& k) {
    return k == "cost_agg1.conv_final.bias" ? "cost_agg1.conv_final.bais" : k;
  });
  expectRejected(f.bytes(),
                 {"2 missing", "spa_att.attn.weight [1, 32, 5, 5]",
                  "cost_agg1.conv_final.bias [48]", "1 unexpected", "cost_agg1.conv_final.bais"});
}

TEST(Banet2dGoldenWeights, RejectsNonFiniteValues) {
  for (const std::uint16_t bits : {std::uint16_t{0x7e00}, std::uint16_t{0xfc00}}) {  // NaN, -Inf
    EditableFile f;
    const std::size_t at = f.f16Offset("cost_agg0.conv4.7.pwliner.0.weight", 5);
    f.data[at] = static_cast<unsigned char>(bits & 0xff);
    f.data[at + 1] = static_cast<unsigned char>(bits >> 8);
    expectRejected(f.bytes(), {"cost_agg0.conv4.7.pwliner.0.weight", "non-finite", "at element 5"});
  }
}

TEST(Banet2dGoldenWeights, RejectsNegativeBatchNormVariance) {
  EditableFile f;
  const std::size_t at = f.f16Offset("spx_4.1.bn.running_var", 3);
  const std::uint16_t minus_one = floatToHalf(-1.0f);
  std::memcpy(&f.data[at], &minus_one, 2);
  expectRejected(f.bytes(), {"spx_4.1.bn", "negative running_var", "channel 3"});
}

TEST(Banet2dGoldenWeights, RejectsAnotherDisparityCount) {
  // cost_stem for D = 40 (max_disp 160): fewer bytes, the rest of its range left unused.
  EditableFile f;
  auto& stem = f.header["cost_stem.conv.weight"];
  const std::size_t begin = stem["data_offsets"][0].get<std::size_t>();
  stem["shape"] = {32, 40, 3, 3};
  stem["data_offsets"] = {begin, begin + 32 * 40 * 9 * 2};
  expectRejected(f.bytes(), {"D = 40", "max_disp 160", "cost_stem.conv.weight", "[32, 40, 3, 3]",
                             "needs D = 48 (max_disp 192)"});

  EditableFile m;
  m.header["__metadata__"]["max_disp"] = "256";
  expectRejected(m.bytes(), {"max_disp = 256", "needs D = 48"});
}

TEST(Banet2dGoldenWeights, ComputeRejectsBadArguments) {
  Network& model = plainModel();
  const SyntheticPair a(64, 32), b(65, 32);
  std::vector<float> out(64 * 32);
  const auto row = static_cast<std::ptrdiff_t>(64 * sizeof(float));
  EXPECT_THROW(model.compute(a.image(a.left), b.image(b.right), out.data(), row), InvalidArgument);
  EXPECT_THROW(model.compute(a.image(a.left), a.image(a.right), nullptr, row), InvalidArgument);
  EXPECT_THROW(model.compute(a.image(a.left), a.image(a.right), out.data(), row - 4),
               InvalidArgument);
  ops::HostImage empty = a.image(a.left);
  empty.width = 0;
  EXPECT_THROW(model.compute(empty, empty, out.data(), row), InvalidArgument);
  EXPECT_THROW(model.intermediate("no_such_tensor"), InvalidArgument);
}

TEST(Banet2dGoldenWeights, IntermediatesNeedARunAndAKeptTensor) {
  NetworkOptions options;
  options.keep = {"d0"};
  Network model = Network::load(test::testRuntime(), kWeightsPath, kConfig, options);
  EXPECT_THROW(model.intermediate("d0"), InvalidArgument);
  EXPECT_EQ(model.tensorBytes(), 0u);
  const SyntheticPair pair(64, 32);
  pair.run(model);
  EXPECT_EQ(model.intermediateShape("d0"), (Shape{1, 8, 16}));
  EXPECT_EQ(model.intermediate("disp_padded").size(), 32u * 64u);  // the output: readable
  EXPECT_THROW(model.intermediate("cv"), InvalidArgument);         // shares memory
  options.keep = {"no_such_tensor"};
  EXPECT_THROW(Network::load(test::testRuntime(), kWeightsPath, kConfig, options), InvalidArgument);
}

// Any size runs: the padding of imagePadding, odd sizes, a width whose 1/4 is below D.
// The disparity is a convex mix of d0 ∈ [0, D − 1], times 4.
TEST(Banet2dGoldenWeights, RunsAnyInputSize) {
  Network& model = plainModel();
  for (const auto& [w, h] : {std::pair<int, int>{32, 32}, {33, 47}, {250, 41}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const SyntheticPair pair(w, h);
    const std::vector<float> disp = pair.run(model);
    for (float d : disp) {
      ASSERT_TRUE(std::isfinite(d));
      ASSERT_GE(d, 0.0f);
      ASSERT_LE(d, 4.0f * (Network::kDisparities - 1) + 1e-3f);
    }
    // A strided destination: each row lands at its offset, the gap bytes stay untouched.
    const std::size_t stride = static_cast<std::size_t>(w) + 3;
    std::vector<float> strided(stride * h, -7.0f);
    model.compute(pair.image(pair.left), pair.image(pair.right), strided.data(),
                  static_cast<std::ptrdiff_t>(stride * sizeof(float)));
    for (int y = 0; y < h; ++y) {
      ASSERT_EQ(std::memcmp(&strided[y * stride], &disp[static_cast<std::size_t>(y) * w],
                            w * sizeof(float)),
                0);
      ASSERT_EQ(strided[y * stride + w], -7.0f);
    }
  }
}

}  // namespace
}  // namespace banet::model

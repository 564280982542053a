// Tests of the safetensors reader (host/model/safetensors.cpp): valid files, and every
// malformed file is rejected with a ModelFormatError that names the problem.
#include "host/model/safetensors.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "host/tensor/half.h"

namespace banet::model {
namespace {

using nlohmann::json;

// Builds a safetensors file in memory from a header and a data section.
std::vector<unsigned char> makeFile(const json& header, const std::vector<unsigned char>& data) {
  const std::string text = header.dump();
  std::vector<unsigned char> out;
  out.reserve(8 + text.size() + data.size());
  const std::uint64_t n = text.size();
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(n >> (8 * i)));
  for (char c : text) out.push_back(static_cast<unsigned char>(c));
  for (unsigned char b : data) out.push_back(b);
  return out;
}

template <typename T>
void append(std::vector<unsigned char>& bytes, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  for (unsigned char c : b) bytes.push_back(c);
}

// Three tensors, one per float dtype, plus metadata.
struct ValidFile {
  json header;
  std::vector<unsigned char> data;
  ValidFile() {
    for (float v : {1.5f, -2.0f, 3.25f, 0.0f, 7.0f, -0.5f}) append(data, v);  // a: F32 [2,3]
    for (float v : {0.5f, -1.0f}) append(data, floatToHalf(v));               // b: F16 [2]
    append(data, static_cast<std::uint16_t>(0x3fc0));                         // c: BF16 [1] = 1.5
    header = {{"a", {{"dtype", "F32"}, {"shape", {2, 3}}, {"data_offsets", {0, 24}}}},
              {"b", {{"dtype", "F16"}, {"shape", {2}}, {"data_offsets", {24, 28}}}},
              {"c", {{"dtype", "BF16"}, {"shape", {1}}, {"data_offsets", {28, 30}}}},
              {"__metadata__", {{"format", "pt"}}}};
  }
  std::vector<unsigned char> bytes() const { return makeFile(header, data); }
};

void expectFormatError(const std::vector<unsigned char>& bytes, const std::string& needle) {
  try {
    SafeTensors::fromMemory(bytes.data(), bytes.size());
    FAIL() << "expected a ModelFormatError mentioning '" << needle << "'";
  } catch (const ModelFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SafeTensors, ReadsFloatDtypesShapesAndMetadata) {
  const auto bytes = ValidFile().bytes();
  const auto st = SafeTensors::fromMemory(bytes.data(), bytes.size());
  ASSERT_EQ(st.tensors().size(), 3u);
  EXPECT_EQ(st.tensors()[0].name, "a");  // data order
  EXPECT_EQ(st.entry("a").shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(st.floats("a"), (std::vector<float>{1.5f, -2.0f, 3.25f, 0.0f, 7.0f, -0.5f}));
  EXPECT_EQ(st.floats("b"), (std::vector<float>{0.5f, -1.0f}));
  EXPECT_EQ(st.floats("c"), (std::vector<float>{1.5f}));
  EXPECT_EQ(st.metadata().at("format"), "pt");
  EXPECT_FALSE(st.contains("d"));
  EXPECT_THROW(st.entry("d"), ModelFormatError);
}

TEST(SafeTensors, RejectsTruncatedFiles) {
  auto bytes = ValidFile().bytes();
  bytes.resize(bytes.size() - 1);  // last tensor's bytes cut short
  expectFormatError(bytes, "truncated");
  expectFormatError(std::vector<unsigned char>(5, 0), "too short");
  bytes.resize(20);  // header cut
  expectFormatError(bytes, "header length");
}

TEST(SafeTensors, RejectsCorruptHeaders) {
  auto bytes = ValidFile().bytes();
  bytes[8] = '#';  // the header's opening brace
  expectFormatError(bytes, "not valid JSON");
  expectFormatError(makeFile(json::array({1, 2}), {}), "not a JSON object");
  ValidFile f;
  f.header["a"].erase("dtype");
  expectFormatError(f.bytes(), "no dtype");
  f = ValidFile();
  f.header["a"]["dtype"] = "F8_E5M2";
  expectFormatError(f.bytes(), "unsupported dtype");
  f = ValidFile();
  f.header["a"]["shape"] = {2, -3};
  expectFormatError(f.bytes(), "negative");
  f = ValidFile();
  f.header["a"]["data_offsets"] = {0};
  expectFormatError(f.bytes(), "data_offsets");
}

TEST(SafeTensors, RejectsSizeMismatchesAndOverlaps) {
  ValidFile f;
  f.header["a"]["shape"] = {2, 4};  // 32 bytes needed, 24 held
  expectFormatError(f.bytes(), "needs 32");
  f = ValidFile();
  f.header["b"]["data_offsets"] = {20, 24};
  f.header["b"]["shape"] = {2};
  expectFormatError(f.bytes(), "overlap");
  f = ValidFile();
  f.header["c"]["data_offsets"] = {28, 1000};
  expectFormatError(f.bytes(), "outside the data section");
  f = ValidFile();
  f.header["a"]["shape"] = {1u << 31, 1u << 31, 1u << 31};
  expectFormatError(f.bytes(), "overflows");
}

TEST(SafeTensors, NonFloatTensorsAreListedButNotConverted) {
  json header = {{"n", {{"dtype", "I64"}, {"shape", json::array()}, {"data_offsets", {0, 8}}}}};
  std::vector<unsigned char> data;
  append(data, static_cast<std::int64_t>(7));
  const auto bytes = makeFile(header, data);
  const auto st = SafeTensors::fromMemory(bytes.data(), bytes.size());
  EXPECT_EQ(st.entry("n").elements(), 1);
  EXPECT_THROW(st.floats("n"), ModelFormatError);
}

TEST(SafeTensors, MissingFileIsAFileError) {
  EXPECT_THROW(SafeTensors::fromFile("/nonexistent/banet.safetensors"), ModelFileError);
}

// Neither may be opened: a directory has no bytes, and opening a FIFO blocks until a writer
// comes (banet_stereo --model FIFO hung until killed).
TEST(SafeTensors, DirectoryAndFifoAreFileErrorsWithoutBlocking) {
  const std::string dir = ::testing::TempDir() + "banet-safetensors-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/model.safetensors";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {dir, fifo}) {
    try {
      SafeTensors::fromFile(path);
      ADD_FAILURE() << path << " was read";
    } catch (const ModelFileError& e) {
      EXPECT_NE(std::string(e.what()).find(path == dir ? "a directory" : "a FIFO"),
                std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(SafeTensors, ReadsTheFixtureWeights) {
  const auto st = SafeTensors::fromFile(std::string(BANET_TEST_DATA_DIR) +
                                        "/banet2d_fixture_weights.safetensors");
  EXPECT_EQ(st.tensors().size(), 1079u);  // tools/README.md: 1079 tensors without counters
  const auto& stem = st.entry("fnet.conv_stem.weight");
  EXPECT_EQ(stem.dtype_name, "F16");
  EXPECT_EQ(stem.shape, (std::vector<std::int64_t>{32, 3, 3, 3}));
  EXPECT_EQ(st.floats("build_cv.reduce_mean.weight"), std::vector<float>(32, 1.0f / 32));
}

}  // namespace
}  // namespace banet::model

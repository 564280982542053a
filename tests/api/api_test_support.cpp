#include "tests/api/api_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

#include "tests/support/fixture_image.h"

namespace banet_api_test {

std::string dataPath(const std::string& file) {
  return std::string(BANET_TEST_DATA_DIR) + "/" + file;
}

std::string weightsPath() {
  return dataPath("banet2d_fixture_weights.safetensors");
}

std::vector<unsigned char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

SafetensorsFile::SafetensorsFile(const std::vector<unsigned char>& b) {
  std::uint64_t n = 0;
  for (int i = 7; i >= 0; --i) n = (n << 8) | b.at(static_cast<std::size_t>(i));
  const auto start = b.begin() + 8;
  header = nlohmann::json::parse(start, start + static_cast<std::ptrdiff_t>(n));
  data.assign(start + static_cast<std::ptrdiff_t>(n), b.end());
}

std::vector<unsigned char> SafetensorsFile::bytes() const {
  const std::string text = header.dump();
  std::vector<unsigned char> out;
  const std::uint64_t n = text.size();
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

std::vector<std::int64_t> SafetensorsFile::shape(const std::string& name) const {
  return header.at(name).at("shape").get<std::vector<std::int64_t>>();
}

std::size_t SafetensorsFile::begin(const std::string& name) const {
  return header.at(name).at("data_offsets")[0].get<std::size_t>();
}

std::vector<float> SafetensorsFile::floats(const std::string& name) const {
  const auto& e = header.at(name);
  EXPECT_EQ(e.at("dtype"), "F32") << name;
  const std::size_t b = e.at("data_offsets")[0], end = e.at("data_offsets")[1];
  std::vector<float> out((end - b) / sizeof(float));
  std::memcpy(out.data(), data.data() + b, out.size() * sizeof(float));
  return out;
}

const SafetensorsFile& fixtureWeights() {
  static const SafetensorsFile file(readBytes(weightsPath()));
  return file;
}

banet_image Pair::image(const std::vector<std::uint8_t>& rgb) const {
  return {width, height, static_cast<std::ptrdiff_t>(width) * 3, BANET_PIXEL_RGB8, rgb.data()};
}

Fixture::Fixture(const std::string& size, const std::string& network)
    : file(readBytes(dataPath(network + "_fixture_" + size + ".safetensors"))) {
  const auto shape = file.shape("left");  // [1, 3, H, W]
  pair.height = static_cast<int>(shape[2]);
  pair.width = static_cast<int>(shape[3]);
  pair.left = banet::test::fixtureRgb8(file.floats("left"), pair.height, pair.width);
  pair.right = banet::test::fixtureRgb8(file.floats("right"), pair.height, pair.width);
  for (const auto& [k, v] : file.header.at("__metadata__").items()) metadata[k] = v;
}

int Fixture::metaInt(const std::string& key) const {
  return std::stoi(metadata.at(key));
}

const Fixture& fixture(const std::string& size, const std::string& network) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[network + "/" + size];
  if (!slot) slot = std::make_unique<Fixture>(size, network);
  return *slot;
}

Plane::Plane(int w, int h, int pad)
    : width(w), height(h), row(w + pad), values(static_cast<std::size_t>(row) * h, kSentinel) {}

std::vector<float> Plane::dense() const {
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    out.insert(out.end(), values.begin() + static_cast<std::ptrdiff_t>(y) * row,
               values.begin() + static_cast<std::ptrdiff_t>(y) * row + width);
  return out;
}

bool Plane::gapsUntouched() const {
  for (int y = 0; y < height; ++y)
    for (int x = width; x < row; ++x)
      if (values[static_cast<std::size_t>(y) * row + x] != kSentinel) return false;
  return true;
}

ContextPtr createContext(const banet_options* options) {
  banet_context* context = nullptr;
  const banet_status s = banet_create(weightsPath().c_str(), options, &context);
  EXPECT_EQ(s, BANET_OK) << banet_last_error();
  return ContextPtr(context);
}

std::vector<float> disparity(banet_context* context, const Pair& pair) {
  Plane out(pair.width, pair.height);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = out.plane();
  const banet_image l = pair.leftImage(), r = pair.rightImage();
  const banet_status s = banet_compute(context, &l, &r, &outputs);
  EXPECT_EQ(s, BANET_OK) << banet_last_error();
  return out.dense();
}

}  // namespace banet_api_test

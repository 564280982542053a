// Helpers of the C API tests: the fixture files of tests/data read without the library
// (a small safetensors reader and editor on nlohmann::json), image pairs as banet_images,
// and output planes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "banet/banet.h"

namespace banet_api_test {

// Stores any int in a C API enum field, as a C caller may: in C++ a static_cast to the enum
// of a value outside its range is undefined. (Passing such a value as an argument cannot be
// written without a load of it, also undefined: c_api_check.c, a C program, does that.)
template <typename Enum>
void storeInt(Enum& field, int value) {
  static_assert(sizeof(Enum) == sizeof(int), "C API enums are int-sized");
  std::memcpy(&field, &value, sizeof(value));
}

std::string dataPath(const std::string& file);
// The fixture weights: random F16 BANet-2D weights with the authors' key set.
std::string weightsPath();
std::vector<unsigned char> readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes);

// A safetensors file split into its JSON header and data section, to read or edit.
struct SafetensorsFile {
  nlohmann::json header;
  std::vector<unsigned char> data;

  explicit SafetensorsFile(const std::vector<unsigned char>& bytes);
  std::vector<unsigned char> bytes() const;
  std::vector<std::int64_t> shape(const std::string& name) const;
  std::vector<float> floats(const std::string& name) const;  // F32 tensors only
  std::size_t begin(const std::string& name) const;          // data offset
};

// The fixture weights as SafetensorsFile, read once.
const SafetensorsFile& fixtureWeights();

// A stereo pair as 8-bit interleaved images.
struct Pair {
  int width = 0, height = 0;
  std::vector<std::uint8_t> left, right;  // R, G, B per pixel, tightly packed
  banet_image image(const std::vector<std::uint8_t>& rgb) const;
  banet_image leftImage() const { return image(left); }
  banet_image rightImage() const { return image(right); }
};

// A golden fixture ("64x96", "75x209") of BANet-2D or, with network "banet3d", BANet-3D:
// its RGB8 inputs and reference tensors.
struct Fixture {
  explicit Fixture(const std::string& size, const std::string& network = "banet2d");
  SafetensorsFile file;
  Pair pair;
  std::map<std::string, std::string> metadata;
  int metaInt(const std::string& key) const;
};
const Fixture& fixture(const std::string& size, const std::string& network = "banet2d");

// A float plane of width × height with `pad` extra floats per row filled with a sentinel,
// to check that the library writes exactly the rows it should.
struct Plane {
  static constexpr float kSentinel = -12345.0f;
  Plane(int width, int height, int pad = 0);
  int width, height, row;  // row: floats between row starts
  std::vector<float> values;
  banet_plane plane() { return {values.data(), static_cast<std::ptrdiff_t>(row * sizeof(float))}; }
  std::vector<float> dense() const;  // the width × height pixels
  bool gapsUntouched() const;
};

struct ContextDeleter {
  void operator()(banet_context* context) const { banet_destroy(context); }
};
using ContextPtr = std::unique_ptr<banet_context, ContextDeleter>;

// banet_create of the fixture weights with default options (or `options`); fails the test
// on error (then the pointer is null).
ContextPtr createContext(const banet_options* options = nullptr);

// Disparity of `pair` through banet_compute (test fails on error).
std::vector<float> disparity(banet_context* context, const Pair& pair);

}  // namespace banet_api_test

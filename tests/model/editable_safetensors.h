// A safetensors file split into its JSON header and data section, to be edited by the loader
// tests (tests/model/test_banet2d_loader.cpp, test_network_loader.cpp) and written back, and
// the load that expects it refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/model/network.h"
#include "tests/support/test_support.h"

namespace banet::model::test_files {

inline std::vector<unsigned char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct EditableFile {
  nlohmann::json header;
  std::vector<unsigned char> data;

  explicit EditableFile(const std::vector<unsigned char>& b) {
    std::uint64_t n = 0;
    for (int i = 7; i >= 0; --i) n = (n << 8) | b[static_cast<std::size_t>(i)];
    header = nlohmann::json::parse(b.begin() + 8, b.begin() + 8 + static_cast<std::ptrdiff_t>(n));
    data.assign(b.begin() + 8 + static_cast<std::ptrdiff_t>(n), b.end());
  }
  std::vector<unsigned char> bytes() const {
    const std::string text = header.dump();
    std::vector<unsigned char> out;
    const std::uint64_t n = text.size();
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(n >> (8 * i)));
    out.insert(out.end(), text.begin(), text.end());
    out.insert(out.end(), data.begin(), data.end());
    return out;
  }
  // Renames every tensor key with `rename` (metadata untouched).
  void renameKeys(const std::function<std::string(const std::string&)>& rename) {
    nlohmann::json renamed;
    for (const auto& [key, value] : header.items())
      renamed[key == "__metadata__" ? key : rename(key)] = value;
    header = renamed;
  }
  // Byte offset of element `i` of an F16 tensor in the data section.
  std::size_t f16Offset(const std::string& key, std::size_t i) const {
    return header.at(key).at("data_offsets")[0].get<std::size_t>() + 2 * i;
  }
};

// Loads a model file from memory (fp32, cb 8) on the test runtime.
inline Network loadBytes(const std::vector<unsigned char>& bytes) {
  return Network::load(test::testRuntime(), SafeTensors::fromMemory(bytes.data(), bytes.size()),
                       {Precision::kF32, 8});
}

// Loads `bytes` expecting a ModelFormatError whose message holds every one of `needles`.
inline void expectRejected(const std::vector<unsigned char>& bytes,
                           const std::vector<std::string>& needles) {
  try {
    loadBytes(bytes);
    FAIL() << "the model loaded; expected a ModelFormatError";
  } catch (const ModelFormatError& e) {
    for (const auto& needle : needles)
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message lacks '" << needle << "': " << e.what();
  }
}

}  // namespace banet::model::test_files

// Reader of the safetensors format: an 8-byte little-endian header length, a JSON header
// {name: {dtype, shape, data_offsets: [begin, end]}, "__metadata__": {..}}, then the data.
// The file is read once into memory; every offset and size is checked before use.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "host/model/model_error.h"

namespace banet::model {

enum class DType { kF64, kF32, kF16, kBF16, kI64, kI32, kI16, kI8, kU8, kBool };

struct TensorEntry {
  std::string name;
  DType dtype = DType::kF32;
  std::string dtype_name;  // as written in the file, e.g. "F16"
  std::vector<std::int64_t> shape;
  std::size_t begin = 0;  // byte range inside the data section
  std::size_t end = 0;

  std::int64_t elements() const;
};

class SafeTensors {
 public:
  // Throws ModelFileError (cannot read) or ModelFormatError (malformed; names the problem).
  static SafeTensors fromFile(const std::string& path);
  static SafeTensors fromMemory(const void* data, std::size_t size);

  // Tensors in header order.
  const std::vector<TensorEntry>& tensors() const { return tensors_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  bool contains(const std::string& name) const;
  // Throws ModelFormatError for an unknown name.
  const TensorEntry& entry(const std::string& name) const;
  // Values converted to fp32 (F32, F16 and BF16 only; F64 rounds); throws otherwise.
  std::vector<float> floats(const std::string& name) const;

 private:
  void parse(const std::string& origin);

  std::vector<unsigned char> bytes_;
  std::size_t data_start_ = 0;
  std::vector<TensorEntry> tensors_;
  std::map<std::string, std::size_t> index_;
  std::map<std::string, std::string> metadata_;
};

std::string shapeString(const std::vector<std::int64_t>& shape);  // "[32, 3, 3, 3]"

}  // namespace banet::model

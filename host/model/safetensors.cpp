#include "host/model/safetensors.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>

#include "host/tensor/half.h"

namespace banet::model {
namespace {

using nlohmann::json;

// A header larger than this is not a model header but a corrupt length field.
constexpr std::uint64_t kMaxHeaderBytes = 100u << 20;

struct DTypeInfo {
  const char* name;
  DType dtype;
  std::size_t bytes;
};
constexpr DTypeInfo kDTypes[] = {
    {"F64", DType::kF64, 8},   {"F32", DType::kF32, 4}, {"F16", DType::kF16, 2},
    {"BF16", DType::kBF16, 2}, {"I64", DType::kI64, 8}, {"I32", DType::kI32, 4},
    {"I16", DType::kI16, 2},   {"I8", DType::kI8, 1},   {"U8", DType::kU8, 1},
    {"BOOL", DType::kBool, 1},
};

std::size_t dtypeBytes(DType d) {
  for (const auto& t : kDTypes)
    if (t.dtype == d) return t.bytes;
  return 0;
}

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw ModelFormatError(origin + ": " + what);
}

float bf16ToFloat(std::uint16_t bits) {
  const std::uint32_t f = static_cast<std::uint32_t>(bits) << 16;
  float out;
  std::memcpy(&out, &f, sizeof(out));
  return out;
}

}  // namespace

std::int64_t TensorEntry::elements() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::string shapeString(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

SafeTensors SafeTensors::fromFile(const std::string& path) {
  // Only a regular file (or a link to one): a directory opens like a file on POSIX but has
  // no bytes, and opening a FIFO blocks until a writer comes, possibly forever.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw ModelFileError("model path '" + path + "' is " +
                         (std::filesystem::is_directory(status) ? "a directory"
                          : std::filesystem::is_fifo(status)    ? "a FIFO"
                                                                : "not a regular file") +
                         ", not a model file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ModelFileError("cannot open model file '" + path + "'");
  const std::streamoff size = in.tellg();
  if (size < 0) throw ModelFileError("cannot read model file '" + path + "'");
  SafeTensors st;
  st.bytes_.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(st.bytes_.data()), size))
    throw ModelFileError("cannot read model file '" + path + "'");
  st.parse(path);
  return st;
}

SafeTensors SafeTensors::fromMemory(const void* data, std::size_t size) {
  if (data == nullptr && size != 0) throw ModelFormatError("model buffer is null");
  SafeTensors st;
  const auto* p = static_cast<const unsigned char*>(data);
  st.bytes_.assign(p, p + size);
  st.parse("model buffer");
  return st;
}

void SafeTensors::parse(const std::string& origin) {
  if (bytes_.size() < 8)
    fail(origin, "file of " + std::to_string(bytes_.size()) + " bytes is too short (truncated?)");
  std::uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | bytes_[static_cast<std::size_t>(i)];
  if (header_len > kMaxHeaderBytes || header_len > bytes_.size() - 8)
    fail(origin, "header length " + std::to_string(header_len) + " exceeds the file of " +
                     std::to_string(bytes_.size()) + " bytes (truncated or not safetensors)");
  data_start_ = 8 + static_cast<std::size_t>(header_len);
  const std::size_t data_size = bytes_.size() - data_start_;

  json header;
  try {
    header =
        json::parse(bytes_.begin() + 8, bytes_.begin() + static_cast<std::ptrdiff_t>(data_start_));
  } catch (const json::exception& e) {
    fail(origin, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) fail(origin, "header is not a JSON object");

  for (const auto& [name, value] : header.items()) {
    if (name == "__metadata__") {
      if (!value.is_object()) fail(origin, "__metadata__ is not an object");
      for (const auto& [k, v] : value.items()) {
        if (!v.is_string()) fail(origin, "metadata value of '" + k + "' is not a string");
        metadata_[k] = v.get<std::string>();
      }
      continue;
    }
    const std::string where = "tensor '" + name + "'";
    if (!value.is_object()) fail(origin, where + " is not an object");
    if (!value.contains("dtype") || !value["dtype"].is_string())
      fail(origin, where + " has no dtype string");
    if (!value.contains("shape") || !value["shape"].is_array())
      fail(origin, where + " has no shape array");
    if (!value.contains("data_offsets") || !value["data_offsets"].is_array() ||
        value["data_offsets"].size() != 2)
      fail(origin, where + " has no [begin, end] data_offsets");

    TensorEntry e;
    e.name = name;
    e.dtype_name = value["dtype"].get<std::string>();
    const DTypeInfo* info = nullptr;
    for (const auto& t : kDTypes)
      if (e.dtype_name == t.name) info = &t;
    if (info == nullptr) fail(origin, where + " has unsupported dtype " + e.dtype_name);
    e.dtype = info->dtype;

    std::uint64_t elements = 1;
    for (const auto& d : value["shape"]) {
      if (!d.is_number_unsigned()) fail(origin, where + " has a non-integer or negative dimension");
      const std::uint64_t dim = d.get<std::uint64_t>();
      if (dim != 0 && elements > std::numeric_limits<std::uint64_t>::max() / dim / info->bytes)
        fail(origin, where + " has a shape whose size overflows");
      elements *= dim;
      e.shape.push_back(static_cast<std::int64_t>(dim));
    }
    const auto& offs = value["data_offsets"];
    if (!offs[0].is_number_unsigned() || !offs[1].is_number_unsigned())
      fail(origin, where + " has non-integer data_offsets");
    const std::uint64_t begin = offs[0].get<std::uint64_t>(), end = offs[1].get<std::uint64_t>();
    if (begin > end || end > data_size)
      fail(origin, where + " has data_offsets [" + std::to_string(begin) + ", " +
                       std::to_string(end) + "] outside the data section of " +
                       std::to_string(data_size) + " bytes (truncated?)");
    if (end - begin != elements * info->bytes)
      fail(origin, where + " holds " + std::to_string(end - begin) + " bytes but shape " +
                       shapeString(e.shape) + " of " + e.dtype_name + " needs " +
                       std::to_string(elements * info->bytes));
    e.begin = static_cast<std::size_t>(begin);
    e.end = static_cast<std::size_t>(end);
    tensors_.push_back(std::move(e));
  }

  // Tensors must not share bytes (the format requires a dense, non-overlapping layout).
  std::vector<const TensorEntry*> by_offset;
  for (const auto& t : tensors_) by_offset.push_back(&t);
  std::sort(by_offset.begin(), by_offset.end(),
            [](const TensorEntry* a, const TensorEntry* b) { return a->begin < b->begin; });
  for (std::size_t i = 1; i < by_offset.size(); ++i)
    if (by_offset[i]->begin < by_offset[i - 1]->end)
      fail(origin,
           "tensors '" + by_offset[i - 1]->name + "' and '" + by_offset[i]->name + "' overlap");

  // Header order, as written: nlohmann::json sorts keys, so restore it from the offsets.
  std::sort(tensors_.begin(), tensors_.end(),
            [](const TensorEntry& a, const TensorEntry& b) { return a.begin < b.begin; });
  for (std::size_t i = 0; i < tensors_.size(); ++i) index_[tensors_[i].name] = i;
}

bool SafeTensors::contains(const std::string& name) const {
  return index_.count(name) != 0;
}

const TensorEntry& SafeTensors::entry(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw ModelFormatError("model has no tensor '" + name + "'");
  return tensors_[it->second];
}

std::vector<float> SafeTensors::floats(const std::string& name) const {
  const TensorEntry& e = entry(name);
  const unsigned char* p = bytes_.data() + data_start_ + e.begin;
  const std::size_t n = (e.end - e.begin) / dtypeBytes(e.dtype);
  std::vector<float> out(n);
  switch (e.dtype) {
    case DType::kF32:
      if (n) std::memcpy(out.data(), p, n * 4);
      break;
    case DType::kF64:
      for (std::size_t i = 0; i < n; ++i) {
        double d;
        std::memcpy(&d, p + 8 * i, 8);
        out[i] = static_cast<float>(d);
      }
      break;
    case DType::kF16:
    case DType::kBF16:
      for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t h;
        std::memcpy(&h, p + 2 * i, 2);
        out[i] = e.dtype == DType::kF16 ? halfToFloat(h) : bf16ToFloat(h);
      }
      break;
    default:
      throw ModelFormatError("tensor '" + name + "' has dtype " + e.dtype_name +
                             ", not a floating-point type");
  }
  return out;
}

}  // namespace banet::model

#include "host/model/weight_store.h"

#include <cmath>
#include <sstream>

namespace banet::model {
namespace {

const std::string kModulePrefix = "module.";
const std::string kBlock3 = "fnet.block3.";

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A list for an error message, cut after `limit` entries so a wrong file stays readable.
std::string listOf(const std::vector<std::string>& items, std::size_t limit = 40) {
  std::ostringstream s;
  for (std::size_t i = 0; i < items.size() && i < limit; ++i) s << "\n  " << items[i];
  if (items.size() > limit) s << "\n  ... and " << items.size() - limit << " more";
  return s.str();
}

}  // namespace

std::string canonicalKey(const std::string& file_key, bool block3_numbered_0_1) {
  std::string key =
      startsWith(file_key, kModulePrefix) ? file_key.substr(kModulePrefix.size()) : file_key;
  if (block3_numbered_0_1 && startsWith(key, kBlock3) && key.size() > kBlock3.size() + 1 &&
      key[kBlock3.size() + 1] == '.') {
    const char stage = key[kBlock3.size()];
    if (stage == '0' || stage == '1') key[kBlock3.size()] = stage == '0' ? '3' : '4';
  }
  return key;
}

WeightStore::WeightStore(const SafeTensors& file) : file_(file) {
  // The note numbers block3's stages 0/1; the checkpoints (slices of timm's blocks) 3/4.
  bool has_3_4 = false, has_0_1 = false;
  for (const auto& t : file.tensors()) {
    const std::string key = canonicalKey(t.name, false);
    has_3_4 |= startsWith(key, kBlock3 + "3.") || startsWith(key, kBlock3 + "4.");
    has_0_1 |= startsWith(key, kBlock3 + "0.") || startsWith(key, kBlock3 + "1.");
  }
  const bool renumber = has_0_1 && !has_3_4;
  for (const auto& t : file.tensors()) {
    if (endsWith(t.name, "num_batches_tracked")) continue;  // int64 training counter
    const std::string key = canonicalKey(t.name, renumber);
    const auto [it, inserted] = file_key_.emplace(key, t.name);
    if (!inserted)
      throw ModelFormatError("model file has both '" + it->second + "' and '" + t.name +
                             "', which name the same tensor '" + key + "'");
  }
}

bool WeightStore::contains(const std::string& key) const {
  return file_key_.count(key) != 0;
}

const TensorShape& WeightStore::shape(const std::string& key) const {
  const auto it = file_key_.find(key);
  if (it == file_key_.end()) throw ModelFormatError("model file has no tensor '" + key + "'");
  return file_.entry(it->second).shape;
}

void WeightStore::requireExactly(const std::map<std::string, TensorShape>& expected,
                                 const std::string& network) const {
  std::vector<std::string> missing, misshaped, unexpected;
  for (const auto& [key, want] : expected) {
    if (!contains(key)) {
      missing.push_back(key + " " + shapeString(want));
    } else if (shape(key) != want) {
      misshaped.push_back(key + ": expected " + shapeString(want) + ", file has " +
                          shapeString(shape(key)));
    }
  }
  for (const auto& [key, file_key] : file_key_)
    if (expected.count(key) == 0) unexpected.push_back(file_key);
  if (missing.empty() && misshaped.empty() && unexpected.empty()) return;
  std::string msg = "model file does not match " + network + ":";
  if (!missing.empty())
    msg += "\n" + std::to_string(missing.size()) + " missing key(s):" + listOf(missing);
  if (!misshaped.empty())
    msg += "\n" + std::to_string(misshaped.size()) + " mis-shaped key(s):" + listOf(misshaped);
  if (!unexpected.empty())
    msg += "\n" + std::to_string(unexpected.size()) + " unexpected key(s):" + listOf(unexpected);
  throw ModelFormatError(msg);
}

std::vector<float> WeightStore::values(const std::string& key, const TensorShape& expected) const {
  const TensorShape& actual = shape(key);
  if (actual != expected)
    throw ModelFormatError("tensor '" + key + "' has shape " + shapeString(actual) + ", expected " +
                           shapeString(expected));
  std::vector<float> v = file_.floats(file_key_.at(key));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw ModelFormatError("tensor '" + key + "' holds a non-finite value (" +
                             std::to_string(v[i]) + ") at element " + std::to_string(i));
  return v;
}

BatchNorm readBatchNorm(const WeightStore& store, const std::string& prefix, int channels) {
  const TensorShape shape = {channels};
  return {store.values(prefix + ".weight", shape), store.values(prefix + ".bias", shape),
          store.values(prefix + ".running_mean", shape),
          store.values(prefix + ".running_var", shape)};
}

void foldBatchNorm(std::vector<float>& weight, const TensorShape& dims, int axis,
                   std::vector<float>& bias, const BatchNorm& bn, const std::string& prefix) {
  const std::size_t channels = bn.gamma.size();
  // weight = [outer][channels][inner] around the BN axis.
  std::size_t outer = 1, inner = 1;
  for (int i = 0; i < axis; ++i) outer *= static_cast<std::size_t>(dims[i]);
  for (std::size_t i = axis + 1; i < dims.size(); ++i) inner *= static_cast<std::size_t>(dims[i]);
  std::vector<double> scale(channels);
  for (std::size_t c = 0; c < channels; ++c) {
    if (!(bn.var[c] >= 0))
      throw ModelFormatError("BatchNorm '" + prefix + "' has a negative running_var (" +
                             std::to_string(bn.var[c]) + ") in channel " + std::to_string(c));
    scale[c] = bn.gamma[c] / std::sqrt(static_cast<double>(bn.var[c]) + kBatchNormEps);
  }
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t c = 0; c < channels; ++c)
      for (std::size_t i = 0; i < inner; ++i) {
        float& w = weight[(o * channels + c) * inner + i];
        w = static_cast<float>(w * scale[c]);
      }
  if (bias.empty()) bias.assign(channels, 0.0f);
  for (std::size_t c = 0; c < channels; ++c)
    bias[c] =
        static_cast<float>((static_cast<double>(bias[c]) - bn.mean[c]) * scale[c] + bn.beta[c]);
}

}  // namespace banet::model

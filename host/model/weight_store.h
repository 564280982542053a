// Checkpoint tensors by their canonical key, for binding weights to layers: the key
// spellings of the authors' checkpoints are accepted (a `module.` prefix from
// nn.DataParallel; fnet.block3 stages numbered 0/1 as in the architecture note instead of
// the checkpoints' 3/4), every shape is checked, non-finite values are rejected, and the
// BatchNorms are folded into the conv before them.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "host/model/safetensors.h"

namespace banet::model {

using TensorShape = std::vector<std::int64_t>;

class WeightStore {
 public:
  // Indexes `file` (which must outlive the store). Throws ModelFormatError when two file
  // keys map to one canonical key. num_batches_tracked counters are ignored.
  explicit WeightStore(const SafeTensors& file);

  bool contains(const std::string& key) const;
  // Shape as stored; throws ModelFormatError naming the key when it is missing.
  const TensorShape& shape(const std::string& key) const;
  // Checks the complete set at once: every `expected` key present with its shape, and no
  // other key in the file. Throws one ModelFormatError ("does not match <network>:")
  // listing every missing, mis-shaped and unexpected key.
  void requireExactly(const std::map<std::string, TensorShape>& expected,
                      const std::string& network) const;
  // fp32 values of `key` after checking its shape and that every value is finite; throws
  // ModelFormatError naming the key, the expected and the actual shape (or the bad value).
  std::vector<float> values(const std::string& key, const TensorShape& expected) const;

 private:
  const SafeTensors& file_;
  std::map<std::string, std::string> file_key_;  // canonical key -> key in the file
};

// Canonical spelling: no `module.` prefix; `fnet.block3.{0,1}.` renamed to `{3,4}.` when
// `block3_numbered_0_1` (a checkpoint written after the note's numbering).
std::string canonicalKey(const std::string& file_key, bool block3_numbered_0_1);

constexpr double kBatchNormEps = 1e-5;

// BatchNorm parameters of `channels` channels, as read from <prefix>.{weight, bias,
// running_mean, running_var}.
struct BatchNorm {
  std::vector<float> gamma, beta, mean, var;
};
BatchNorm readBatchNorm(const WeightStore& store, const std::string& prefix, int channels);

// Folds `bn` into a conv weight whose BN channel is dimension `axis` (0: conv
// [cout][cin][k][k]; 1: transposed conv [cin][cout][k][k]) of `dims`:
// w' = w·γ/√(var+eps), b' = (b − mean)·γ/√(var+eps) + β, in double. `bias` is the conv's own
// bias (empty for none) and returns the folded bias. Throws ModelFormatError naming
// `prefix` for a negative variance.
void foldBatchNorm(std::vector<float>& weight, const TensorShape& dims, int axis,
                   std::vector<float>& bias, const BatchNorm& bn, const std::string& prefix);

}  // namespace banet::model

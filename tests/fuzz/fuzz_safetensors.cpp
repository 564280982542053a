// Fuzz target: the safetensors reader (SafeTensors::fromMemory) on arbitrary bytes, then
// the weight checks Network::load makes before it needs a device: the key index
// (WeightStore), every expected BANet-2D tensor's shape and values, and the exact key set.
// A ModelFormatError is the documented rejection; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "host/model/banet2d_graph.h"
#include "host/model/layer_ops.h"
#include "host/model/network.h"
#include "host/model/safetensors.h"
#include "host/model/weight_store.h"

namespace {

using banet::ModelFormatError;
using namespace banet::model;

// The keys and shapes a BANet-2D checkpoint must hold, as Network::load builds them.
const std::map<std::string, TensorShape>& expectedBanet2dWeights() {
  static const std::map<std::string, TensorShape> expected = [] {
    std::map<std::string, TensorShape> shapes;
    for (const LayerSpec& l : buildBanet2dGraph(Network::kDisparities).layers)
      expectedWeights(l, shapes);
    return shapes;
  }();
  return expected;
}

void checkWeights(const SafeTensors& file) {
  for (const TensorEntry& t : file.tensors()) {
    try {
      file.floats(t.name);
    } catch (const ModelFormatError&) {  // an integer dtype
    }
  }
  const WeightStore store(file);
  for (const auto& [key, shape] : expectedBanet2dWeights()) {
    if (!store.contains(key)) continue;
    try {
      store.values(key, shape);
    } catch (const ModelFormatError&) {  // wrong shape or a non-finite value
    }
  }
  store.requireExactly(expectedBanet2dWeights(), "BANet-2D");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    checkWeights(SafeTensors::fromMemory(data, size));
  } catch (const ModelFormatError&) {
  }
  return 0;
}

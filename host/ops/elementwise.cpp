#include "host/ops/elementwise.h"

#include <algorithm>
#include <limits>

namespace banet::ops {
namespace {
constexpr int kTileBlocks = 4;      // TB in cl_kernels/elementwise.cl
constexpr std::size_t kGroup = 64;  // work-items per group: each does only TB blocks
}  // namespace

const char* elementwiseKindName(ElementwiseKind kind) {
  switch (kind) {
    case ElementwiseKind::kMultiply:
      return "mul";
    case ElementwiseKind::kAdd:
      return "add";
  }
  return "unknown";
}

Elementwise::Elementwise(runtime::Runtime& rt, const ElementwiseDesc& desc,
                         const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  const std::string op = "elementwise";
  require(desc.kind == ElementwiseKind::kMultiply || desc.kind == ElementwiseKind::kAdd, op,
          "unknown kind " + std::to_string(static_cast<int>(desc.kind)));
  require(desc.act == Activation::kNone || desc.act == Activation::kRelu ||
              desc.act == Activation::kRelu6,
          op,
          std::string("activation must map 0 to 0 (none, relu, relu6) so padding lanes stay "
                      "zero, got ") +
              activationName(desc.act));
  const char* name =
      desc.kind == ElementwiseKind::kMultiply ? "elementwise_mul" : "elementwise_add";
  kernel_ = rt.kernel("elementwise", name, config, "-DTB=" + std::to_string(kTileBlocks));
}

void Elementwise::enqueue(const DeviceTensor& a, const DeviceTensor& b, DeviceTensor& out,
                          const std::string& label) const {
  const std::string op = std::string("elementwise ") + elementwiseKindName(desc_.kind);
  requireTensor(a, op, "input a", a.shape(), config_);
  requireTensor(b, op, "input b", a.shape(), config_);
  requireTensor(out, op, "output", a.shape(), config_);
  // Aliasing is allowed: one shape means one layout, so out == a or out == b is element-
  // for-element in place. (Tensors are move-only, so buffers never partially overlap.)
  const std::size_t blocks = a.paddedElements() / static_cast<std::size_t>(config_.cb);
  require(blocks <= static_cast<std::size_t>(std::numeric_limits<int>::max()), op,
          "tensor " + a.shape().str() + " has more blocks than an int counts");
  kernel_.setArgs(a.buffer(), b.buffer(), out.buffer(), static_cast<int>(blocks),
                  static_cast<int>(desc_.act));
  const std::size_t items = (blocks + kTileBlocks - 1) / kTileBlocks;
  rt_.launch(kernel_, runtime::Range(items), runtime::Range(std::min(items, kGroup)), label);
}

}  // namespace banet::ops

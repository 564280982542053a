#include "host/ops/elementwise.h"

#include <algorithm>
#include <limits>

namespace banet::ops {
namespace {
constexpr int kTileBlocks = 4;  // TB in cl_kernels/elementwise.cl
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
  kernel_ = rt.kernel(
      "elementwise", name, config,
      {{"ACT", static_cast<long>(desc.act)}, {"TB", tileWidth(rt.resolve(config), kTileBlocks)}});
}

void Elementwise::enqueue(const DeviceTensor& a, const DeviceTensor& b, DeviceTensor& out,
                          const std::string& label) const {
  const std::string op = std::string("elementwise ") + elementwiseKindName(desc_.kind);
  requireTensor(a, op, "input a", a.shape(), config_);
  requireTensor(b, op, "input b", a.shape(), config_);
  requireTensor(out, op, "output", a.shape(), config_);
  // With buffers aliasing is allowed: one shape means one layout, so out == a or out == b
  // is element-for-element in place (tensors are move-only, so buffers never partially
  // overlap). An image cannot be both read and written by one kernel.
  if (config_.storage == Storage::kImage)
    require(out.mem() != a.mem() && out.mem() != b.mem(), op,
            "with image storage the output must not alias an input");
  launch(a, b, out, label);
}

void Elementwise::enqueueBroadcast(const DeviceTensor& volume, const VolumeShape& shape,
                                   const DeviceTensor& plane, DeviceTensor& out,
                                   const std::string& label) const {
  const std::string op = std::string("elementwise ") + elementwiseKindName(desc_.kind);
  // Any channel count but one: the volume's own (a tensor cannot have none). A one-channel
  // volume holds its depth in the lanes (host/tensor/volume.h), which a plane does not have.
  require(shape.c != 1 || shape.d == 1, op,
          "a one-channel volume (its depth in the channel lanes) cannot take a plane's broadcast");
  requireVolume(volume, op, "volume", shape, shape.c, config_);
  requireTensor(plane, op, "plane", {shape.c, shape.h, shape.w}, config_);
  requireTensor(out, op, "output", shape.planes(), config_);
  // A plane row is read for every slice, so out must not be it; out == volume is in place
  // element for element (buffers only, as enqueue).
  require(out.mem() != plane.mem(), op, "the output must not alias the plane");
  if (config_.storage == Storage::kImage)
    require(out.mem() != volume.mem(), op, "with image storage the output must not alias an input");
  launch(volume, plane, out, label);
}

void Elementwise::launch(const DeviceTensor& a, const DeviceTensor& b, DeviceTensor& out,
                         const std::string& label) const {
  kernel_.setArgs(a.arg(), b.arg(), out.arg(), a.blocks());
  const int tb = tileWidth(kernel_.config(), kTileBlocks);
  const auto tiles = static_cast<std::size_t>(ceilDiv(a.shape().w, tb));
  const auto rows = static_cast<std::size_t>(a.shape().h);
  rt_.launch(kernel_, runtime::Range(tiles, rows, static_cast<std::size_t>(a.blocks())),
             localSize3d(tiles, rows), label);
}

}  // namespace banet::ops

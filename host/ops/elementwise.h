// Elementwise binary ops on two tensors of one shape, standalone (a conv epilogue may fuse
// them later): out = act(a ⊙ b) (guided excitation) or act(a + b) (hourglass merge).
// Kernel: cl_kernels/elementwise.cl.
#pragma once

#include <string>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"
#include "host/tensor/volume.h"

namespace banet::ops {

enum class ElementwiseKind { kMultiply, kAdd };

struct ElementwiseDesc {
  ElementwiseKind kind = ElementwiseKind::kAdd;
  // kNone, kRelu or kRelu6: they map 0 to 0, so padding lanes stay zero (sigmoid would not).
  Activation act = Activation::kNone;
};

const char* elementwiseKindName(ElementwiseKind kind);

class Elementwise {
 public:
  Elementwise(runtime::Runtime& rt, const ElementwiseDesc& desc, const KernelConfig& config);

  const ElementwiseDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const { return in; }
  // Enqueues out = act(a op b); a, b and out share one shape. Each value is read before it
  // is written by the same work-item, so out may be a or b (in place); does not wait.
  void enqueue(const DeviceTensor& a, const DeviceTensor& b, DeviceTensor& out,
               const std::string& label = "elementwise") const;
  // out = act(volume op plane) with the C×H×W `plane` applied to every depth slice of the
  // C×D×H×W `volume` (BANet-3D's guided excitation); out holds a volume of the same shape
  // and may be `volume` itself with buffers, never `plane`.
  void enqueueBroadcast(const DeviceTensor& volume, const VolumeShape& shape,
                        const DeviceTensor& plane, DeviceTensor& out,
                        const std::string& label = "elementwise") const;

 private:
  void launch(const DeviceTensor& a, const DeviceTensor& b, DeviceTensor& out,
              const std::string& label) const;

  runtime::Runtime& rt_;
  ElementwiseDesc desc_;
  KernelConfig config_;
  runtime::Kernel kernel_;
};

}  // namespace banet::ops

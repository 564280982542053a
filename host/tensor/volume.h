// Shapes of 3-D volumes (C, D, H, W), batch 1: BANet-3D's cost volumes. A volume lives in a
// DeviceTensor of shape (C, D·H, W): depth slice d is rows d·H .. d·H + H − 1, so buffers
// are [C/cb][D][H][W][cb] (PyTorch's NCDHW, channel-blocked) and images hold the slices one
// above the other. Every 2-D accessor, storage, precision and elementwise op then serves
// volumes as they are; the 3-D ops take the depth from the VolumeShape they are given (a
// tensor's rows fix D·H, not how they split: the caller's shape says that).
// A one-channel volume holds its D slices in the channel lanes instead: a D×H×W tensor,
// whose NCHW values are the volume's NCDHW ones. Padded to whole blocks, one channel
// would take a block of cb lanes per voxel (cb times its size: BANet-3D's correlation and
// aggregation outputs, 100 MB each at 960×544 with cb 16 instead of 6); as D channels it
// is whole blocks, and the 2-D ops (correlation, regression) read and write it as they are.
#pragma once

#include <cstddef>
#include <string>

#include "host/tensor/tensor.h"

namespace banet {

struct VolumeShape {
  int c = 0, d = 0, h = 0, w = 0;
  bool operator==(const VolumeShape& o) const {
    return c == o.c && d == o.d && h == o.h && w == o.w;
  }
  bool operator!=(const VolumeShape& o) const { return !(*this == o); }
  std::size_t elements() const { return static_cast<std::size_t>(c) * d * h * w; }
  // The DeviceTensor shape that holds it: (C, D·H, W); (D, H, W) for one channel.
  Shape planes() const { return c == 1 ? Shape{d, h, w} : Shape{c, d * h, w}; }
  std::string str() const;  // "8x48x136x240"
};

}  // namespace banet

// Bilinear resize with PyTorch F.interpolate(mode='bilinear', align_corners=False)
// semantics, any output size (up or down), + optional residual (HAS_RESIDUAL), output at a
// channel offset of a larger tensor.
// Host: host/ops/resize_bilinear.cpp. Test: tests/ops/test_resize_bilinear.cpp.
//
// Per axis: src = (dst + 0.5)·scale − 0.5 clamped below at 0, scale = in / out (float, as
// PyTorch computes it); i0 = floor(src), i1 = min(i0 + 1, in − 1), λ = src − i0.
// Work-item: one channel block × TW consecutive output pixels of a row; the row's
// coordinates are computed once, each pixel blends four CB-lane input blocks.
// NDRange: (ceil(out_w / TW), out_h, ceil(channels / CB)).
#ifndef TW
#define TW 4
#endif

#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
// OUT_CB: the output's channel block, CB unless it is a narrow tensor (buffers: at most 4
// channels in blocks of 4 lanes, host/runtime/kernel_config.h, narrowLayout), as the
// network's upsampled confidence and attention maps; the host then passes offset 0.
#ifndef OUT_CB
#define OUT_CB CB
#endif
#if OUT_CB != CB && (STORAGE_IMAGE || HAS_RESIDUAL)
#error "a narrow output is a buffer, without a residual"
#endif

// residual: tensor of channels×out_h×out_w (read only with HAS_RESIDUAL).
__kernel void resize_bilinear(TENSOR_IN(in), TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset,
                              int channels, float scale_y, float scale_x) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || b * CB >= channels) return;

  const float sy = fmax(((float)oy + 0.5f) * scale_y - 0.5f, 0.0f);
  // src < in − 0.5 always; the min only guards float rounding from reading past the edge.
  const int y0 = min((int)sy, in_h - 1);
  const int y1 = min(y0 + 1, in_h - 1);
  const ACC ly = sy - (float)y0;

  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    const float sx = fmax(((float)ox + 0.5f) * scale_x - 0.5f, 0.0f);
    const int xa = min((int)sx, in_w - 1);
    const int xb = min(xa + 1, in_w - 1);
    const ACC lx = sx - (float)xa;
    const ACCV top = RNDV((1 - lx) * READ_BLOCK(in, b, y0, xa) + lx * READ_BLOCK(in, b, y0, xb));
    const ACCV bottom = RNDV((1 - lx) * READ_BLOCK(in, b, y1, xa) + lx * READ_BLOCK(in, b, y1, xb));
    ACCV v = RNDV((1 - ly) * top + ly * bottom);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, b, oy, ox));
#endif
#if OUT_CB != CB
#pragma unroll
    for (int l = 0; l < OUT_CB; ++l)
      if (l < channels) STORE(laneOf(v, l), out, blockIndex(0, oy, ox, out_h, out_w) * OUT_CB + l);
#else
    storeBlock(v, TENSOR(out), b, channels, out_c_offset, oy, ox);
#endif
  }
}

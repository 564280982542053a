// Depthwise 3×3 convolution (groups = channels), stride STRIDE (1 or 2), zero padding 1,
// with a fused epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT); output at a
// channel offset of a larger tensor.
// Host: host/ops/depthwise_conv.cpp. Test: tests/ops/test_depthwise_conv.cpp.
//
// Work-item: one channel block (CB lanes) × TW consecutive output pixels of a row, kept as TW
// register accumulators; every tap is one block read of an input pixel (READ_BLOCK) and one
// multiply-add with that tap's weight block. Tiles whose window lies inside the row skip the
// x checks.
// NDRange: (ceil(out_w / TW), out_h, ceil(channels / CB)).
#ifndef TW
#define TW 4
#endif
#ifndef STRIDE
#error "STRIDE must be defined"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif

// weight: [channels/CB][3][3][CB] (zeros beyond channels): rows (b) of 9 blocks;
// bias: [channels_pad];
// residual: tensor of channels×out_h×out_w (read only with HAS_RESIDUAL).
__kernel void depthwise_conv3x3(TENSOR_IN(in), WEIGHTS(weight), __global const FLT* bias,
                                TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset,
                                int channels) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || b * CB >= channels) return;

  const int ix0 = x0 * STRIDE - 1;  // leftmost input column of the tile's window
  const bool interior = ix0 >= 0 && (x0 + TW - 1) * STRIDE + 1 < in_w;
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

#pragma unroll
  for (int ky = 0; ky < 3; ++ky) {
    const int iy = oy * STRIDE - 1 + ky;
    if (iy < 0 || iy >= in_h) continue;
    ACCV w[3];
#pragma unroll
    for (int kx = 0; kx < 3; ++kx) w[kx] = LOAD_WEIGHT(weight, 9, b, ky * 3 + kx);
    if (interior) {
#pragma unroll
      for (int p = 0; p < TW; ++p)
#pragma unroll
        for (int kx = 0; kx < 3; ++kx)
          acc[p] = MADV(READ_BLOCK(in, b, iy, ix0 + p * STRIDE + kx), w[kx], acc[p]);
    } else {
#pragma unroll
      for (int p = 0; p < TW; ++p)
#pragma unroll
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = ix0 + p * STRIDE + kx;
          if (ix >= 0 && ix < in_w) acc[p] = MADV(READ_BLOCK(in, b, iy, ix), w[kx], acc[p]);
        }
    }
  }

  const ACCV bv = LOADV(bias, b);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACCV v = RNDV(acc[p] + bv);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, b, oy, ox));
#endif
    storeBlock(activate(v), TENSOR(out), b, channels, out_c_offset, oy, ox);
  }
}

// Depthwise 3×3 convolution (groups = channels), stride 1 or 2, zero padding 1, with a fused
// epilogue: + bias, + residual, activation; output at a channel offset of a larger tensor.
// Host: host/ops/depthwise_conv.cpp. Test: tests/ops/test_depthwise_conv.cpp.
//
// Work-item: one channel block (CB lanes) × TW consecutive output pixels of a row, kept as TW
// register accumulators; every tap is one vector load of an input pixel's block (LOADV) and one
// FMA with that tap's weight block. Tiles whose window lies inside the row skip the x checks.
// NDRange: (ceil(out_w / TW), out_h, ceil(channels / CB)).
#ifndef TW
#define TW 4
#endif

// weight: [channels/CB][3][3][CB] (zeros beyond channels); bias: [channels_pad] or NULL;
// residual: tensor of channels×out_h×out_w or NULL.
__kernel void depthwise_conv3x3(__global const FLT* in, int in_h, int in_w,
                                __global const FLT* weight, __global const FLT* bias,
                                __global const FLT* residual, __global FLT* out, int out_c_offset,
                                int out_h, int out_w, int channels, int stride, int act) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || b * CB >= channels) return;

  const int ix0 = x0 * stride - 1;  // leftmost input column of the tile's window
  const bool interior = ix0 >= 0 && (x0 + TW - 1) * stride + 1 < in_w;
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

  for (int ky = 0; ky < 3; ++ky) {
    const int iy = oy * stride - 1 + ky;
    if (iy < 0 || iy >= in_h) continue;
    const size_t row = blockIndex(b, iy, 0, in_h, in_w);
    ACCV w[3];
#pragma unroll
    for (int kx = 0; kx < 3; ++kx) w[kx] = LOADV(weight, (size_t)(b * 3 + ky) * 3 + kx);
    if (interior) {
#pragma unroll
      for (int p = 0; p < TW; ++p) {
        const size_t i = row + ix0 + p * stride;
#pragma unroll
        for (int kx = 0; kx < 3; ++kx) acc[p] = fma(LOADV(in, i + kx), w[kx], acc[p]);
      }
    } else {
#pragma unroll
      for (int p = 0; p < TW; ++p)
#pragma unroll
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = ix0 + p * stride + kx;
          if (ix >= 0 && ix < in_w) acc[p] = fma(LOADV(in, row + ix), w[kx], acc[p]);
        }
    }
  }

  const ACCV bv = bias ? LOADV(bias, b) : (ACCV)(0);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACCV v = acc[p] + bv;
    if (residual) v += LOADV(residual, blockIndex(b, oy, ox, out_h, out_w));
    storeBlock(activate(v, act), out, b, channels, out_c_offset, oy, ox, out_h, out_w);
  }
}

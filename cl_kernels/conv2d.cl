// Dense k×k convolution (k = 1, 3, 5), stride 1 or 2, zero padding k/2, with a fused
// epilogue: + bias, + residual, activation; output at a channel offset of a larger tensor.
// Host: host/ops/conv2d.cpp. Test: tests/ops/test_conv2d.cpp.
//
// Work-item: one output channel block (CB channels) × TW consecutive output pixels of a
// row, kept as TW register accumulators of CB lanes (CPU-style tile: the reduction loop
// runs inside the work-item, every weight block load feeds TW FMAs).
// NDRange: (ceil(out_w / TW), out_h, ceil(cout / CB)).
#ifndef TW
#define TW 4
#endif

// weight: [cout/CB][k][k][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond cin)
// bias:   [cout_pad] or NULL; residual: tensor of cout×out_h×out_w or NULL.
__kernel void conv2d(__global const FLT* in, int in_c, int in_h, int in_w,
                     __global const FLT* weight, __global const FLT* bias,
                     __global const FLT* residual, __global FLT* out, int out_c_offset, int out_h,
                     int out_w, int cout, int ksize, int stride, int act) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || ob * CB >= cout) return;

  const int pad = ksize / 2;
  const int in_blocks = (in_c + CB - 1) / CB;
  const int cin_pad = in_blocks * CB;
  const size_t block_step = (size_t)in_h * in_w * CB;
  // Unrolled loops over private arrays keep them in registers (PoCL leaves a rolled loop's
  // array on the stack).
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

  for (int ky = 0; ky < ksize; ++ky) {
    const int iy = oy * stride - pad + ky;
    if (iy < 0 || iy >= in_h) continue;
    for (int kx = 0; kx < ksize; ++kx) {
      // Per pixel: a clamped source pointer and a 0/1 factor for the zero padding, so the
      // reduction below has no branch.
      const __global FLT* src[TW];
      ACC inside[TW];
#pragma unroll
      for (int p = 0; p < TW; ++p) {
        const int ix = (x0 + p) * stride - pad + kx;
        inside[p] = (ix >= 0 && ix < in_w) ? 1 : 0;
        src[p] = in + blockIndex(0, iy, clamp(ix, 0, in_w - 1), in_h, in_w) * CB;
      }
      const __global FLT* w = weight + ((size_t)(ob * ksize + ky) * ksize + kx) * cin_pad * CB;
      for (int ib = 0; ib < in_blocks; ++ib, w += CB * CB) {
#pragma unroll
        for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of input and weight are zero
          const ACCV wv = LOADV(w, l);
#pragma unroll
          for (int p = 0; p < TW; ++p)
            acc[p] = fma((ACCV)(LOAD(src[p], l) * inside[p]), wv, acc[p]);
        }
#pragma unroll
        for (int p = 0; p < TW; ++p) src[p] += block_step;
      }
    }
  }

  const ACCV b = bias ? LOADV(bias, ob) : (ACCV)(0);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACCV v = acc[p] + b;
    if (residual) v += LOADV(residual, blockIndex(ob, oy, ox, out_h, out_w));
    storeBlock(activate(v, act), out, ob, cout, out_c_offset, oy, ox, out_h, out_w);
  }
}

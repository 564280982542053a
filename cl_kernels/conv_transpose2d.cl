// Transposed convolution (PyTorch ConvTranspose2d, groups 1), stride 2, padding 1, kernel 3
// (output_padding 1) or 4: the output is exactly twice the input. Fused epilogue: + bias,
// + residual, activation; output at a channel offset of a larger tensor.
// Host: host/ops/conv_transpose2d.cpp. Test: tests/ops/test_conv_transpose2d.cpp.
//
// Written as a gather, so no atomics: out(oy, ox) = Σ in(iy, ix)·w[ky][kx] over the taps with
// oy = 2·iy − 1 + ky and ox = 2·ix − 1 + kx. Only taps with ky ≡ oy + 1 (mod 2) contribute,
// so an output row's parity fixes its kernel rows and an output column's parity its columns.
// Work-item: one output row oy, one column parity px, TW output pixels of that parity
// (ox = 2·(mx0 + p) + px, p < TW, whose taps read TW consecutive input pixels) and one
// output channel block, kept as TW register accumulators of CB lanes.
// NDRange: (2 · ceil(in_w / TW), out_h, ceil(cout / CB)); dimension 0 interleaves the parity
// so neighbouring work-items write neighbouring pixels.
#ifndef TW
#define TW 4
#endif

#define STRIDE 2
#define PAD 1

// weight: [cout/CB][k][k][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond cin)
// bias:   [cout_pad] or NULL; residual: tensor of cout×out_h×out_w or NULL.
__kernel void conv_transpose2d(__global const FLT* in, int in_c, int in_h, int in_w,
                               __global const FLT* weight, __global const FLT* bias,
                               __global const FLT* residual, __global FLT* out, int out_c_offset,
                               int cout, int ksize, int act) {
  const int px = (int)(get_global_id(0) % STRIDE);
  const int mx0 = (int)(get_global_id(0) / STRIDE) * TW;
  const int oy = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  const int out_h = in_h * STRIDE, out_w = in_w * STRIDE;
  if (mx0 >= in_w || oy >= out_h || ob * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  const int cin_pad = in_blocks * CB;
  ACCV acc[TW];
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

  // (oy + PAD - ky) is even for these ky, so the division is exact (also when negative).
  for (int ky = (oy + PAD) % STRIDE; ky < ksize; ky += STRIDE) {
    const int iy = (oy + PAD - ky) / STRIDE;
    if (iy < 0 || iy >= in_h) continue;
    for (int kx = (px + PAD) % STRIDE; kx < ksize; kx += STRIDE) {
      const int dx = (px + PAD - kx) / STRIDE;  // input column of pixel p: mx0 + p + dx
      const size_t wbase = ((size_t)(ob * ksize + ky) * ksize + kx) * cin_pad;
      // Tiles clear of the row ends skip the per-pixel bounds checks (measured on PoCL here:
      // 1.5-2.5x at CB 8, 1.1x at CB 16).
      const bool interior = mx0 + dx >= 0 && mx0 + TW - 1 + dx < in_w;
      for (int ib = 0; ib < in_blocks; ++ib) {
        const size_t row = blockIndex(ib, iy, 0, in_h, in_w) * CB;
        const int lanes = min(CB, in_c - ib * CB);
        if (interior) {
          __global const FLT* src = in + row + (size_t)(mx0 + dx) * CB;
          for (int l = 0; l < lanes; ++l) {
            const ACCV wv = LOADV(weight, wbase + ib * CB + l);
            for (int p = 0; p < TW; ++p) acc[p] = fma((ACCV)(LOAD(src, p * CB + l)), wv, acc[p]);
          }
          continue;
        }
        for (int l = 0; l < lanes; ++l) {
          const ACCV wv = LOADV(weight, wbase + ib * CB + l);
          for (int p = 0; p < TW; ++p) {
            const int ix = mx0 + p + dx;
            const ACC v = (ix >= 0 && ix < in_w) ? LOAD(in, row + (size_t)ix * CB + l) : 0;
            acc[p] = fma((ACCV)(v), wv, acc[p]);
          }
        }
      }
    }
  }

  const ACCV b = bias ? LOADV(bias, ob) : (ACCV)(0);
  for (int p = 0; p < TW; ++p) {
    const int mx = mx0 + p;
    if (mx >= in_w) break;
    const int ox = mx * STRIDE + px;
    ACCV v = acc[p] + b;
    if (residual) v += LOADV(residual, blockIndex(ob, oy, ox, out_h, out_w));
    storeBlock(activate(v, act), out, ob, cout, out_c_offset, oy, ox, out_h, out_w);
  }
}

// Dense KSIZE×KSIZE convolution (1, 3, 5), stride STRIDE (1 or 2), zero padding KSIZE/2,
// with a fused epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT); output at a
// channel offset of a larger tensor. KSIZE, STRIDE, ACT, HAS_RESIDUAL and TW are build
// macros, so the tap loops unroll and the epilogue has no branch.
// Host: host/ops/conv2d.cpp. Test: tests/ops/test_conv2d.cpp.
//
// Work-item: one output channel block (CB channels) × TW consecutive output pixels of a
// row, kept as TW register accumulators of CB lanes (the reduction loop runs inside the
// work-item, every weight block load feeds TW multiply-adds).
// NDRange: (ceil(out_w / TW), out_h, ceil(cout / CB)).
#ifndef TW
#define TW 4
#endif
#if !defined(KSIZE) || !defined(STRIDE)
#error "KSIZE and STRIDE must be defined"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#define PAD (KSIZE / 2)

// weight: [cout/CB][k][k][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond cin):
//         rows (ob, ky, kx) of cin_pad blocks.
// bias:   [cout_pad]; residual: tensor of cout×out_h×out_w (read only with HAS_RESIDUAL).
__kernel void conv2d(TENSOR_IN(in), int in_c, WEIGHTS(weight), __global const FLT* bias,
                     TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || ob * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  const int cin_pad = in_blocks * CB;
  // Unrolled loops over private arrays keep them in registers (PoCL leaves a rolled loop's
  // array on the stack).
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

#pragma unroll
  for (int ky = 0; ky < KSIZE; ++ky) {
    const int iy = oy * STRIDE - PAD + ky;
    if (iy < 0 || iy >= in_h) continue;
#pragma unroll
    for (int kx = 0; kx < KSIZE; ++kx) {
      // Per pixel: a clamped source column and a 0/1 factor for the zero padding, so the
      // reduction below has no branch.
      int ix[TW];
      ACC inside[TW];
#pragma unroll
      for (int p = 0; p < TW; ++p) {
        const int x = (x0 + p) * STRIDE - PAD + kx;
        inside[p] = (x >= 0 && x < in_w) ? 1 : 0;
        ix[p] = clamp(x, 0, in_w - 1);
      }
      const int row = (ob * KSIZE + ky) * KSIZE + kx;
      for (int ib = 0; ib < in_blocks; ++ib) {
        BLOCK_REF v[TW];
#pragma unroll
        for (int p = 0; p < TW; ++p) v[p] = FETCH_BLOCK(in, ib, iy, ix[p]);
#pragma unroll
        for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of input and weight are zero
          const ACCV wv = LOAD_WEIGHT(weight, cin_pad, row, ib * CB + l);
#pragma unroll
          for (int p = 0; p < TW; ++p)
            acc[p] = MADV((ACCV)(FETCHED_LANE(v[p], l) * inside[p]), wv, acc[p]);
        }
      }
    }
  }

  const ACCV b = LOADV(bias, ob);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACCV v = RNDV(acc[p] + b);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, ob, oy, ox));
#endif
    storeBlock(activate(v), TENSOR(out), ob, cout, out_c_offset, oy, ox);
  }
}

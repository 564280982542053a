// The first two layers of an inverted-residual block in one launch: the 1×1 expansion
// (cin → hidden channels, + bias, EXPAND_ACT) and the depthwise 3×3 conv (stride STRIDE,
// zero padding 1) that consumes it, with the depthwise conv's epilogue: + bias, + residual
// (HAS_RESIDUAL), activation (ACT); output at a channel offset of a larger tensor.
// The expanded tensor (hidden channels at the input's resolution, the block's largest) is
// never written: each work-item recomputes the expanded pixels its windows cover.
// Host: host/ops/expand_depthwise.cpp. Test: tests/ops/test_expand_depthwise.cpp.
//
// Work-item: one hidden channel block (CB lanes) × TW consecutive output pixels of a row.
// Per window row, the SPAN input columns under the tile's windows are expanded together
// (cin-deep reductions, SPAN register accumulators, rounded to the storage precision as a
// stored tensor would be) and each feeds the taps of the outputs whose window holds it, in
// the order of
// cl_kernels/depthwise_conv.cl, so the result equals the two separate launches bit for bit
// where the storage rounds as ROUND_TO_STORAGE does. Expanded pixels outside the input are
// the depthwise conv's zero padding.
// Recomputed expansions per output pixel: 3·SPAN / TW with SPAN = (TW − 1)·STRIDE + 3,
// against STRIDE² when the expanded tensor is stored: 1.7× at stride 2, 4.5× at stride 1
// (TW 4), which is why the host fuses by layer (docs/fusion.md).
// NDRange: (ceil(out_w / TW), out_h, ceil(hidden / CB)).
#ifndef TW
#define TW 4
#endif
#ifndef STRIDE
#error "STRIDE must be defined"
#endif
#ifndef EXPAND_ACT
#error "EXPAND_ACT must be defined"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#define SPAN ((TW - 1) * STRIDE + 3)

// expand_weight: [hidden/CB][cin_pad][CB] (ops::packPointwiseWeight with one block per
//                group): rows (hidden block) of cin_pad blocks; expand_bias: [hidden_pad];
// dw_weight:     [hidden/CB][3][3][CB]: rows of 9 blocks; dw_bias: [hidden_pad];
// residual:      tensor of hidden×out_h×out_w (read only with HAS_RESIDUAL).
__kernel void expand_depthwise(TENSOR_IN(in), int in_c, WEIGHTS(expand_weight),
                               __global const FLT* expand_bias, WEIGHTS(dw_weight),
                               __global const FLT* dw_bias, TENSOR_IN(residual), TENSOR_OUT(out),
                               int out_c_offset, int hidden) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= out_w || oy >= out_h || b * CB >= hidden) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  const int expand_row = in_blocks * CB;  // blocks per hidden block's row of weights
  const ACCV eb = LOADV(expand_bias, b);
  const int ix0 = x0 * STRIDE - 1;  // leftmost input column of the tile's windows
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

#pragma unroll 1
  for (int ky = 0; ky < 3; ++ky) {
    // Rolled: each row's body is CB·SPAN multiply-adds already, and w[], e[], cx[] are
    // indexed by the unrolled kx, j, p only (compile time: see cl_kernels/conv2d.cl).
    const int iy = oy * STRIDE - 1 + ky;
    if (iy < 0 || iy >= in_h) continue;
    ACCV w[3];
#pragma unroll
    for (int kx = 0; kx < 3; ++kx) w[kx] = LOAD_WEIGHT(dw_weight, 9, b, ky * 3 + kx);
    // The row's SPAN expanded pixels side by side, so each weight block feeds SPAN
    // multiply-adds. Columns outside the row read a clamped neighbour; their results are
    // replaced by the zero padding below, so the loop needs no branch.
    ACCV e[SPAN];
    int cx[SPAN];
#pragma unroll
    for (int j = 0; j < SPAN; ++j) {
      e[j] = (ACCV)(0);
      cx[j] = clamp(ix0 + j, 0, in_w - 1);
    }
    for (int ib = 0; ib < in_blocks; ++ib) {
      BLOCK_REF v[SPAN];
#pragma unroll
      for (int j = 0; j < SPAN; ++j) v[j] = FETCH_BLOCK(in, ib, iy, cx[j]);
#pragma unroll
      for (int l = 0; l < CB; ++l) {  // padding lanes of input and weight are zero
        const ACCV wv = LOAD_WEIGHT(expand_weight, expand_row, b, ib * CB + l);
#pragma unroll
        for (int j = 0; j < SPAN; ++j) e[j] = MADV((ACCV)(FETCHED_LANE(v[j], l)), wv, e[j]);
      }
    }
#pragma unroll
    for (int j = 0; j < SPAN; ++j) {
      const bool inside = ix0 + j >= 0 && ix0 + j < in_w;
      const ACCV ej =
          inside ? ROUND_TO_STORAGE(activateAs(RNDV(e[j] + eb), EXPAND_ACT)) : (ACCV)(0);
#pragma unroll
      for (int p = 0; p < TW; ++p) {
        const int kx = j - p * STRIDE;  // constant after unrolling
        if (kx >= 0 && kx < 3) acc[p] = MADV(ej, w[kx], acc[p]);
      }
    }
  }

  const ACCV bv = LOADV(dw_bias, b);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACCV v = RNDV(acc[p] + bv);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, b, oy, ox));
#endif
    storeBlock(activate(v), TENSOR(out), b, hidden, out_c_offset, oy, ox);
  }
}

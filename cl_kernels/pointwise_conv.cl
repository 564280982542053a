// Pointwise (1×1, stride 1) convolution, where most of the network's MACs go, with a fused
// epilogue: + bias, + residual, activation; output at a channel offset of a larger tensor.
// Host: host/ops/pointwise_conv.cpp. Test: tests/ops/test_pointwise_conv.cpp.
//
// A 1×1 conv is the matrix product out[cout][H·W] = W[cout][cin] · in[cin][H·W], so pixels
// are one flattened H·W dimension and a tile may cross rows.
// Work-item: OB output channel blocks × TW consecutive pixels, OB·TW register accumulators of
// CB lanes. Per input channel: TW broadcast input values and OB weight blocks feed OB·TW FMAs.
// NDRange: (ceil(H·W / TW), ceil(ceil(cout / CB) / OB)). TW and OB are build macros that the
// host picks (ops::PointwiseTile), so they can be tuned per device.
#ifndef TW
#define TW 4
#endif
#ifndef OB
#define OB 2
#endif

// weight: [groups][cin_pad][OB][CB], groups = ceil(ceil(cout / CB) / OB), cin_pad = cin rounded
//         up to CB; zeros beyond cin and cout, so a group's blocks lie side by side per channel.
// bias:   [cout_pad] or NULL; residual: tensor of cout×H×W or NULL.
__kernel void pointwise_conv(__global const FLT* in, int in_c, int hw, __global const FLT* weight,
                             __global const FLT* bias, __global const FLT* residual,
                             __global FLT* out, int out_c_offset, int cout, int act) {
  const int p0 = (int)get_global_id(0) * TW;
  const size_t group = get_global_id(1);
  const int ob0 = (int)group * OB;
  if (p0 >= hw || ob0 * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  // One pointer per pixel, stepped block by block, so every load is pointer + constant.
  // Pixels past the end re-read the last pixel, so the inner loop needs no branch; their
  // results are never stored.
  const __global FLT* src[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) src[p] = in + (size_t)min(p0 + p, hw - 1) * CB;
  const size_t block_step = (size_t)hw * CB;

  ACCV acc[OB][TW];
#pragma unroll
  for (int o = 0; o < OB; ++o)
#pragma unroll
    for (int p = 0; p < TW; ++p) acc[o][p] = (ACCV)(0);

  const __global FLT* w = weight + group * in_blocks * CB * OB * CB;
  for (int ib = 0; ib < in_blocks; ++ib, w += CB * OB * CB) {
#if FLT_IS_HALF
    // fp16: convert each pixel's block with one vector load instead of lane by lane.
    ACC lanes[TW][CB];
#pragma unroll
    for (int p = 0; p < TW; ++p) BANET_CAT(vstore, CB)(LOADV(src[p], 0), 0, lanes[p]);
#endif
#pragma unroll
    for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of input and weight are zero
      ACC v[TW];
#if FLT_IS_HALF
#pragma unroll
      for (int p = 0; p < TW; ++p) v[p] = lanes[p][l];
#else
#pragma unroll
      for (int p = 0; p < TW; ++p) v[p] = LOAD(src[p], l);  // a broadcast load on CPUs
#endif
#pragma unroll
      for (int o = 0; o < OB; ++o) {
        const ACCV wv = LOADV(w, l * OB + o);
#pragma unroll
        for (int p = 0; p < TW; ++p) acc[o][p] = fma((ACCV)(v[p]), wv, acc[o][p]);
      }
    }
#pragma unroll
    for (int p = 0; p < TW; ++p) src[p] += block_step;
  }

#pragma unroll
  for (int o = 0; o < OB; ++o) {
    const int ob = ob0 + o;
    if (ob * CB >= cout) break;
    const ACCV b = bias ? LOADV(bias, ob) : (ACCV)(0);
#pragma unroll
    for (int p = 0; p < TW; ++p) {
      const int px = p0 + p;
      if (px >= hw) break;
      ACCV v = acc[o][p] + b;
      if (residual) v += LOADV(residual, (size_t)ob * hw + px);
      // The flattened pixel px is (y, x) = (0, px) of a 1×(H·W) image.
      storeBlock(activate(v, act), out, ob, cout, out_c_offset, 0, px, 1, hw);
    }
  }
}

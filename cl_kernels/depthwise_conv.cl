// Depthwise 3×3 convolution (groups = channels), stride STRIDE (1 or 2), zero padding 1,
// with a fused epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT); output at a
// channel offset of a larger tensor.
// Host: host/ops/depthwise_conv.cpp. Test: tests/ops/test_depthwise_conv.cpp. The second
// kernel below, depthwise_project, is the conv fused with the 1×1 projection after it.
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

// The TW depthwise sums (before the bias) of block b at output row oy, columns x0..x0+TW-1,
// into d: the 9 taps row by row, each one block read and one multiply-add. Tiles whose
// windows lie inside the row skip the x checks. Shared by both kernels, so the fused one adds
// in the same order.
BANET_INLINE void depthwiseTile(TENSOR_IN(in), WEIGHTS(weight), int b, int oy, int x0, ACCV* d) {
  const int ix0 = x0 * STRIDE - 1;  // leftmost input column of the tile's windows
  const bool interior = ix0 >= 0 && (x0 + TW - 1) * STRIDE + 1 < in_w;
#pragma unroll
  for (int p = 0; p < TW; ++p) d[p] = (ACCV)(0);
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
          d[p] = MADV(READ_BLOCK(in, b, iy, ix0 + p * STRIDE + kx), w[kx], d[p]);
    } else {
#pragma unroll
      for (int p = 0; p < TW; ++p)
#pragma unroll
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = ix0 + p * STRIDE + kx;
          if (ix >= 0 && ix < in_w) d[p] = MADV(READ_BLOCK(in, b, iy, ix), w[kx], d[p]);
        }
    }
  }
}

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

  ACCV acc[TW];
  depthwiseTile(TENSOR(in), weight, b, oy, x0, acc);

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

// ---- depthwise_project ---------------------------------------------------------------
// The last two layers of an inverted-residual block in one launch: the depthwise 3×3 conv
// (hidden channels, stride STRIDE, zero padding 1, + bias, DW_ACT) and the 1×1 projection
// that consumes it (hidden → cout, + bias, + residual (HAS_RESIDUAL), activation ACT);
// output at a channel offset of a larger tensor. The depthwise output (hidden channels, the
// block's largest tensor after the expansion) is never written.
// Host: host/ops/depthwise_project.cpp. Test: tests/ops/test_depthwise_project.cpp.
// Built where the host defines HIDDEN_BLOCKS (with OB, DW_ACT, LOCAL_TILES).
//
// Work-group: LOCAL_TILES work-items side by side in a row, each TW output pixels × OB
// projection output blocks (OB·TW register accumulators). Two phases:
//  1. hidden block by hidden block, each work-item computes its TW depthwise pixels as
//     cl_kernels/depthwise_conv.cl does (same taps, same order; + bias, DW_ACT, rounded to
//     the storage precision as the stored tensor would be) into the group's local tile;
//  2. it feeds each lane of its own pixels' depthwise values to OB·TW multiply-adds, in the
//     order of cl_kernels/pointwise_conv.cl (STORED_LANE_LOOP).
// A work-item reads back only what it wrote: the barrier after each hidden block is there
// for the order, not for sharing. PoCL runs a group's work-items one after another between
// barriers, so the group reads one hidden plane's three window rows at a time, as the
// depthwise kernel does; one work-item walking every plane in turn (no barrier) made the
// window rows cache misses and measured 1.5x the two launches' time (docs/fusion.md).
// The result equals the two separate launches bit for bit where the storage rounds as
// ROUND_TO_STORAGE does. Groups of different output blocks would each recompute the
// depthwise conv, so the host fuses where one group holds the projection
// (ops::depthwiseProjectPays). Work-items past the row's end take part in the barriers and
// store nothing.
// NDRange: (ceil(out_w / TW) rounded up to LOCAL_TILES, out_h, ceil(ceil(cout / CB) / OB)),
// local (LOCAL_TILES, 1, 1): the attribute makes the runtime keep it (launch_size.h).
#ifdef HIDDEN_BLOCKS
#ifndef OB
#define OB 2
#endif
#ifndef DW_ACT
#error "DW_ACT must be defined"
#endif
#ifndef LOCAL_TILES
#error "LOCAL_TILES (the local tile's work-items) must be defined"
#endif
#define TILE_PIXELS (LOCAL_TILES * TW)

// dw_weight: [hidden/CB][3][3][CB] (ops::packDepthwiseWeight): rows of 9 blocks;
// dw_bias:   [hidden_pad];
// pw_weight: [groups][hidden_pad][OB][CB] (ops::packPointwiseWeight): rows (group) of
//            hidden_pad·OB blocks; pw_bias: [cout_pad];
// residual:  tensor of cout×out_h×out_w (read only with HAS_RESIDUAL).
__kernel __attribute__((reqd_work_group_size(LOCAL_TILES, 1, 1))) void depthwise_project(
    TENSOR_IN(in), WEIGHTS(dw_weight), __global const FLT* dw_bias, WEIGHTS(pw_weight),
    __global const FLT* pw_bias, TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout) {
  const int lx = (int)get_local_id(0);
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  const int group = (int)get_global_id(2);
  const int ob0 = group * OB;
  // The depthwise outputs of the group's pixels, hidden block by block: [HIDDEN_BLOCKS]
  // [TILE_PIXELS][CB]. The host sizes it within the device's local memory.
  __local ACC dw_tile[HIDDEN_BLOCKS * TILE_PIXELS * CB];

  // Phase 1. Pixels past the row are computed from clamped columns, never stored.
  for (int hb = 0; hb < HIDDEN_BLOCKS; ++hb) {
    ACCV d[TW];
    depthwiseTile(TENSOR(in), dw_weight, hb, oy, x0, d);
    const ACCV dwb = LOADV(dw_bias, hb);
#pragma unroll
    for (int p = 0; p < TW; ++p) BANET_CAT(vstore, CB)
    (ROUND_TO_STORAGE(activateAs(RNDV(d[p] + dwb), DW_ACT)), hb * TILE_PIXELS + lx * TW + p,
     dw_tile);
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  if (x0 >= out_w || oy >= out_h || ob0 * CB >= cout) return;  // after the last barrier

  // Phase 2.
  const int row_blocks = HIDDEN_BLOCKS * CB * OB;  // a row: one group's projection weights
  ACCV acc[OB][TW];
#pragma unroll
  for (int o = 0; o < OB; ++o)
#pragma unroll
    for (int p = 0; p < TW; ++p) acc[o][p] = (ACCV)(0);
  for (int hb = 0; hb < HIDDEN_BLOCKS; ++hb) {
    __local const ACC* lanes = dw_tile + (hb * TILE_PIXELS + lx * TW) * CB;
    STORED_LANE_LOOP
    for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of the depthwise output are zero
#pragma unroll
      for (int o = 0; o < OB; ++o) {
        const ACCV wv = LOAD_WEIGHT(pw_weight, row_blocks, group, (hb * CB + l) * OB + o);
#pragma unroll
        for (int p = 0; p < TW; ++p) acc[o][p] = MADV((ACCV)(lanes[p * CB + l]), wv, acc[o][p]);
      }
    }
  }

#pragma unroll
  for (int o = 0; o < OB; ++o) {
    const int ob = ob0 + o;
    if (ob * CB >= cout) break;
    const ACCV b = LOADV(pw_bias, ob);
#pragma unroll
    for (int p = 0; p < TW; ++p) {
      const int ox = x0 + p;
      if (ox >= out_w) break;
      ACCV v = RNDV(acc[o][p] + b);
#if HAS_RESIDUAL
      v = RNDV(v + READ_BLOCK(residual, ob, oy, ox));
#endif
      storeBlock(activate(v), TENSOR(out), ob, cout, out_c_offset, oy, ox);
    }
  }
}
#endif  // HIDDEN_BLOCKS

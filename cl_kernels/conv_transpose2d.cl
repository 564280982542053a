// Transposed convolution (PyTorch ConvTranspose2d / ConvTranspose3d, groups 1), stride 2,
// padding 1, kernel KSIZE 3 (output_padding 1) or 4: the output is exactly twice the input.
// Fused epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT); output at a channel
// offset of a larger tensor.
// Host: host/ops/conv_transpose2d.cpp, host/ops/conv_transpose3d.cpp (SLICES 1).
// Tests: tests/ops/test_conv_transpose2d.cpp, tests/ops/test_conv_transpose3d.cpp.
//
// SLICES 1: the tensors are volumes (host/tensor/volume.h: in_d / out_d slices of D·H rows)
// and the taps run in depth as in height (KSIZE in all three); 0: planes, depths 1.
//
// Written as a gather, so no atomics: out(oy, ox) = Σ in(iy, ix)·w[ky][kx] over the taps with
// oy = 2·iy − 1 + ky and ox = 2·ix − 1 + kx. Only taps with ky ≡ oy + 1 (mod 2) contribute,
// so an output row's parity fixes its kernel rows and an output column's parity its columns.
// Work-item: one output row oy, one column parity px, TW output pixels of that parity
// (ox = 2·(mx0 + p) + px, p < TW, whose taps read TW consecutive input pixels) and one
// output channel block, kept as TW register accumulators of CB lanes.
// NDRange: (2 · ceil(in_w / TW), out_h, ceil(cout / CB)); dimension 0 interleaves the parity
// so neighbouring work-items write neighbouring pixels.
//
// OUT_DEPTH_LANES 1 (with SLICES; cout 1, BANet-3D's upconv3): the output is a one-channel
// volume, held as its D slices in the channel lanes (host/tensor/volume.h: a D×H×W tensor).
// A work-item then computes a block of CB output depths (lane l: depth ob·CB + l) of one row
// y for TW pixels, one pixel at a time: acc[l] gathers the input blocks times the weight
// blocks over the input channels in their lanes, and lane l of the result is the sum of
// acc[l]'s lanes. Every lane is a useful output (a cout-block of one channel would use one).
// The weights are then [tap][cin_pad] (rows of the taps, the input channels in the lanes).
// NDRange: (2 · ceil(in_w / TW), out_h (one slice's rows), ceil(out_d / CB)).
#ifndef TW
#define TW 4
#endif
#ifndef KSIZE
#error "KSIZE must be defined"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#ifndef SLICES
#define SLICES 0
#endif
#ifndef OUT_DEPTH_LANES
#define OUT_DEPTH_LANES 0
#endif
#if OUT_DEPTH_LANES && !SLICES
#error "a one-channel volume output needs SLICES"
#endif
#if SLICES
#define TAPS_D KSIZE  // taps in depth
#else
#define TAPS_D 1
#endif

#define STRIDE 2
#define PAD 1

// weight: [cout/CB][(kd)][ky][kx][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond
//         cin): rows (ob, (kd,) ky, kx) of cin_pad blocks.
// bias:   [cout_pad]; residual: tensor of the output's shape (read only with HAS_RESIDUAL).
#if OUT_DEPTH_LANES
// weight: [tap (kd, ky, kx)][cin_pad] as rows of cin_pad / CB blocks; bias: [1, zeros].
__kernel void conv_transpose2d(TENSOR_IN(in), int in_c, int in_d, WEIGHTS(weight),
                               __global const FLT* bias, TENSOR_IN(residual), TENSOR_OUT(out),
                               int out_c_offset, int cout, int out_d) {
  const int px = (int)(get_global_id(0) % STRIDE);
  const int mx0 = (int)(get_global_id(0) / STRIDE) * TW;
  const int oy = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  if (mx0 >= in_w || oy >= out_h || ob * CB >= out_d) return;
  const int in_sh = in_h / in_d;  // rows of one input slice
  const int in_blocks = (in_c + CB - 1) / CB;
  const ACCV b = (ACCV)(LOAD(bias, 0));

  for (int p = 0; p < TW && mx0 + p < in_w; ++p) {
    const int mx = mx0 + p;
    ACCV acc[CB];
#pragma unroll
    for (int l = 0; l < CB; ++l) {
      acc[l] = (ACCV)(0);
      const int od = ob * CB + l;  // past out_d: computed, then zeroed by keepLanes
      for (int kd = (od + PAD) % STRIDE; kd < KSIZE; kd += STRIDE) {
        const int id = (od + PAD - kd) / STRIDE;
        if (id < 0 || id >= in_d) continue;
        for (int ky = (oy + PAD) % STRIDE; ky < KSIZE; ky += STRIDE) {
          const int iy = (oy + PAD - ky) / STRIDE;
          if (iy < 0 || iy >= in_sh) continue;
          const int in_row = id * in_sh + iy;
          for (int kx = (px + PAD) % STRIDE; kx < KSIZE; kx += STRIDE) {
            const int ix = mx + (px + PAD - kx) / STRIDE;
            if (ix < 0 || ix >= in_w) continue;
            const int tap = (kd * KSIZE + ky) * KSIZE + kx;
            for (int ib = 0; ib < in_blocks; ++ib)
              acc[l] = MADV(READ_BLOCK(in, ib, in_row, ix), LOAD_WEIGHT(weight, in_blocks, tap, ib),
                            acc[l]);
          }
        }
      }
    }
    const int ox = mx * STRIDE + px;
    // Lane l: the sum of acc[l]'s lanes, one lane at a time (a pairwise tree as the
    // correlation's sumEachVector crashes Oclgrind's --uninitialized run here).
    ACCV sums = (ACCV)(0);
#pragma unroll
    for (int l = 0; l < CB; ++l) {
      ACC s = 0;
#pragma unroll
      for (int k = 0; k < CB; ++k) s += laneOf(acc[l], k);
      sums = select(sums, (ACCV)(s), LANE_IDS == (ACCV)(l));
    }
    ACCV v = RNDV(sums + b);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, ob, oy, ox));
#endif
    WRITE_BLOCK(out, ob, oy, ox, keepLanes(activate(v), out_d - ob * CB));
  }
}
#else
__kernel void conv_transpose2d(TENSOR_IN(in), int in_c, int in_d, WEIGHTS(weight),
                               __global const FLT* bias, TENSOR_IN(residual), TENSOR_OUT(out),
                               int out_c_offset, int cout, int out_d) {
  const int px = (int)(get_global_id(0) % STRIDE);
  const int mx0 = (int)(get_global_id(0) / STRIDE) * TW;
  const int row = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  if (mx0 >= in_w || row >= out_h || ob * CB >= cout) return;
#if SLICES
  const int in_sh = in_h / in_d;     // rows of one input slice
  const int out_sh = out_h / out_d;  // rows of one output slice
  const int od = row / out_sh;
  const int oy = row - od * out_sh;
#else
  const int in_sh = in_h;
  const int oy = row;
#endif

  const int in_blocks = (in_c + CB - 1) / CB;
  const int cin_pad = in_blocks * CB;
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

#if SLICES
  const int kd_first = (od + PAD) % STRIDE;
#else
  const int kd_first = 0;
#endif
  // (oy + PAD - ky) is even for these ky, so the division is exact (also when negative);
  // the same in depth for kd (a plane: one pass, kd = 0, slice 0).
  for (int kd = kd_first; kd < TAPS_D; kd += STRIDE) {
#if SLICES
    const int id = (od + PAD - kd) / STRIDE;
    if (id < 0 || id >= in_d) continue;
#else
    const int id = 0;
#endif
    for (int ky = (oy + PAD) % STRIDE; ky < KSIZE; ky += STRIDE) {
      const int iy = (oy + PAD - ky) / STRIDE;
      if (iy < 0 || iy >= in_sh) continue;
      const int in_row = id * in_sh + iy;
      for (int kx = (px + PAD) % STRIDE; kx < KSIZE; kx += STRIDE) {
        const int dx = (px + PAD - kx) / STRIDE;  // input column of pixel p: mx0 + p + dx
        const int wrow = ((ob * TAPS_D + kd) * KSIZE + ky) * KSIZE + kx;
        // Per pixel: a clamped source column and a 0/1 factor for the columns past the row
        // ends, so the reduction below has no branch.
        int ix[TW];
        ACC inside[TW];
#pragma unroll
        for (int p = 0; p < TW; ++p) {
          const int x = mx0 + p + dx;
          inside[p] = (x >= 0 && x < in_w) ? 1 : 0;
          ix[p] = clamp(x, 0, in_w - 1);
        }
        for (int ib = 0; ib < in_blocks; ++ib) {
          BLOCK_REF v[TW];
#pragma unroll
          for (int p = 0; p < TW; ++p) v[p] = FETCH_BLOCK(in, ib, in_row, ix[p]);
#pragma unroll
          for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of input and weight are zero
            const ACCV wv = LOAD_WEIGHT(weight, cin_pad, wrow, ib * CB + l);
#pragma unroll
            for (int p = 0; p < TW; ++p)
              acc[p] = MADV((ACCV)(FETCHED_LANE(v[p], l) * inside[p]), wv, acc[p]);
          }
        }
      }
    }
  }

  const ACCV b = LOADV(bias, ob);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int mx = mx0 + p;
    if (mx >= in_w) break;
    const int ox = mx * STRIDE + px;
    ACCV v = RNDV(acc[p] + b);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, ob, row, ox));
#endif
    storeBlock(activate(v), TENSOR(out), ob, cout, out_c_offset, row, ox);
  }
}
#endif

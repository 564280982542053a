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

// Per pixel p < TW: the input column first + p clamped into the row, and a 0/1 factor for
// the columns past its ends, so the reductions have no branch.
BANET_INLINE void tapColumns(int first, int w, int ix[TW], ACC inside[TW]) {
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int x = first + p;
    inside[p] = (x >= 0 && x < w) ? 1 : 0;
    ix[p] = clamp(x, 0, w - 1);
  }
}

// weight: [cout/CB][(kd)][ky][kx][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond
//         cin): rows (ob, (kd,) ky, kx) of cin_pad blocks.
// bias:   [cout_pad]; residual: tensor of the output's shape (read only with HAS_RESIDUAL).
#if CONTEXT_UPSAMPLE
// CONTEXT_UPSAMPLE 1 (planes, k4): BANet's upsampling head, the transposed conv to the 9
// logits (spx.0) fused with the context upsampling that consumes them
// (cl_kernels/context_upsample.cl), so the 9-channel full-resolution tensor never goes to
// memory. A work-item computes the logits of TW output pixels of one row and column parity
// as above, all LOGIT_BLOCKS output blocks at once, then per pixel: each logit rounded as a
// store to the storage precision would round it (ROUND_TO_STORAGE), and from there in fp32
// as context_upsample.cl (capped at ±LOGIT_CAP, max-subtracted softmax, the 3×3 coarse
// neighbourhood of (oy/4, ox/4) with zeros outside, times 4), so it gives the unfused pair's
// numbers. OUT_CB: the output's block (a narrow tensor's 4 lanes, or CB).
// Host: host/ops/deconv_context_upsample.cpp. Test: tests/ops/test_deconv_context_upsample.cpp.
// weight, bias: as the plane kernel's below (cout 9); disparity: 1×(out_h/4)×(out_w/4).
// NDRange: (2 · ceil(in_w / TW), out_h).
#define UP_TAPS 9
#define UP_FACTOR 4
#define LOGIT_CAP 65504.0f
#define LOGIT_BLOCKS ((UP_TAPS + CB - 1) / CB)
#if TW > 8 || TW % 2
#error "the head's softmax takes the TW pixels (an even number) as lanes of a float8"
#endif
#ifndef OUT_CB
#define OUT_CB CB
#endif
#if KSIZE != 4 || SLICES || OUT_DEPTH_LANES || (OUT_CB != CB && STORAGE_IMAGE)
#error "the upsampling head is a k4 transposed conv of planes, a narrow output a buffer"
#endif
__kernel void conv_transpose2d_context_upsample(TENSOR_IN(in), int in_c, WEIGHTS(weight),
                                                __global const FLT* bias, TENSOR_IN(disparity),
                                                TENSOR_OUT(out)) {
  const int px = (int)(get_global_id(0) % STRIDE);
  const int mx0 = (int)(get_global_id(0) / STRIDE) * TW;
  const int oy = (int)get_global_id(1);
  if (mx0 >= in_w || oy >= out_h) return;
  const int in_blocks = (in_c + CB - 1) / CB;
  const int cin_pad = in_blocks * CB;
  ACCV acc[LOGIT_BLOCKS][TW];
#pragma unroll
  for (int ob = 0; ob < LOGIT_BLOCKS; ++ob)
#pragma unroll
    for (int p = 0; p < TW; ++p) acc[ob][p] = (ACCV)(0);

  for (int ky = (oy + PAD) % STRIDE; ky < KSIZE; ky += STRIDE) {
    const int iy = (oy + PAD - ky) / STRIDE;
    if (iy < 0 || iy >= in_h) continue;
    for (int kx = (px + PAD) % STRIDE; kx < KSIZE; kx += STRIDE) {
      const int dx = (px + PAD - kx) / STRIDE;  // input column of pixel p: mx0 + p + dx
      int ix[TW];
      ACC inside[TW];
      tapColumns(mx0 + dx, in_w, ix, inside);
// All lanes: padding lanes of input and weight are zero.
#define LOGIT_BLOCKS_OF(MASK)                                                                      \
  for (int ib = 0; ib < in_blocks; ++ib) {                                                         \
    BLOCK_REF v[TW];                                                                               \
    _Pragma("unroll") for (int p = 0; p < TW; ++p) v[p] = FETCH_BLOCK(in, ib, iy, ix[p]);          \
    _Pragma("unroll") for (int l = 0; l < CB; ++l) {                                               \
      _Pragma("unroll") for (int ob = 0; ob < LOGIT_BLOCKS; ++ob) {                                \
        const ACCV wv = LOAD_WEIGHT(weight, cin_pad, (ob * KSIZE + ky) * KSIZE + kx, ib * CB + l); \
        _Pragma("unroll") for (int p = 0; p < TW; ++p) acc[ob][p] =                                \
            MADV((ACCV)(MASK(FETCHED_LANE(v[p], l), p)), wv, acc[ob][p]);                          \
      }                                                                                            \
    }                                                                                              \
  }
      TAP_LOOP(LOGIT_BLOCKS_OF)
#undef LOGIT_BLOCKS_OF
    }
  }

  // The softmax and the mix for the TW pixels at once, lane p of a float8 for pixel p (the
  // lanes past TW zero), so each exp serves TW pixels. context_upsample.cl takes 8 pixels
  // in a float8 too: the same vector exp, lane by lane the same bits (a float2 or scalar
  // exp may round otherwise in its last place).
  const int coarse_h = disparity_h, coarse_w = disparity_w;
  const int cy = oy / UP_FACTOR;
  // Pixel p lies in coarse column (mx0 + p) / 2 (ox / 4; mx0 is even): the TW pixels share
  // a 3 × (TW/2 + 2) patch of the coarse map, read once (zeros outside the map).
#define PATCH_W (TW / 2 + 2)
  float patch[3][PATCH_W];
  const int c0 = mx0 / 2 - 1;
#pragma unroll
  for (int r = 0; r < 3; ++r)
#pragma unroll
    for (int c = 0; c < PATCH_W; ++c) {
      const int y = cy + r - 1, x = c0 + c;
      const bool inside_map = y >= 0 && y < coarse_h && x >= 0 && x < coarse_w;
      patch[r][c] = inside_map ? READ_CHANNEL_F32(disparity, 0, clamp(y, 0, coarse_h - 1),
                                                  clamp(x, 0, coarse_w - 1))
                               : 0.0f;
    }
  float logit[UP_TAPS][8], coarse[UP_TAPS][8];
#pragma unroll
  for (int k = 0; k < UP_TAPS; ++k)
#pragma unroll
    for (int p = TW; p < 8; ++p) logit[k][p] = coarse[k][p] = 0.0f;
#pragma unroll
  for (int p = 0; p < TW; ++p) {
#pragma unroll
    for (int ob = 0; ob < LOGIT_BLOCKS; ++ob) {
      const ACCV stored = ROUND_TO_STORAGE(RNDV(acc[ob][p] + LOADV(bias, ob)));
#pragma unroll
      for (int l = 0; l < CB; ++l)
        if (ob * CB + l < UP_TAPS)
          logit[ob * CB + l][p] = clamp((float)laneOf(stored, l), -LOGIT_CAP, LOGIT_CAP);
    }
#pragma unroll
    for (int k = 0; k < UP_TAPS; ++k) coarse[k][p] = patch[k / 3][p / 2 + k % 3];
  }
  float8 lmax = (float8)(-INFINITY);
#pragma unroll
  for (int k = 0; k < UP_TAPS; ++k) lmax = fmax(lmax, vload8(0, logit[k]));
  float8 sum = (float8)(0), weighted = (float8)(0);
#pragma unroll
  for (int k = 0; k < UP_TAPS; ++k) {
    const float8 e = exp(vload8(0, logit[k]) - lmax);
    sum += e;
    weighted = MAD_F32(e, vload8(0, coarse[k]), weighted);
  }
  float disp[8];
  vstore8((float8)(UP_FACTOR)*weighted / sum, 0, disp);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int mx = mx0 + p;
    if (mx >= in_w) break;
    WRITE_CHANNEL0_CB_F32(out, OUT_CB, oy, mx * STRIDE + px, disp[p]);
  }
}
#elif OUT_DEPTH_LANES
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
        int ix[TW];
        ACC inside[TW];
        tapColumns(mx0 + dx, in_w, ix, inside);
        TAP_LOOP(TAP_BLOCKS)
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

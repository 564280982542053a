// Dense convolution, KSIZE×KSIZE (1, 3, 5) in the plane and KSIZE_D (1, or KSIZE for a
// volume) in depth, stride STRIDE (1 or 2) in every dimension, zero padding KSIZE/2 and
// KSIZE_D/2, with a fused epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT);
// output at a channel offset of a larger tensor. KSIZE, KSIZE_D, STRIDE, ACT, HAS_RESIDUAL
// and TW are build macros, so the tap loops unroll and the epilogue has no branch.
// Host: host/ops/conv2d.cpp (KSIZE_D 1), host/ops/conv3d.cpp (BANet-3D's 3-D convs).
// Tests: tests/ops/test_conv2d.cpp, tests/ops/test_conv3d.cpp.
//
// A volume (host/tensor/volume.h) is a tensor of D·H rows: slice d of one whose slices are
// H rows is rows d·H .. d·H + H − 1; `in_d` / `out_d` are the depths (1 for a plane).
// SLICES 1 maps rows to (slice, row) for the taps in depth and strides; 0 (planes, and a
// volume's 1×1×1 stride-1 conv) takes every row as a row of its own.
// IN_DEPTH_LANES 1 (with SLICES): the input is a one-channel volume, held as its D slices in
// the channel lanes (host/tensor/volume.h: a D×H×W tensor), so tap (kd, ky, kx) reads one
// value, channel id of row iy, and multiplies the weight block of input lane 0.
// Work-item: one output channel block (CB channels) × TW consecutive output pixels of a
// row of one slice, kept as TW register accumulators of CB lanes (the reduction loop runs
// inside the work-item, every weight block load feeds TW multiply-adds).
// NDRange: (ceil(out_w / TW), out_h (all slices' rows), ceil(cout / CB)).
#ifndef TW
#define TW 4
#endif
#if !defined(KSIZE) || !defined(STRIDE)
#error "KSIZE and STRIDE must be defined"
#endif
#ifndef KSIZE_D
#define KSIZE_D 1
#endif
#ifndef SLICES
#define SLICES 0
#endif
#if !SLICES && KSIZE_D != 1
#error "taps in depth need SLICES"
#endif
#ifndef IN_DEPTH_LANES
#define IN_DEPTH_LANES 0
#endif
#if IN_DEPTH_LANES && !SLICES
#error "a one-channel volume input needs SLICES"
#endif
// IN_CB: the input's channel block, CB unless the input is a narrow tensor (buffers, at
// most 4 channels in blocks of 4 lanes: host/runtime/kernel_config.h, narrowLayout), as
// the stems read the 3-channel images: then each tap reads 4 lanes, not CB.
#ifndef IN_CB
#define IN_CB CB
#endif
#if IN_CB != CB && (STORAGE_IMAGE || IN_DEPTH_LANES)
#error "a narrow input is a buffer plane"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#define PAD (KSIZE / 2)
#define PAD_D (KSIZE_D / 2)

// Tap column kx of TW output pixels from x0: per pixel a source column clamped into the row
// and a 0/1 factor for the zero padding, so the reductions have no branch.
BANET_INLINE void tapPixels(int x0, int kx, int w, int ix[TW], ACC inside[TW]) {
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int x = (x0 + p) * STRIDE - PAD + kx;
    inside[p] = (x >= 0 && x < w) ? 1 : 0;
    ix[p] = clamp(x, 0, w - 1);
  }
}

// weight: [cout/CB][kd][ky][kx][cin_pad][CB] (cin_pad = cin rounded up to CB, zeros beyond
//         cin): rows (ob, kd, ky, kx) of cin_pad blocks.
// bias:   [cout_pad]; residual: tensor of the output's shape (read only with HAS_RESIDUAL).
__kernel void conv2d(TENSOR_IN(in), int in_c, int in_d, WEIGHTS(weight), __global const FLT* bias,
                     TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout, int out_d) {
  const int x0 = (int)get_global_id(0) * TW;
  const int row = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  if (x0 >= out_w || row >= out_h || ob * CB >= cout) return;
#if !SLICES
  const int in_sh = in_h;
  const int od = 0, oy = row;
#else
#if IN_DEPTH_LANES
  const int in_sh = in_h;            // every slice is the whole tensor's rows, at its own channel
#else
  const int in_sh = in_h / in_d;  // rows of one input slice
#endif
  const int out_sh = out_h / out_d;  // rows of one output slice
  const int od = row / out_sh;
  const int oy = row - od * out_sh;
#endif

  const int in_blocks = (in_c + IN_CB - 1) / IN_CB;
  const int cin_pad = (in_c + CB - 1) / CB * CB;  // a weight row's blocks
  // Unrolled loops over private arrays keep them in registers (PoCL leaves a rolled loop's
  // array on the stack). The arrays are indexed by pixel and lane only, so the tap rows in
  // depth and height stay rolled: unrolled, a 3×3×3 kernel is 27 copies of the CB·TW block
  // below, and PoCL took 7× as long to compile conv2d.cl (Ops/Conv3dTest/f32_cb16_cpu,
  // 4 programs: 94 s against 12 s, 2-core Xeon) for no measured gain in run time.
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);

#pragma unroll 1
  for (int kd = 0; kd < KSIZE_D; ++kd) {
    const int id = od * STRIDE - PAD_D + kd;
    if (id < 0 || id >= in_d) continue;
#pragma unroll 1
    for (int ky = 0; ky < KSIZE; ++ky) {
      const int iy = oy * STRIDE - PAD + ky;
      if (iy < 0 || iy >= in_sh) continue;
#if IN_DEPTH_LANES
      const int in_row = iy;
#else
      const int in_row = id * in_sh + iy;
#endif
#pragma unroll
      for (int kx = 0; kx < KSIZE; ++kx) {
        int ix[TW];
        ACC inside[TW];
        tapPixels(x0, kx, in_w, ix, inside);
        const int wrow = ((ob * KSIZE_D + kd) * KSIZE + ky) * KSIZE + kx;
#if IN_DEPTH_LANES
        const ACCV wv = LOAD_WEIGHT(weight, cin_pad, wrow, 0);
#pragma unroll
        for (int p = 0; p < TW; ++p)
          acc[p] = MADV((ACCV)(READ_CHANNEL(in, id, in_row, ix[p]) * inside[p]), wv, acc[p]);
#elif IN_CB != CB
#define NARROW_BLOCKS(MASK)                                               \
  for (int ib = 0; ib < in_blocks; ++ib) {                                \
    __global const FLT* v[TW]; /* the IN_CB lanes of a narrow block */    \
    _Pragma("unroll") for (int p = 0; p < TW; ++p) v[p] =                 \
        in + blockIndex(ib, in_row, ix[p], in_h, in_w) * IN_CB;           \
    _Pragma("unroll") for (int l = 0; l < IN_CB; ++l) {                   \
      const ACCV wv = LOAD_WEIGHT(weight, cin_pad, wrow, ib * IN_CB + l); \
      _Pragma("unroll") for (int p = 0; p < TW; ++p) acc[p] =             \
          MADV((ACCV)(MASK((ACC)LOAD(v[p], l), p)), wv, acc[p]);          \
    }                                                                     \
  }
        TAP_LOOP(NARROW_BLOCKS)
#undef NARROW_BLOCKS
#else
        TAP_LOOP(TAP_BLOCKS)
#endif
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
    v = RNDV(v + READ_BLOCK(residual, ob, row, ox));
#endif
    storeBlock(activate(v), TENSOR(out), ob, cout, out_c_offset, row, ox);
  }
}

// One output channel (the attention map's 5×5 conv): the lanes of a block are input
// channels, so each tap multiplies whole input blocks by a weight block of input channels
// and the lanes are summed once at the end. conv2d above would use one lane in CB.
// Planes only (no SLICES), full-block inputs (IN_CB == CB): in the other programs of this
// file it is left out.
#if !SLICES && IN_CB == CB
// weight: [k·k][cin_pad] (rows: taps, of cin_pad / CB blocks); bias: [CB] (lane 0 used).
// Work-item: TW consecutive output pixels of a row. NDRange: (ceil(out_w / TW), out_h).
__kernel void conv2d_one_out(TENSOR_IN(in), int in_c, WEIGHTS(weight), __global const FLT* bias,
                             TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  if (x0 >= out_w || oy >= out_h) return;
  const int in_blocks = (in_c + CB - 1) / CB;
  ACCV acc[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) acc[p] = (ACCV)(0);
#pragma unroll 1
  for (int ky = 0; ky < KSIZE; ++ky) {
    const int iy = oy * STRIDE - PAD + ky;
    if (iy < 0 || iy >= in_h) continue;
#pragma unroll
    for (int kx = 0; kx < KSIZE; ++kx) {
      int ix[TW];
      ACC inside[TW];
      tapPixels(x0, kx, in_w, ix, inside);
      for (int ib = 0; ib < in_blocks; ++ib) {
        const ACCV wv = LOAD_WEIGHT(weight, in_blocks, ky * KSIZE + kx, ib);
#pragma unroll
        for (int p = 0; p < TW; ++p)
          acc[p] = MADV(READ_BLOCK(in, ib, iy, ix[p]) * inside[p], wv, acc[p]);
      }
    }
  }
  const ACC b = LOAD(bias, 0);
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    ACC s = 0;  // the input channels' partial sums, lane by lane, in a fixed order
#pragma unroll
    for (int l = 0; l < CB; ++l) s = RND1(s + laneOf(acc[p], l));
    ACCV v = (ACCV)(0);
    v.s0 = RND1(s + b);
#if HAS_RESIDUAL
    v = RNDV(v + READ_BLOCK(residual, 0, oy, ox));
#endif
    storeBlock(activate(v), TENSOR(out), 0, 1, out_c_offset, oy, ox);
  }
}
#endif

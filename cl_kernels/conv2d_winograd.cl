// Dense 3×3 stride-1 convolution (zero padding 1) by Winograd F(2×2, 3×3): each 2×2 output
// tile is Aᵀ [ Σ_c (G g_c Gᵀ) ⊙ (Bᵀ d_c B) ] A, 16 multiply-adds per input channel for 4
// outputs instead of 36. Same fused epilogue as conv2d.cl: + bias, + residual (HAS_RESIDUAL),
// activation (ACT), output at a channel offset of a larger tensor.
// Host: host/ops/conv2d_winograd.cpp (chosen by host/ops/conv2d.cpp). Test:
// tests/ops/test_conv2d_winograd.cpp.
//
// The weights come transformed (U = G g Gᵀ, host side, in double). Bᵀ = [1 0 −1 0; 0 1 1 0;
// 0 −1 1 0; 0 1 0 −1], Aᵀ = [1 1 1 0; 0 1 −1 −1]. Each row of Bᵀ has two non-zero taps, so
// position (ξ, ν) of Bᵀ d B combines four input values: rows tapA(ξ), tapB(ξ) and columns
// tapA(ν), tapB(ν), with signs. The 16 positions are taken NP at a time (a pass), each pass
// over the whole input: per input lane, OB·NP weight blocks and TT·NP broadcast values feed
// OB·TT·NP multiply-adds (as pointwise_conv.cl; the values through a private array, see
// STORED_LANE_LOOP), only OB·TT·NP accumulators are live (16
// blocks per tile would not fit a CPU's vector registers), and the input (a few rows, in
// cache) is re-read per pass.
// Work-item: OB output channel blocks (CB channels each) × TT horizontally adjacent 2×2
// tiles of a tile row. NDRange: (ceil(ceil(out_w / 2) / TT), ceil(out_h / 2),
// ceil(ceil(cout / CB) / OB)). OB, TT and NP (1, 2 or 4) are build macros the host picks.
//
// WM 4: F(4×4, 3×3) instead (below the F(2×2) kernel): 36 multiply-adds per input channel
// for 16 outputs, 2.25 an output against F(2×2)'s 4 and the direct kernel's 9.
#ifndef WM
#define WM 2
#endif
#if WM != 2 && WM != 4
#error "WM (the output tile side) must be 2 or 4"
#endif
#ifndef OB
#define OB 1
#endif
#ifndef TT
#define TT 1
#endif
#ifndef NP
#define NP 4
#endif
#if (WM == 2 && NP != 1 && NP != 2 && NP != 4) || (WM == 4 && 36 % NP)
#error "NP (positions per pass) must be 1, 2 or 4 (WM 2), or divide 36 (WM 4)"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#if FLT_IS_HALF
#error "the Winograd transform is built for fp32 only (host/ops/conv2d_winograd.h)"
#endif
#define COLS (WM * TT + 2)  // input columns of TT adjacent tiles (they share two)

// A pass's multiply-adds over one input block: for each lane (all of them: padding lanes of
// input and weight are 0), the NP positions' values of the TT tiles (lanes[LANE * CB + l],
// for tile t and position k) times their weight row (ROW), into acc[OB][TT][NP], in the
// order of pointwise_conv.cl.
#define WINOGRAD_PASS_MACS(LANE, ROW)                                                   \
  STORED_LANE_LOOP for (int l = 0; l < CB; ++l) {                                       \
    _Pragma("unroll") for (int k = 0; k < NP; ++k) {                                    \
      ACC x[TT];                                                                        \
      _Pragma("unroll") for (int t = 0; t < TT; ++t) x[t] = lanes[CB * (LANE) + l];     \
      _Pragma("unroll") for (int o = 0; o < OB; ++o) {                                  \
        const ACCV wv = LOAD_WEIGHT(weight, row_blocks, (ROW), (ib * CB + l) * OB + o); \
        _Pragma("unroll") for (int t = 0; t < TT; ++t) acc[o][t][k] =                   \
            MADV((ACCV)(x[t]), wv, acc[o][t][k]);                                       \
      }                                                                                 \
    }                                                                                   \
  }

// STATEMENT for every output block o, tile t and index k < N of the work-item, unrolled:
// the accumulators' initialisations and copies.
#define FOR_BLOCK_TILE_INDEX(N, STATEMENT)                                                      \
  _Pragma("unroll") for (int o = 0; o < OB; ++o) _Pragma("unroll") for (int t = 0; t < TT; ++t) \
      _Pragma("unroll") for (int k = 0; k < (N); ++k) STATEMENT

// The epilogue of one output pixel: + bias, + residual (HAS_RESIDUAL), activation, store.
BANET_INLINE void storeOutputPixel(ACCV y, ACCV bias_v, TENSOR_IN(residual), TENSOR_OUT(out),
                                   int ob, int cout, int out_c_offset, int oy, int ox) {
  ACCV val = y + bias_v;
#if HAS_RESIDUAL
  val = val + READ_BLOCK(residual, ob, oy, ox);
#endif
  storeBlock(activate(val), TENSOR(out), ob, cout, out_c_offset, oy, ox);
}

#if WM == 2

// Row (or column) k of Bᵀ d is d[tapA(k)] + tapSign(k)·d[tapB(k)].
BANET_INLINE int tapA(int k) {
  return k == 0 ? 0 : k == 2 ? 2 : 1;
}
BANET_INLINE int tapB(int k) {
  return k == 0 ? 2 : k == 1 ? 2 : k == 2 ? 1 : 3;
}
BANET_INLINE ACC tapSign(int k) {
  return k == 1 ? 1 : -1;
}

// Aᵀ M A of one tile: rows first (r0 = M0 + M1 + M2, r1 = M1 − M2 − M3), then the columns
// alike.
BANET_INLINE void winogradOutput(const ACCV* mt, ACCV y[2][2]) {
  ACCV r[2][4];
#pragma unroll
  for (int k = 0; k < 4; ++k) {
    r[0][k] = mt[k] + mt[4 + k] + mt[8 + k];
    r[1][k] = mt[4 + k] - mt[8 + k] - mt[12 + k];
  }
#pragma unroll
  for (int i = 0; i < 2; ++i) {
    y[i][0] = r[i][0] + r[i][1] + r[i][2];
    y[i][1] = r[i][1] - r[i][2] - r[i][3];
  }
}

#else  // WM == 4
// F(4×4, 3×3) with the points 0, ±1, ±2 (Lavin & Gray):
//   Bᵀ = [4 0 −5 0 1 0; 0 −4 −4 1 1 0; 0 4 −4 −1 1 0; 0 −2 −1 2 1 0; 0 2 −1 −2 1 0; 0 4 0 −5 0 1],
//   Aᵀ = [1 1 1 1 1 0; 0 1 −1 2 −2 0; 0 1 1 4 4 0; 0 1 −1 8 −8 1], G on the host.
// The 36 products do not fit the registers as F(2×2)'s passes need, and a pass cannot
// recompute its positions' input transform cheaply (a row of Bᵀ mixes up to four rows), so
// the loop order is turned around: per input block the whole transform Bᵀ d B (36 positions
// per tile) goes once to a private array, then NP positions at a time feed their OB·TT·NP
// accumulators, which live in the private array m between blocks (one load and store per
// 16 lanes of multiply-adds).
#define POS 36

// Row (or column) k of Bᵀ applied to six values.
// One matrix row a line, as the transform is written down.
// clang-format off
BANET_INLINE ACCV winogradB4(int k, ACCV d0, ACCV d1, ACCV d2, ACCV d3, ACCV d4, ACCV d5) {
  switch (k) {
    case 0: return 4 * (d0 - d2) + (d4 - d2);
    case 1: return (d3 + d4) - 4 * (d1 + d2);
    case 2: return 4 * (d1 - d2) + (d4 - d3);
    case 3: return 2 * (d3 - d1) + (d4 - d2);
    case 4: return 2 * (d1 - d3) + (d4 - d2);
    default: return 4 * (d1 - d3) + (d5 - d3);
  }
}
// clang-format on

// Row k of Aᵀ applied to six values.
// One matrix row a line, as the transform is written down.
// clang-format off
BANET_INLINE ACCV winogradA4(int k, ACCV m0, ACCV m1, ACCV m2, ACCV m3, ACCV m4, ACCV m5) {
  switch (k) {
    case 0: return m0 + m1 + m2 + m3 + m4;
    case 1: return (m1 - m2) + 2 * (m3 - m4);
    case 2: return (m1 + m2) + 4 * (m3 + m4);
    default: return (m1 - m2) + 8 * (m3 - m4) + m5;
  }
}
// clang-format on

// Aᵀ M A of one tile: the columns of M first (r = Aᵀ M, 4×6), then the rows of r.
BANET_INLINE void winogradOutput(const ACCV* mt, ACCV y[4][4]) {
  ACCV r[4][6];
#pragma unroll
  for (int nu = 0; nu < 6; ++nu)
#pragma unroll
    for (int i = 0; i < 4; ++i)
      r[i][nu] =
          winogradA4(i, mt[nu], mt[6 + nu], mt[12 + nu], mt[18 + nu], mt[24 + nu], mt[30 + nu]);
#pragma unroll
  for (int i = 0; i < 4; ++i)
#pragma unroll
    for (int j = 0; j < 4; ++j)
      y[i][j] = winogradA4(j, r[i][0], r[i][1], r[i][2], r[i][3], r[i][4], r[i][5]);
}
#endif  // WM

// weight: [groups][positions (ξ·(WM + 2) + ν)][cin_pad][OB][CB], groups =
//         ceil(ceil(cout / CB) / OB): U[ξ][ν] of every (output, input) channel pair, zeros
//         beyond cin and cout; rows (group, position) of cin_pad·OB blocks.
// bias:   [cout_pad]; residual: tensor of the output's shape (read only with HAS_RESIDUAL).
__kernel void conv2d_winograd(TENSOR_IN(in), int in_c, WEIGHTS(weight), __global const FLT* bias,
                              TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout) {
  const int tiles_w = (out_w + WM - 1) / WM;
  const int tx0 = (int)get_global_id(0) * TT;
  const int ty = (int)get_global_id(1);
  const int group = (int)get_global_id(2);
  const int ob0 = group * OB;
  if (tx0 >= tiles_w || WM * ty >= out_h || ob0 * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  const int row_blocks = in_blocks * CB * OB;  // a weight row: (group, position)
  // Per input column of the tiles: a clamped source column and a 0/1 factor for the zero
  // padding (and the columns past the right edge), so the reduction has no branch.
  int ix[COLS];
  ACC fx[COLS];
#pragma unroll
  for (int j = 0; j < COLS; ++j) {
    const int x = WM * tx0 - 1 + j;
    fx[j] = (x >= 0 && x < in_w) ? 1 : 0;
    ix[j] = clamp(x, 0, in_w - 1);
  }

  ACCV m[OB][TT][(WM + 2) * (WM + 2)];  // Σ_c U ⊙ (Bᵀ d B) per output block, tile, position
#if WM == 2
#pragma unroll 1
  for (int pass = 0; pass < 16 / NP; ++pass) {
    const int xi = pass * NP / 4, nu0 = pass * NP % 4;
    // The pass's two input rows, with the row's sign and the zero padding as factors.
    const int ya = 2 * ty - 1 + tapA(xi), yb = 2 * ty - 1 + tapB(xi);
    const ACC fya = (ya >= 0 && ya < in_h) ? 1 : 0;
    const ACC fyb = (yb >= 0 && yb < in_h) ? tapSign(xi) : 0;
    const int iya = clamp(ya, 0, in_h - 1), iyb = clamp(yb, 0, in_h - 1);
#if NP != 4
    // Per tile and position: its two columns (of ix / fx) and the second's sign.
    int ca[TT][NP], cb[TT][NP];
    ACC sc[NP];
#pragma unroll
    for (int k = 0; k < NP; ++k) {
      sc[k] = tapSign(nu0 + k);
#pragma unroll
      for (int t = 0; t < TT; ++t) {
        ca[t][k] = 2 * t + tapA(nu0 + k);
        cb[t][k] = 2 * t + tapB(nu0 + k);
      }
    }
#endif

    ACCV acc[OB][TT][NP];
    FOR_BLOCK_TILE_INDEX(NP, acc[o][t][k] = (ACCV)(0);)

    for (int ib = 0; ib < in_blocks; ++ib) {
      ACCV v[TT][NP];  // (Bᵀ d B)[ξ][ν] per tile and position, input channels in the lanes
#if NP == 4
      ACCV s[COLS];  // (Bᵀ d) row ξ per input column
#pragma unroll
      for (int j = 0; j < COLS; ++j)
        s[j] =
            (READ_BLOCK(in, ib, iya, ix[j]) * fya + READ_BLOCK(in, ib, iyb, ix[j]) * fyb) * fx[j];
#pragma unroll
      for (int t = 0; t < TT; ++t) {
        v[t][0] = s[2 * t] - s[2 * t + 2];
        v[t][1] = s[2 * t + 1] + s[2 * t + 2];
        v[t][2] = s[2 * t + 2] - s[2 * t + 1];
        v[t][3] = s[2 * t + 1] - s[2 * t + 3];
      }
#else
#pragma unroll
      for (int t = 0; t < TT; ++t)
#pragma unroll
        for (int k = 0; k < NP; ++k) {
          const int a = ca[t][k], b = cb[t][k];
          const ACCV sa =
              READ_BLOCK(in, ib, iya, ix[a]) * fya + READ_BLOCK(in, ib, iyb, ix[a]) * fyb;
          const ACCV sb =
              READ_BLOCK(in, ib, iya, ix[b]) * fya + READ_BLOCK(in, ib, iyb, ix[b]) * fyb;
          v[t][k] = sa * fx[a] + sb * (fx[b] * sc[k]);
        }
#endif
      ACC lanes[TT * NP * CB];  // v, lane by lane (STORED_LANE_LOOP)
#pragma unroll
      for (int t = 0; t < TT; ++t)
#pragma unroll
        for (int k = 0; k < NP; ++k) BANET_CAT(vstore, CB)(v[t][k], t * NP + k, lanes);
      WINOGRAD_PASS_MACS(t * NP + k, group * 16 + xi * 4 + nu0 + k)
    }
    FOR_BLOCK_TILE_INDEX(NP, m[o][t][pass * NP + k] = acc[o][t][k];)
  }

#else  // WM == 4: F(4×4, 3×3)
  // The rows alike (and what lies past the bottom edge).
  int iy[6];
  ACC fy[6];
#pragma unroll
  for (int i = 0; i < 6; ++i) {
    const int y = 4 * ty - 1 + i;
    fy[i] = (y >= 0 && y < in_h) ? 1 : 0;
    iy[i] = clamp(y, 0, in_h - 1);
  }

  FOR_BLOCK_TILE_INDEX(POS, m[o][t][k] = (ACCV)(0);)

  for (int ib = 0; ib < in_blocks; ++ib) {
    ACCV s[6][COLS];  // Bᵀ d: row ξ per input column
#pragma unroll
    for (int j = 0; j < COLS; ++j) {
      ACCV d[6];
#pragma unroll
      for (int i = 0; i < 6; ++i) d[i] = READ_BLOCK(in, ib, iy[i], ix[j]) * (fy[i] * fx[j]);
#pragma unroll
      for (int xi = 0; xi < 6; ++xi) s[xi][j] = winogradB4(xi, d[0], d[1], d[2], d[3], d[4], d[5]);
    }
    ACC lanes[TT * POS * CB];  // Bᵀ d B per tile and position, lane by lane (STORED_LANE_LOOP)
#pragma unroll
    for (int t = 0; t < TT; ++t)
#pragma unroll
      for (int xi = 0; xi < 6; ++xi)
#pragma unroll
        for (int nu = 0; nu < 6; ++nu) {
          const int c = 4 * t;
          BANET_CAT(vstore, CB)
          (winogradB4(nu, s[xi][c], s[xi][c + 1], s[xi][c + 2], s[xi][c + 3], s[xi][c + 4],
                      s[xi][c + 5]),
           t * POS + xi * 6 + nu, lanes);
        }
#pragma unroll 1
    for (int k0 = 0; k0 < POS; k0 += NP) {
      ACCV acc[OB][TT][NP];
      FOR_BLOCK_TILE_INDEX(NP, acc[o][t][k] = m[o][t][k0 + k];)
      WINOGRAD_PASS_MACS(t * POS + k0 + k, group * POS + k0 + k)
      FOR_BLOCK_TILE_INDEX(NP, m[o][t][k0 + k] = acc[o][t][k];)
    }
  }

#endif  // WM

  const int y0 = WM * ty;
#pragma unroll
  for (int o = 0; o < OB; ++o) {
    const int ob = ob0 + o;
    if (ob * CB >= cout) break;
    const ACCV bias_v = LOADV(bias, ob);
#pragma unroll
    for (int t = 0; t < TT; ++t) {
      const int x0 = WM * (tx0 + t);
      if (x0 >= out_w) break;
      ACCV y[WM][WM];
      winogradOutput(m[o][t], y);
#pragma unroll
      for (int i = 0; i < WM; ++i) {
        const int oy = y0 + i;
        if (oy >= out_h) break;
#pragma unroll
        for (int j = 0; j < WM; ++j) {
          const int ox = x0 + j;
          if (ox >= out_w) break;
          storeOutputPixel(y[i][j], bias_v, TENSOR(residual), TENSOR(out), ob, cout, out_c_offset,
                           oy, ox);
        }
      }
    }
  }
}

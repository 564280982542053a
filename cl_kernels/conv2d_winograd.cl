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
#ifndef OB
#define OB 1
#endif
#ifndef TT
#define TT 1
#endif
#ifndef NP
#define NP 4
#endif
#if NP != 1 && NP != 2 && NP != 4
#error "NP (positions per pass) must be 1, 2 or 4"
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif
#if FLT_IS_HALF
#error "the Winograd transform is built for fp32 only (host/ops/conv2d_winograd.h)"
#endif
#define COLS (2 * TT + 2)  // input columns of TT adjacent tiles (they share two)

// Row (or column) k of Bᵀ d is d[tapA(k)] + tapSign(k)·d[tapB(k)].
inline int tapA(int k) {
  return k == 0 ? 0 : k == 2 ? 2 : 1;
}
inline int tapB(int k) {
  return k == 0 ? 2 : k == 1 ? 2 : k == 2 ? 1 : 3;
}
inline ACC tapSign(int k) {
  return k == 1 ? 1 : -1;
}

// weight: [groups][16 (ξ·4 + ν)][cin_pad][OB][CB], groups = ceil(ceil(cout / CB) / OB):
//         U[ξ][ν] of every (output, input) channel pair, zeros beyond cin and cout; rows
//         (group, position) of cin_pad·OB blocks.
// bias:   [cout_pad]; residual: tensor of the output's shape (read only with HAS_RESIDUAL).
__kernel void conv2d_winograd(TENSOR_IN(in), int in_c, WEIGHTS(weight), __global const FLT* bias,
                              TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout) {
  const int tiles_w = (out_w + 1) / 2;
  const int tx0 = (int)get_global_id(0) * TT;
  const int ty = (int)get_global_id(1);
  const int group = (int)get_global_id(2);
  const int ob0 = group * OB;
  if (tx0 >= tiles_w || 2 * ty >= out_h || ob0 * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  const int row_blocks = in_blocks * CB * OB;  // a weight row: (group, position)
  // Per input column of the tiles: a clamped source column and a 0/1 factor for the zero
  // padding (and the columns past the right edge), so the reduction has no branch.
  int ix[COLS];
  ACC fx[COLS];
#pragma unroll
  for (int j = 0; j < COLS; ++j) {
    const int x = 2 * tx0 - 1 + j;
    fx[j] = (x >= 0 && x < in_w) ? 1 : 0;
    ix[j] = clamp(x, 0, in_w - 1);
  }

  ACCV m[OB][TT][16];  // Σ_c U ⊙ (Bᵀ d B) per output block, tile and position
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
#pragma unroll
    for (int o = 0; o < OB; ++o)
#pragma unroll
      for (int t = 0; t < TT; ++t)
#pragma unroll
        for (int k = 0; k < NP; ++k) acc[o][t][k] = (ACCV)(0);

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
      STORED_LANE_LOOP
      for (int l = 0; l < CB; ++l) {  // all lanes: padding lanes of input and weight are 0
#pragma unroll
        for (int k = 0; k < NP; ++k) {
          ACC x[TT];
#pragma unroll
          for (int t = 0; t < TT; ++t) x[t] = lanes[(t * NP + k) * CB + l];
#pragma unroll
          for (int o = 0; o < OB; ++o) {
            const ACCV wv = LOAD_WEIGHT(weight, row_blocks, group * 16 + xi * 4 + nu0 + k,
                                        (ib * CB + l) * OB + o);
#pragma unroll
            for (int t = 0; t < TT; ++t) acc[o][t][k] = MADV((ACCV)(x[t]), wv, acc[o][t][k]);
          }
        }
      }
    }
#pragma unroll
    for (int o = 0; o < OB; ++o)
#pragma unroll
      for (int t = 0; t < TT; ++t)
#pragma unroll
        for (int k = 0; k < NP; ++k) m[o][t][pass * NP + k] = acc[o][t][k];
  }

  const int y0 = 2 * ty;
#pragma unroll
  for (int o = 0; o < OB; ++o) {
    const int ob = ob0 + o;
    if (ob * CB >= cout) break;
    const ACCV bias_v = LOADV(bias, ob);
#pragma unroll
    for (int t = 0; t < TT; ++t) {
      const int x0 = 2 * (tx0 + t);
      if (x0 >= out_w) break;
      // Aᵀ M A: rows first (r0 = M0 + M1 + M2, r1 = M1 − M2 − M3), then the columns alike.
      ACCV r[2][4];
#pragma unroll
      for (int k = 0; k < 4; ++k) {
        r[0][k] = m[o][t][k] + m[o][t][4 + k] + m[o][t][8 + k];
        r[1][k] = m[o][t][4 + k] - m[o][t][8 + k] - m[o][t][12 + k];
      }
#pragma unroll
      for (int i = 0; i < 2; ++i) {
        const int oy = y0 + i;
        if (oy >= out_h) break;
        const ACCV y[2] = {r[i][0] + r[i][1] + r[i][2], r[i][1] - r[i][2] - r[i][3]};
#pragma unroll
        for (int j = 0; j < 2; ++j) {
          const int ox = x0 + j;
          if (ox >= out_w) break;
          ACCV val = y[j] + bias_v;
#if HAS_RESIDUAL
          val = val + READ_BLOCK(residual, ob, oy, ox);
#endif
          storeBlock(activate(val), TENSOR(out), ob, cout, out_c_offset, oy, ox);
        }
      }
    }
  }
}

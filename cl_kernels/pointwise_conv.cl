// Pointwise (1×1, stride 1) convolution, where most of the network's MACs go, with a fused
// epilogue: + bias, + residual (HAS_RESIDUAL), activation (ACT); output at a channel offset
// of a larger tensor.
// Host: host/ops/pointwise_conv.cpp. Test: tests/ops/test_pointwise_conv.cpp.
//
// A 1×1 conv is the matrix product out[cout][H·W] = W[cout][cin] · in[cin][H·W], so pixels
// are one flattened H·W dimension and a tile may cross rows.
// Work-item: OB output channel blocks × TW consecutive pixels, OB·TW register accumulators of
// CB lanes. Per input block: TW block reads, then per lane TW broadcast values and OB weight
// blocks feed OB·TW multiply-adds.
// NDRange: (ceil(H·W / TW), ceil(ceil(cout / CB) / OB)). TW and OB are build macros that the
// host picks (ops::PointwiseTile), so they can be tuned per device.
#ifndef TW
#define TW 4
#endif
#ifndef OB
#define OB 2
#endif
#ifndef HAS_RESIDUAL
#define HAS_RESIDUAL 0
#endif

// The tile's multiply-adds over all input blocks; FETCH is pixel p's block reference.
#define POINTWISE_MACS(FETCH)                                                           \
  for (int ib = 0; ib < in_blocks; ++ib) {                                              \
    BLOCK_REF v[TW];                                                                    \
    _Pragma("unroll") for (int p = 0; p < TW; ++p) v[p] = FETCH;                        \
    /* all lanes: padding lanes of input and weight are zero */                         \
    _Pragma("unroll") for (int l = 0; l < CB; ++l) {                                    \
      ACC lane[TW];                                                                     \
      _Pragma("unroll") for (int p = 0; p < TW; ++p) lane[p] = FETCHED_LANE(v[p], l);   \
      _Pragma("unroll") for (int o = 0; o < OB; ++o) {                                  \
        const ACCV wv = LOAD_WEIGHT(weight, row_blocks, group, (ib * CB + l) * OB + o); \
        _Pragma("unroll") for (int p = 0; p < TW; ++p) acc[o][p] =                      \
            MADV((ACCV)(lane[p]), wv, acc[o][p]);                                       \
      }                                                                                 \
    }                                                                                   \
  }

// weight: [groups][cin_pad][OB][CB], groups = ceil(ceil(cout / CB) / OB), cin_pad = cin rounded
//         up to CB; zeros beyond cin and cout, so a group's blocks lie side by side per channel;
//         rows (group) of cin_pad·OB blocks.
// bias:   [cout_pad]; residual: tensor of cout×H×W (read only with HAS_RESIDUAL).
__kernel void pointwise_conv(TENSOR_IN(in), int in_c, WEIGHTS(weight), __global const FLT* bias,
                             TENSOR_IN(residual), TENSOR_OUT(out), int out_c_offset, int cout) {
  const int hw = out_h * out_w;
  const int p0 = (int)get_global_id(0) * TW;
  const int group = (int)get_global_id(1);
  const int ob0 = group * OB;
  if (p0 >= hw || ob0 * CB >= cout) return;

  const int in_blocks = (in_c + CB - 1) / CB;
  // Pixel coordinates of the tile. Pixels past the end re-read the last pixel, so the
  // inner loop needs no branch; their results are never stored.
  int py[TW], px[TW];
#pragma unroll
  for (int p = 0; p < TW; ++p) {
    const int q = min(p0 + p, hw - 1);
    py[p] = q / in_w;
    px[p] = q - py[p] * in_w;
  }

  ACCV acc[OB][TW];
#pragma unroll
  for (int o = 0; o < OB; ++o)
#pragma unroll
    for (int p = 0; p < TW; ++p) acc[o][p] = (ACCV)(0);

  const int row_blocks = in_blocks * CB * OB;  // a row: one group's weights
#if BLOCK_REF_IS_POINTER
  // A whole tile of buffer pixels is consecutive in its block's plane: one pointer and
  // constant offsets. TW pointers of their own took TW general registers, which spilled
  // from 8 pixels on (PoCL, AVX-512: tiles of 16 accumulators need 8 or more).
  if (p0 + TW <= hw) {
    POINTWISE_MACS(in + ((size_t)ib * in_h * in_w + p0 + p) * CB)
  } else
#endif
  {
    POINTWISE_MACS(FETCH_BLOCK(in, ib, py[p], px[p]))
  }

#pragma unroll
  for (int o = 0; o < OB; ++o) {
    const int ob = ob0 + o;
    if (ob * CB >= cout) break;
    const ACCV b = LOADV(bias, ob);
#pragma unroll
    for (int p = 0; p < TW; ++p) {
      if (p0 + p >= hw) break;
      ACCV v = RNDV(acc[o][p] + b);
#if HAS_RESIDUAL
      v = RNDV(v + READ_BLOCK(residual, ob, py[p], px[p]));
#endif
      storeBlock(activate(v), TENSOR(out), ob, cout, out_c_offset, py[p], px[p]);
    }
  }
}

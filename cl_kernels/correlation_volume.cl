// Correlation volume of the left and right 1/4-resolution features, weighted channel sum:
//   corr[d](y, x) = sum_c m[c] * L[c](y, x) * R[c](y, x - d) for x >= d, and 0 for x < d.
// Host: host/ops/correlation_volume.cpp. Test: tests/ops/test_correlation_volume.cpp.
//
// Work-item: one block of CB consecutive disparities × TW consecutive pixels of a row, one
// pixel at a time. The register tile is CB vectors of CB lanes, acc[l] for disparity
// ob*CB + l with the channel lanes of the blocked layout: the loop over channel blocks then
// needs only whole-block reads (L·m once, R at x − d for each l) and one multiply-add per
// (disparity, block). A pairwise transpose-and-add turns the tile into the
// output block (lane l = Σ lanes of acc[l]). Lanes with x − d < 0 are skipped (they stay 0).
// BANet-3D's normalised correlation is the same volume with m = 1/C: a one-channel volume
// holds its D slices in the channel lanes (host/tensor/volume.h), so it is this D×h×w tensor.
// NDRange: (ceil(w / TW), h, ceil(disparities / CB)).
#ifndef TW
#define TW 4
#endif

#if CB == 4
#define LOG2_CB 2
#elif CB == 8
#define LOG2_CB 3
#else
#define LOG2_CB 4
#endif

// Lane l of the result is the sum of the CB lanes of v[l], by a pairwise tree:
// pairSum(a, b) = (a.even + a.odd, b.even + b.odd) keeps a's partial sums in the low half
// and b's in the high half, so combining v[0..CB) pairwise, level by level, leaves lane l
// holding v[l]'s sum. The tree is walked like a binary counter (pending[k] waits for its
// partner at level k), so few partial vectors are live at once; the trip counts are
// constant, so it unrolls fully and stays in registers.
BANET_INLINE ACCV pairSum(ACCV a, ACCV b) {
  return (ACCV)(a.even + a.odd, b.even + b.odd);
}

BANET_INLINE ACCV sumEachVector(const ACCV v[CB]) {
  ACCV pending[LOG2_CB];
  ACCV sum = (ACCV)(0);
#pragma unroll
  for (int l = 0; l < CB; ++l) {
    sum = v[l];
#pragma unroll
    for (int k = 0; k < LOG2_CB; ++k) {
      if ((l & (1 << k)) == 0) {
        pending[k] = sum;
        break;
      }
      sum = pairSum(pending[k], sum);
    }
  }
  return sum;  // after the last vector (all bits set) the whole tree is combined
}

// left, right: channels×h×w; mean_weight: [channels padded to CB, zeros]; out: disparities×h×w.
__kernel void correlation_volume(TENSOR_IN(left), TENSOR_IN(right), int channels,
                                 __global const FLT* mean_weight, TENSOR_OUT(out),
                                 int disparities) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  const int ob = (int)get_global_id(2);
  const int w = out_w;
  if (x0 >= w || y >= left_h || ob * CB >= disparities) return;

  const int blocks = (channels + CB - 1) / CB;
  for (int p = 0; p < TW && x0 + p < w; ++p) {
    const int x = x0 + p;
    const int first_column = x - ob * CB;  // right-image column of lane 0 (disparity ob*CB)
    ACCV acc[CB];
#pragma unroll
    for (int l = 0; l < CB; ++l) acc[l] = (ACCV)(0);

    for (int b = 0; b < blocks; ++b) {
      const ACCV weighted_left = RNDV(READ_BLOCK(left, b, y, x) * LOADV(mean_weight, b));
      // Disparity ob*CB + l reads column first_column − l (only where that column is >= 0).
#pragma unroll
      for (int l = 0; l < CB; ++l)
        if (first_column - l >= 0)
          acc[l] = MADV(weighted_left, READ_BLOCK(right, b, y, first_column - l), acc[l]);
    }
    storeBlock(sumEachVector(acc), TENSOR(out), ob, disparities, 0, y, x);
  }
}

// Fusion of the two aggregation branches, softmax over the D disparity channels and
// disparity regression, per pixel:
//   C = A ⊙ agg0 + (1 − A) ⊙ agg1,  P = softmax_d(C),  disparity = Σ_d d · P[d],
//   confidence (optional) = Σ P[d] over the levels with |d − disparity| ≤ 1.
// Host: host/ops/disparity_regression.cpp. Test: tests/ops/test_disparity_regression.cpp.
//
// Work-item: TW consecutive pixels of a row, one at a time. A pixel's D costs are held in
// registers as BLOCKS vectors of CB lanes (D is a build option, so the loops over blocks
// unroll): one pass for the maximum, then e = exp(C − max) in fp32 (max-subtracted, so fp16
// storage or large logits cannot overflow), Σ e and Σ d·e, and the confidence mass from the
// same e. Padding lanes (level ≥ D) are −∞, so e = 0 there.
// NDRange: (ceil(w / TW), h).
#ifndef TW
#define TW 4
#endif
#ifndef DISPARITIES
#error "DISPARITIES (the channel count D) must be defined"
#endif
#define BLOCKS ((DISPARITIES + CB - 1) / CB)

inline ACC horizontalMax(ACCV v) {
  ACC lanes[CB];
  BANET_CAT(vstore, CB)(v, 0, lanes);
  ACC m = lanes[0];
  for (int l = 1; l < CB; ++l) m = fmax(m, lanes[l]);
  return m;
}

inline ACC horizontalSum(ACCV v) {
  ACC lanes[CB];
  BANET_CAT(vstore, CB)(v, 0, lanes);
  ACC s = 0;
  for (int l = 0; l < CB; ++l) s += lanes[l];
  return s;
}

// The disparity level of each lane of block b: (b*CB, b*CB + 1, ..., b*CB + CB − 1).
inline ACCV blockLevels(int b) {
  ACC lanes[CB];
  for (int l = 0; l < CB; ++l) lanes[l] = b * CB + l;
  return BANET_CAT(vload, CB)(0, lanes);
}

// agg0, agg1: D×h×w; attention, disparity, confidence: 1×h×w (confidence may be NULL: not
// computed).
__kernel void disparity_regression(__global const FLT* agg0, __global const FLT* agg1,
                                   __global const FLT* attention, int h, int w,
                                   __global FLT* disparity, __global FLT* confidence) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  if (x0 >= w || y >= h) return;

  for (int p = 0; p < TW && x0 + p < w; ++p) {
    const int x = x0 + p;
    const size_t pixel = blockIndex(0, y, x, h, w);
    const ACC a = LOAD(attention, pixel * CB);

    ACCV cost[BLOCKS];
    ACCV vmax = (ACCV)(-INFINITY);
#pragma unroll
    for (int b = 0; b < BLOCKS; ++b) {
      const size_t block = blockIndex(b, y, x, h, w);
      const ACCV c = a * LOADV(agg0, block) + (1 - a) * LOADV(agg1, block);
      cost[b] = select((ACCV)(-INFINITY), c, blockLevels(b) < (ACCV)(DISPARITIES));
      vmax = fmax(vmax, cost[b]);
    }
    const ACC cmax = horizontalMax(vmax);

    ACCV vsum = (ACCV)(0), vmoment = (ACCV)(0);
#pragma unroll
    for (int b = 0; b < BLOCKS; ++b) {
      cost[b] = exp(cost[b] - (ACCV)(cmax));  // now e, the unnormalised probability
      vsum += cost[b];
      vmoment = fma(cost[b], blockLevels(b), vmoment);
    }
    const ACC sum = horizontalSum(vsum);
    const ACC d0 = horizontalSum(vmoment) / sum;
    STORE(d0, disparity, pixel * CB);

    if (confidence) {
      ACCV vmass = (ACCV)(0);
#pragma unroll
      for (int b = 0; b < BLOCKS; ++b) {
        const ACCV distance = fabs(blockLevels(b) - (ACCV)(d0));
        vmass += select((ACCV)(0), cost[b], distance <= (ACCV)(1));
      }
      STORE(horizontalSum(vmass) / sum, confidence, pixel * CB);
    }
  }
}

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
// same e. Padding lanes (level ≥ D) are −∞, so e = 0 there. The whole op is fp32 in every
// precision mode (F32V), and costs are capped at ±COST_CAP first, so an fp16 cost that
// overflowed to ±inf upstream still gives a finite softmax instead of NaN.
// BANet-3D's aggregation outputs are one-channel volumes, which host/tensor/volume.h holds as
// D×h×w tensors: the same input.
// NDRange: (ceil(w / TW), h).
#ifndef TW
#define TW 4
#endif
#ifndef DISPARITIES
#error "DISPARITIES (the channel count D) must be defined"
#endif
#ifndef HAS_CONFIDENCE
#define HAS_CONFIDENCE 0
#endif
#define BLOCKS ((DISPARITIES + CB - 1) / CB)
// The largest finite half: fp16 costs are at most this, fp32 ones of a sane net far less.
#define COST_CAP 65504.0f

BANET_INLINE float horizontalMax(F32V v) {
  float m = v.s0;
#pragma unroll
  for (int l = 1; l < CB; ++l) m = fmax(m, laneOfF32(v, l));
  return m;
}

BANET_INLINE float horizontalSum(F32V v) {
  float s = 0;
#pragma unroll
  for (int l = 0; l < CB; ++l) s += laneOfF32(v, l);
  return s;
}

// The disparity level of each lane of block b: (b*CB, b*CB + 1, ..., b*CB + CB − 1).
BANET_INLINE F32V blockLevels(int b) {
  return (F32V)(b * CB) + BANET_CAT(convert_float, CB)(LANE_IDS);
}

// agg0, agg1: D×h×w; attention, disparity, confidence: 1×h×w
// (confidence is written only with HAS_CONFIDENCE).
__kernel void disparity_regression(TENSOR_IN(agg0), TENSOR_IN(agg1), TENSOR_IN(attention),
                                   TENSOR_OUT(disparity), TENSOR_OUT(confidence)) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  const int w = disparity_w;
  if (x0 >= w || y >= disparity_h) return;

  for (int p = 0; p < TW && x0 + p < w; ++p) {
    const int x = x0 + p;
    const float a = READ_CHANNEL_F32(attention, 0, y, x);

    F32V cost[BLOCKS];
    F32V vmax = (F32V)(-INFINITY);
#pragma unroll
    for (int b = 0; b < BLOCKS; ++b) {
      const F32V c0 = clamp(READ_BLOCK_F32(agg0, b, y, x), -COST_CAP, COST_CAP);
      const F32V c1 = clamp(READ_BLOCK_F32(agg1, b, y, x), -COST_CAP, COST_CAP);
      const F32V c = a * c0 + (1 - a) * c1;
      cost[b] = select((F32V)(-INFINITY), c, blockLevels(b) < (F32V)(DISPARITIES));
      vmax = fmax(vmax, cost[b]);
    }
    const float cmax = horizontalMax(vmax);

    F32V vsum = (F32V)(0), vmoment = (F32V)(0);
#pragma unroll
    for (int b = 0; b < BLOCKS; ++b) {
      cost[b] = exp(cost[b] - (F32V)(cmax));  // now e, the unnormalised probability
      vsum += cost[b];
      vmoment = MAD_F32(cost[b], blockLevels(b), vmoment);
    }
    const float sum = horizontalSum(vsum);
    const float d0 = horizontalSum(vmoment) / sum;
    WRITE_CHANNEL0_F32(disparity, y, x, d0);

#if HAS_CONFIDENCE
    F32V vmass = (F32V)(0);
#pragma unroll
    for (int b = 0; b < BLOCKS; ++b) {
      const F32V distance = fabs(blockLevels(b) - (F32V)(d0));
      vmass += select((F32V)(0), cost[b], distance <= (F32V)(1));
    }
    WRITE_CHANNEL0_F32(confidence, y, x, horizontalSum(vmass) / sum);
#endif
  }
}

// Context upsampling ×4 of the 1/4-resolution disparity: each full-resolution pixel (y, x)
// takes a softmax-weighted mean of the 3×3 coarse neighbourhood around (y/4, x/4), times 4:
//   disp(y, x) = 4 · Σ_k w_k(y, x) · d0(y/4 + k/3 − 1, x/4 + k%3 − 1),  w = softmax_k(logits),
// with d0 = 0 outside the coarse map.
// Host: host/ops/context_upsample.cpp. Test: tests/ops/test_context_upsample.cpp.
//
// Work-item: the 4×4 full-resolution pixels of one coarse pixel (i, j), which share its 3×3
// neighbourhood, loaded once. They are done two rows at a time as the 8 lanes of a float8
// (lane r*4 + p is pixel (4i + 2q + r, 4j + p)), so each exp of the max-subtracted softmax
// serves 8 pixels.
// NDRange: (w, h), the coarse size.
#define FACTOR 4
#define TAPS 9
#define ACC8 BANET_CAT(ACC, 8)

// Element offset of channel k at full-resolution pixel (y, x).
inline size_t channelOffset(int k, int y, int x, int full_h, int full_w) {
  return blockIndex(k / CB, y, x, full_h, full_w) * CB + k % CB;
}

// Channel k of the 8 pixels (y + r, x + p), r < 2, p < 4, in lane order r*4 + p.
inline ACC8 loadPixelPairRows(__global const FLT* t, int k, int y, int x, int full_h, int full_w) {
  const size_t a = channelOffset(k, y, x, full_h, full_w);
  const size_t b = a + (size_t)full_w * CB;  // next row
  return (ACC8)(LOAD(t, a), LOAD(t, a + CB), LOAD(t, a + 2 * CB), LOAD(t, a + 3 * CB), LOAD(t, b),
                LOAD(t, b + CB), LOAD(t, b + 2 * CB), LOAD(t, b + 3 * CB));
}

// disparity: 1×h×w; logits: 9×(4h)×(4w); out: 1×(4h)×(4w).
__kernel void context_upsample(__global const FLT* disparity, int h, int w,
                               __global const FLT* logits, __global FLT* out) {
  const int j = (int)get_global_id(0);
  const int i = (int)get_global_id(1);
  if (j >= w || i >= h) return;
  const int full_h = FACTOR * h, full_w = FACTOR * w;

  ACC coarse[TAPS];
  for (int k = 0; k < TAPS; ++k) {
    const int cy = i + k / 3 - 1, cx = j + k % 3 - 1;
    const bool inside = cy >= 0 && cy < h && cx >= 0 && cx < w;
    coarse[k] = inside ? LOAD(disparity, blockIndex(0, cy, cx, h, w) * CB) : 0;
  }

  const int x = FACTOR * j;
  for (int y = FACTOR * i; y < FACTOR * i + FACTOR; y += 2) {
    ACC8 logit[TAPS];
    ACC8 lmax = (ACC8)(-INFINITY);
#pragma unroll
    for (int k = 0; k < TAPS; ++k) {
      logit[k] = loadPixelPairRows(logits, k, y, x, full_h, full_w);
      lmax = fmax(lmax, logit[k]);
    }
    ACC8 sum = (ACC8)(0), weighted = (ACC8)(0);
#pragma unroll
    for (int k = 0; k < TAPS; ++k) {
      const ACC8 e = exp(logit[k] - lmax);
      sum += e;
      weighted = fma(e, (ACC8)(coarse[k]), weighted);
    }
    ACC disp[8];
    vstore8((ACC8)(FACTOR)*weighted / sum, 0, disp);
    for (int lane = 0; lane < 8; ++lane)
      STORE(disp[lane], out, channelOffset(0, y + lane / 4, x + lane % 4, full_h, full_w));
  }
}

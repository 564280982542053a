// Context upsampling ×4 of the 1/4-resolution disparity: each full-resolution pixel (y, x)
// takes a softmax-weighted mean of the 3×3 coarse neighbourhood around (y/4, x/4), times 4:
//   disp(y, x) = 4 · Σ_k w_k(y, x) · d0(y/4 + k/3 − 1, x/4 + k%3 − 1),  w = softmax_k(logits),
// with d0 = 0 outside the coarse map.
// Host: host/ops/context_upsample.cpp. Test: tests/ops/test_context_upsample.cpp.
//
// Work-item: the 4×4 full-resolution pixels of one coarse pixel (i, j), which share its 3×3
// neighbourhood, loaded once. They are done two rows at a time as the 8 lanes of a float8
// (lane r*4 + p is pixel (4i + 2q + r, 4j + p)), so each exp of the max-subtracted softmax
// serves 8 pixels. fp32 in every precision mode; logits are capped at ±LOGIT_CAP (the
// largest finite half) so an fp16 overflow upstream cannot turn the softmax into NaN.
// NDRange: (w, h), the coarse size.
// OUT_CB: the output's channel block, CB unless it is a narrow tensor (buffers: a block of
// 4 lanes, host/runtime/kernel_config.h, narrowLayout), as the network's disparity.
#ifndef OUT_CB
#define OUT_CB CB
#endif
#if OUT_CB != CB && STORAGE_IMAGE
#error "a narrow output is a buffer"
#endif
#define WRITE_OUT(y, x, v) WRITE_CHANNEL0_CB_F32(out, OUT_CB, y, x, v)
#define FACTOR 4
#define TAPS 9
#define LOGIT_CAP 65504.0f

// Channel k of the 8 pixels (y + r, x + p), r < 2, p < 4, in lane order r*4 + p.
#define LOAD_PAIR_ROWS(t, k, y, x)                                                  \
  ((float8)(READ_CHANNEL_F32(t, k, y, x), READ_CHANNEL_F32(t, k, y, x + 1),         \
            READ_CHANNEL_F32(t, k, y, x + 2), READ_CHANNEL_F32(t, k, y, x + 3),     \
            READ_CHANNEL_F32(t, k, y + 1, x), READ_CHANNEL_F32(t, k, y + 1, x + 1), \
            READ_CHANNEL_F32(t, k, y + 1, x + 2), READ_CHANNEL_F32(t, k, y + 1, x + 3)))

// disparity: 1×h×w; logits: 9×(4h)×(4w); out: 1×(4h)×(4w).
__kernel void context_upsample(TENSOR_IN(disparity), TENSOR_IN(logits), TENSOR_OUT(out)) {
  const int j = (int)get_global_id(0);
  const int i = (int)get_global_id(1);
  const int h = disparity_h, w = disparity_w;
  if (j >= w || i >= h) return;

  float coarse[TAPS];
#pragma unroll
  for (int k = 0; k < TAPS; ++k) {
    const int cy = i + k / 3 - 1, cx = j + k % 3 - 1;
    const bool inside = cy >= 0 && cy < h && cx >= 0 && cx < w;
    coarse[k] =
        inside ? READ_CHANNEL_F32(disparity, 0, clamp(cy, 0, h - 1), clamp(cx, 0, w - 1)) : 0.0f;
  }

  const int x = FACTOR * j;
  for (int y = FACTOR * i; y < FACTOR * i + FACTOR; y += 2) {
    float8 logit[TAPS];
    float8 lmax = (float8)(-INFINITY);
#pragma unroll
    for (int k = 0; k < TAPS; ++k) {
      logit[k] = clamp(LOAD_PAIR_ROWS(logits, k, y, x), -LOGIT_CAP, LOGIT_CAP);
      lmax = fmax(lmax, logit[k]);
    }
    float8 sum = (float8)(0), weighted = (float8)(0);
#pragma unroll
    for (int k = 0; k < TAPS; ++k) {
      const float8 e = exp(logit[k] - lmax);
      sum += e;
      weighted = MAD_F32(e, (float8)(coarse[k]), weighted);
    }
    const float8 disp = (float8)(FACTOR)*weighted / sum;
    WRITE_OUT(y, x, disp.s0);
    WRITE_OUT(y, x + 1, disp.s1);
    WRITE_OUT(y, x + 2, disp.s2);
    WRITE_OUT(y, x + 3, disp.s3);
    WRITE_OUT(y + 1, x, disp.s4);
    WRITE_OUT(y + 1, x + 1, disp.s5);
    WRITE_OUT(y + 1, x + 2, disp.s6);
    WRITE_OUT(y + 1, x + 3, disp.s7);
  }
}

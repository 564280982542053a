// Bilateral split of the cost volume by the attention map A (1 channel, broadcast over the
// channels): detail = A ⊙ cv, smooth = (1 − A) ⊙ cv, both outputs from one read of cv.
// Host: host/ops/bilateral_split.cpp. Test: tests/ops/test_bilateral_split.cpp.
//
// Work-item: one channel block × TW consecutive pixels of a row. Whole blocks are stored:
// the zero padding lanes of cv stay zero after scaling.
// NDRange: (ceil(w / TW), h, ceil(channels / CB)).
#ifndef TW
#define TW 4
#endif

// cv: channels×h×w; attention: 1×h×w; detail, smooth: channels×h×w.
__kernel void bilateral_split(__global const FLT* cv, __global const FLT* attention, int channels,
                              int h, int w, __global FLT* detail, __global FLT* smooth) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= w || y >= h || b * CB >= channels) return;

  for (int p = 0; p < TW && x0 + p < w; ++p) {
    const int x = x0 + p;
    const ACC a = LOAD(attention, blockIndex(0, y, x, h, w) * CB);
    const size_t block = blockIndex(b, y, x, h, w);
    const ACCV v = LOADV(cv, block);
    STOREV(a * v, detail, block);
    STOREV((1 - a) * v, smooth, block);
  }
}

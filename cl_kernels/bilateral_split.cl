// Bilateral split of the cost volume by the attention map A (1 channel, broadcast over the
// channels): detail = A ⊙ cv, smooth = (1 − A) ⊙ cv, both outputs from one read of cv.
// A volume's (BANet-3D, host/tensor/volume.h: D slices of attention_h rows) takes the map
// in every slice: row y reads the map's row y mod attention_h (y itself for a plane).
// Host: host/ops/bilateral_split.cpp. Test: tests/ops/test_bilateral_split.cpp.
//
// Work-item: one channel block × TW consecutive pixels of a row. Whole blocks are stored:
// the zero padding lanes of cv stay zero after scaling.
// NDRange: (ceil(w / TW), h, ceil(channels / CB)).
#ifndef TW
#define TW 4
#endif

// cv: channels×h×w (h: all slices' rows); attention: 1×slice rows×w; detail, smooth: as cv.
__kernel void bilateral_split(TENSOR_IN(cv), TENSOR_IN(attention), int channels, TENSOR_OUT(detail),
                              TENSOR_OUT(smooth)) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  const int b = (int)get_global_id(2);
  if (x0 >= cv_w || y >= cv_h || b * CB >= channels) return;

  const int ay = y % attention_h;
  for (int p = 0; p < TW && x0 + p < cv_w; ++p) {
    const int x = x0 + p;
    const ACC a = READ_CHANNEL(attention, 0, ay, x);
    const ACCV v = READ_BLOCK(cv, b, y, x);
    WRITE_BLOCK(detail, b, y, x, RNDV(a * v));
    WRITE_BLOCK(smooth, b, y, x, RNDV((1 - a) * v));
  }
}

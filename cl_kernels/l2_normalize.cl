// Per-pixel L2 normalisation over the channels, BANet-3D's matching features before the
// correlation volume: out[c](y, x) = in[c](y, x) / (‖in(y, x)‖₂ + 1e-5).
// Host: host/ops/l2_normalize.cpp. Test: tests/ops/test_l2_normalize.cpp.
//
// Work-item: TW consecutive pixels of a row, one at a time: the sum of squares over the
// channel blocks, then every block scaled. fp32 in every precision mode (a sum of C
// squares), the result rounded once to the arithmetic type (RNDV) and stored; padding
// lanes are zero in and so out. out may be in (each value is read before it is written by
// the same work-item) with buffers; the host refuses it with images.
// NDRange: (ceil(w / TW), h).
#ifndef TW
#define TW 4
#endif
#define NORM_EPS 1e-5f

// in, out: channels×h×w.
__kernel void l2_normalize(TENSOR_IN(in), int channels, TENSOR_OUT(out)) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  if (x0 >= in_w || y >= in_h) return;
  const int blocks = (channels + CB - 1) / CB;
  for (int p = 0; p < TW && x0 + p < in_w; ++p) {
    const int x = x0 + p;
    F32V squares = (F32V)(0);
    for (int b = 0; b < blocks; ++b) {
      const F32V v = READ_BLOCK_F32(in, b, y, x);
      squares = MAD_F32(v, v, squares);
    }
    float sum = 0.0f;
#pragma unroll
    for (int l = 0; l < CB; ++l) sum += laneOfF32(squares, l);
    const float scale = 1.0f / (sqrt(sum) + NORM_EPS);
    for (int b = 0; b < blocks; ++b)
      WRITE_BLOCK(out, b, y, x, RNDV(TO_ACCV(READ_BLOCK_F32(in, b, y, x) * scale)));
  }
}

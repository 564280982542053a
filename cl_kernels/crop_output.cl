// One channel of a padded blocked tensor -> a dense row-major fp32 width × height plane
// (the network's padding cropped off). Host: host/ops/crop_output.cpp.
// Test: tests/ops/test_crop_output.cpp.
//
// Work-item: TW consecutive pixels of one output row; a pure gather of one lane per pixel.
// NDRange: (ceil(width / TW), height).
#ifndef TW
#define TW 8
#endif

__kernel void crop_plane(TENSOR_IN(in), int channel, __global float* out, int width, int height,
                         int pad_left, int pad_top) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  if (x0 >= width || y >= height) return;

  const size_t dst = (size_t)y * width;
  for (int p = 0; p < TW; ++p) {
    const int x = x0 + p;
    if (x >= width) break;
    out[dst + x] = READ_CHANNEL_F32(in, channel, y + pad_top, x + pad_left);
  }
}

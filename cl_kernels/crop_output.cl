// One channel of a padded blocked tensor -> a dense row-major fp32 width × height plane
// (the network's padding cropped off). Host: host/ops/crop_output.cpp.
// Test: tests/ops/test_crop_output.cpp.
//
// Work-item: TW consecutive pixels of one output row; a pure gather of one lane per pixel.
// NDRange: (ceil(width / TW), height).
#ifndef TW
#define TW 8
#endif

// The destination: by default a float buffer, rows out_pitch floats apart starting
// out_offset floats in (the library's dense plane: pitch = width, offset 0; or an
// application's buffer). DST_IMAGE: an image2d_t of CL_R CL_FLOAT texels (out_offset and
// out_pitch unused).
#if defined(DST_IMAGE)
#define DST_PARAM __write_only image2d_t out
#else
#define DST_PARAM __global float* out
#endif

__kernel void crop_plane(TENSOR_IN(in), int channel, DST_PARAM, ulong out_offset, int out_pitch,
                         int width, int height, int pad_left, int pad_top) {
  const int x0 = (int)get_global_id(0) * TW;
  const int y = (int)get_global_id(1);
  if (x0 >= width || y >= height) return;

#if !defined(DST_IMAGE)
  const size_t dst = out_offset + (size_t)y * out_pitch;
#endif
  for (int p = 0; p < TW; ++p) {
    const int x = x0 + p;
    if (x >= width) break;
    const float v = READ_CHANNEL_F32(in, channel, y + pad_top, x + pad_left);
#if defined(DST_IMAGE)
    write_imagef(out, (int2)(x, y), (float4)(v, 0.0f, 0.0f, 1.0f));
#else
    out[dst + x] = v;
#endif
  }
}

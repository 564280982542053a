// 8-bit host image -> 3-channel tensor (R, G, B; values 0..255), padded by edge
// replication. Host: host/ops/image_input.cpp. Test: tests/ops/test_image_input.cpp.
//
// The host hands the pixel format over as byte offsets (bpp, and where R, G and B sit in a
// pixel; gray has all three at 0), so one kernel serves every format without a switch.
// Work-item: TW consecutive output pixels of a row; each reads its clamped source pixel and
// writes the whole block, padding lanes (3..CB-1) as zeros.
// NDRange: (ceil(out_w / TW), out_h).
#ifndef TW
#define TW 8
#endif

// src: src_h rows of src_w * bpp bytes, tightly packed.
__kernel void image_to_tensor(__global const uchar* src, int src_w, int src_h, int bpp, int r_off,
                              int g_off, int b_off, TENSOR_OUT(out), int pad_left, int pad_top) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  if (x0 >= out_w || oy >= out_h) return;

  // Edge replication: a padded pixel takes the nearest source pixel.
  const int sy = clamp(oy - pad_top, 0, src_h - 1);
  __global const uchar* row = src + (size_t)sy * src_w * bpp;
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    __global const uchar* px = row + (size_t)clamp(ox - pad_left, 0, src_w - 1) * bpp;
    ACCV v = (ACCV)(0);
    v.s0 = px[r_off];
    v.s1 = px[g_off];
    v.s2 = px[b_off];
    WRITE_BLOCK(out, 0, oy, ox, v);
  }
}

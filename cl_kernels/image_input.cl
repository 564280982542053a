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

// The source: by default an 8-bit buffer, src_h rows of src_w · bpp bytes starting
// src_offset bytes in, src_pitch bytes apart (the library's staging buffer, or an
// application's buffer). SRC_IMAGE=1: an image2d_t of CL_UNORM_INT8 texels, =2: of
// CL_UNSIGNED_INT8 texels (an application's image; bpp and src_offset/src_pitch unused, R, G
// and B are lanes r_off, g_off, b_off of the texel as read_image returns it).
#if defined(SRC_IMAGE)
#define SRC_PARAM __read_only image2d_t src
#if SRC_IMAGE == 1
// unorm8 reads as n / 255: rint(x · 255) gives n back exactly.
#define SRC_TEXEL(x, y) convert_uint4_sat_rte(read_imagef(src, (int2)((x), (y))) * 255.0f)
#else
#define SRC_TEXEL(x, y) read_imageui(src, (int2)((x), (y)))
#endif
#else
#define SRC_PARAM __global const uchar* src
#endif

__kernel void image_to_tensor(SRC_PARAM, ulong src_offset, int src_pitch, int src_w, int src_h,
                              int bpp, int r_off, int g_off, int b_off, TENSOR_OUT(out),
                              int pad_left, int pad_top) {
  const int x0 = (int)get_global_id(0) * TW;
  const int oy = (int)get_global_id(1);
  if (x0 >= out_w || oy >= out_h) return;

  // Edge replication: a padded pixel takes the nearest source pixel.
  const int sy = clamp(oy - pad_top, 0, src_h - 1);
#if !defined(SRC_IMAGE)
  __global const uchar* row = src + src_offset + (size_t)sy * src_pitch;
#endif
  for (int p = 0; p < TW; ++p) {
    const int ox = x0 + p;
    if (ox >= out_w) break;
    const int sx = clamp(ox - pad_left, 0, src_w - 1);
    ACCV v = (ACCV)(0);
#if defined(SRC_IMAGE)
    uint texel[4];
    vstore4(SRC_TEXEL(sx, sy), 0, texel);
    v.s0 = texel[r_off];
    v.s1 = texel[g_off];
    v.s2 = texel[b_off];
#else
    __global const uchar* px = row + (size_t)sx * bpp;
    v.s0 = px[r_off];
    v.s1 = px[g_off];
    v.s2 = px[b_off];
#endif
    WRITE_BLOCK(out, 0, oy, ox, v);
  }
}

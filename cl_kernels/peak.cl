// Device peaks the bench compares every layer with: FMA throughput and memory bandwidth.
// Host: bench/banet_bench/peak.cpp. Test: tests/bench/ (the bench smoke test).
//
// peak_fma: a work-item runs 8 independent multiply-add chains of PEAK_VEC lanes for
// `iterations` steps (8 chains hide the FMA latency; the host tries several widths and
// keeps the fastest), unrolled. MAD_RAW as the network's kernels use it (common.clh): fma()
// where the device's FMA is native, else mad() (fma() is emulated in software on llvmpipe).
// x·a + b with a < 1 converges, so values stay normal. The sum is
// stored whole so the compiler cannot drop a chain or a lane. NDRange: (n work-items).
// peak_copy / peak_triad: streams of float4, one element per work-item. NDRange: (n4).
#ifndef PEAK_VEC
#define PEAK_VEC 8
#endif

#if PEAK_VEC == 1
#define VT float
#else
#define VT_CAT(n) float##n
#define VT_OF(n) VT_CAT(n)
#define VT VT_OF(PEAK_VEC)
#endif

__kernel void peak_fma(__global VT* out, int iterations, float a, float b) {
  const size_t gid = get_global_id(0);
  const float seed = (float)(gid & 255) * 1e-3f;
  VT x0 = (VT)(seed), x1 = (VT)(seed + 0.1f), x2 = (VT)(seed + 0.2f), x3 = (VT)(seed + 0.3f);
  VT x4 = (VT)(seed + 0.4f), x5 = (VT)(seed + 0.5f), x6 = (VT)(seed + 0.6f), x7 = (VT)(seed + 0.7f);
  const VT va = (VT)(a), vb = (VT)(b);
#pragma unroll 16
  for (int i = 0; i < iterations; ++i) {
    x0 = MAD_RAW(x0, va, vb);
    x1 = MAD_RAW(x1, va, vb);
    x2 = MAD_RAW(x2, va, vb);
    x3 = MAD_RAW(x3, va, vb);
    x4 = MAD_RAW(x4, va, vb);
    x5 = MAD_RAW(x5, va, vb);
    x6 = MAD_RAW(x6, va, vb);
    x7 = MAD_RAW(x7, va, vb);
  }
  const VT s = ((x0 + x1) + (x2 + x3)) + ((x4 + x5) + (x6 + x7));
  out[gid] = s;
}

__kernel void peak_copy(__global const float4* src, __global float4* dst, int n4) {
  const size_t i = get_global_id(0);
  if (i >= (size_t)n4) return;
  dst[i] = src[i];
}

__kernel void peak_triad(__global const float4* b, __global const float4* c, __global float4* a,
                         float s, int n4) {
  const size_t i = get_global_id(0);
  if (i >= (size_t)n4) return;
  a[i] = mad((float4)(s), c[i], b[i]);
}

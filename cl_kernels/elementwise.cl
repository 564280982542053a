// Elementwise binary ops on two tensors of one shape: out = act(a ⊙ b) or act(a + b)
// (guided excitation x ⊙ G; the hourglass merge ReLU(a + b)). out may be a or b (in place).
// Host: host/ops/elementwise.cpp. Test: tests/ops/test_elementwise.cpp.
//
// Same shape means the same blocked layout, so the tensors are flat arrays of n blocks.
// Work-item: TB consecutive blocks (CB lanes each) in registers. Padding lanes are
// computed like the others: 0·0 and act(0 + 0) stay 0 for the activations the host allows.
// NDRange: (ceil(n / TB)).
#ifndef TB
#define TB 4
#endif

__kernel void elementwise_mul(__global const FLT* a, __global const FLT* b, __global FLT* out,
                              int n, int act) {
  const size_t i0 = get_global_id(0) * TB;
  if (i0 >= (size_t)n) return;
  for (size_t i = i0; i < min(i0 + TB, (size_t)n); ++i)
    STOREV(activate(LOADV(a, i) * LOADV(b, i), act), out, i);
}

__kernel void elementwise_add(__global const FLT* a, __global const FLT* b, __global FLT* out,
                              int n, int act) {
  const size_t i0 = get_global_id(0) * TB;
  if (i0 >= (size_t)n) return;
  for (size_t i = i0; i < min(i0 + TB, (size_t)n); ++i)
    STOREV(activate(LOADV(a, i) + LOADV(b, i), act), out, i);
}

// Elementwise binary ops on two tensors of one shape: out = act(a ⊙ b) or act(a + b)
// (guided excitation x ⊙ G; the hourglass merge ReLU(a + b)), ACT a build macro; or with b
// one slice of the volume a (host/tensor/volume.h), broadcast over its depth (BANet-3D's
// excitation): row y of a takes row y mod b_h of b (y itself when the shapes match). With
// buffer storage out may be a or b (in place); images cannot be read and written by one
// kernel, so the host refuses aliasing there.
// Host: host/ops/elementwise.cpp. Test: tests/ops/test_elementwise.cpp.
//
// Work-item: one channel block × TB consecutive pixels of a row. Padding lanes are
// computed like the others: 0·0 and act(0 + 0) stay 0 for the activations the host allows.
// NDRange: (ceil(w / TB), h, blocks).
#ifndef TB
#define TB 4
#endif

#define ELEMENTWISE_KERNEL(name, OP)                                                        \
  __kernel void name(TENSOR_IN(a), TENSOR_IN(b), TENSOR_OUT(out), int blocks) {             \
    const int x0 = (int)get_global_id(0) * TB;                                              \
    const int y = (int)get_global_id(1);                                                    \
    const int blk = (int)get_global_id(2);                                                  \
    if (x0 >= out_w || y >= out_h || blk >= blocks) return;                                 \
    const int by = y % b_h;                                                                 \
    for (int x = x0; x < min(x0 + TB, out_w); ++x)                                          \
      WRITE_BLOCK(out, blk, y, x,                                                           \
                  activate(RNDV(OP(READ_BLOCK(a, blk, y, x), READ_BLOCK(b, blk, by, x))))); \
  }

#define MUL_OP(u, v) ((u) * (v))
#define ADD_OP(u, v) ((u) + (v))
ELEMENTWISE_KERNEL(elementwise_mul, MUL_OP)
ELEMENTWISE_KERNEL(elementwise_add, ADD_OP)

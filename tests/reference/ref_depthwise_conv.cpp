#include "tests/reference/ref_depthwise_conv.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> depthwiseConv3x3(const std::vector<float>& in, const Shape& s,
                                    const std::vector<float>& weight,
                                    const std::vector<float>& bias, int stride, ops::Activation act,
                                    const std::vector<float>& residual) {
  const int oh = (s.h - 1) / stride + 1;
  const int ow = (s.w - 1) / stride + 1;
  std::vector<float> out(static_cast<std::size_t>(s.c) * oh * ow);
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < oh; ++y)
      for (int x = 0; x < ow; ++x) {
        double sum = bias.empty() ? 0.0 : bias[c];
        for (int ky = 0; ky < 3; ++ky)
          for (int kx = 0; kx < 3; ++kx) {
            const int iy = y * stride - 1 + ky, ix = x * stride - 1 + kx;
            if (iy < 0 || iy >= s.h || ix < 0 || ix >= s.w) continue;
            sum += static_cast<double>(in[(static_cast<std::size_t>(c) * s.h + iy) * s.w + ix]) *
                   weight[(static_cast<std::size_t>(c) * 3 + ky) * 3 + kx];
          }
        const std::size_t o = (static_cast<std::size_t>(c) * oh + y) * ow + x;
        if (!residual.empty()) sum += residual[o];
        out[o] = static_cast<float>(activate(sum, act));
      }
  return out;
}

}  // namespace banet::ref

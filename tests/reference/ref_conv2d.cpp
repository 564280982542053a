#include "tests/reference/ref_conv2d.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> conv2d(const std::vector<float>& in, const Shape& s,
                          const std::vector<float>& weight, const std::vector<float>& bias,
                          int cout, int k, int stride, ops::Activation act,
                          const std::vector<float>& residual) {
  const int pad = k / 2;
  const int oh = (s.h + 2 * pad - k) / stride + 1;
  const int ow = (s.w + 2 * pad - k) / stride + 1;
  std::vector<float> out(static_cast<std::size_t>(cout) * oh * ow);
  for (int oc = 0; oc < cout; ++oc)
    for (int y = 0; y < oh; ++y)
      for (int x = 0; x < ow; ++x) {
        double sum = bias.empty() ? 0.0 : bias[oc];
        for (int ic = 0; ic < s.c; ++ic)
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx) {
              const int iy = y * stride - pad + ky, ix = x * stride - pad + kx;
              if (iy < 0 || iy >= s.h || ix < 0 || ix >= s.w) continue;
              sum += static_cast<double>(in[(static_cast<std::size_t>(ic) * s.h + iy) * s.w + ix]) *
                     weight[((static_cast<std::size_t>(oc) * s.c + ic) * k + ky) * k + kx];
            }
        const std::size_t o = (static_cast<std::size_t>(oc) * oh + y) * ow + x;
        if (!residual.empty()) sum += residual[o];
        out[o] = static_cast<float>(activate(sum, act));
      }
  return out;
}

}  // namespace banet::ref

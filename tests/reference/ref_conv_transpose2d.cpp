#include "tests/reference/ref_conv_transpose2d.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> convTranspose2d(const std::vector<float>& in, const Shape& s,
                                   const std::vector<float>& weight, const std::vector<float>& bias,
                                   int cout, int k, int stride, int padding, int output_padding,
                                   ops::Activation act, const std::vector<float>& residual) {
  const int oh = (s.h - 1) * stride - 2 * padding + k + output_padding;
  const int ow = (s.w - 1) * stride - 2 * padding + k + output_padding;
  std::vector<double> sum(static_cast<std::size_t>(cout) * oh * ow, 0.0);
  for (int ic = 0; ic < s.c; ++ic)
    for (int iy = 0; iy < s.h; ++iy)
      for (int ix = 0; ix < s.w; ++ix) {
        const double v = in[(static_cast<std::size_t>(ic) * s.h + iy) * s.w + ix];
        for (int oc = 0; oc < cout; ++oc)
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx) {
              const int oy = iy * stride - padding + ky, ox = ix * stride - padding + kx;
              if (oy < 0 || oy >= oh || ox < 0 || ox >= ow) continue;
              sum[(static_cast<std::size_t>(oc) * oh + oy) * ow + ox] +=
                  v * weight[((static_cast<std::size_t>(ic) * cout + oc) * k + ky) * k + kx];
            }
      }
  std::vector<float> out(sum.size());
  for (int oc = 0; oc < cout; ++oc)
    for (std::size_t i = 0; i < static_cast<std::size_t>(oh) * ow; ++i) {
      const std::size_t o = static_cast<std::size_t>(oc) * oh * ow + i;
      double v = sum[o] + (bias.empty() ? 0.0 : bias[oc]);
      if (!residual.empty()) v += residual[o];
      out[o] = static_cast<float>(activate(v, act));
    }
  return out;
}

}  // namespace banet::ref

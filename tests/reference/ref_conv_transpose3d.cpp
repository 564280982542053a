#include "tests/reference/ref_conv_transpose3d.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> convTranspose3d(const std::vector<float>& in, const VolumeShape& s,
                                   const std::vector<float>& weight, const std::vector<float>& bias,
                                   int cout, int k, int stride, int padding, ops::Activation act,
                                   const std::vector<float>& residual) {
  const auto outSize = [&](int n) { return (n - 1) * stride - 2 * padding + k; };
  const int od = outSize(s.d), oh = outSize(s.h), ow = outSize(s.w);
  const auto at = [](int c, int d, int y, int x, int dd, int hh, int ww) {
    return ((static_cast<std::size_t>(c) * dd + d) * hh + y) * ww + x;
  };
  // Each input value scatters into the k³ outputs its taps reach.
  std::vector<double> sum(static_cast<std::size_t>(cout) * od * oh * ow, 0.0);
  for (int ic = 0; ic < s.c; ++ic)
    for (int iz = 0; iz < s.d; ++iz)
      for (int iy = 0; iy < s.h; ++iy)
        for (int ix = 0; ix < s.w; ++ix) {
          const double v = in[at(ic, iz, iy, ix, s.d, s.h, s.w)];
          for (int oc = 0; oc < cout; ++oc)
            for (int kd = 0; kd < k; ++kd)
              for (int ky = 0; ky < k; ++ky)
                for (int kx = 0; kx < k; ++kx) {
                  const int oz = iz * stride - padding + kd, oy = iy * stride - padding + ky,
                            ox = ix * stride - padding + kx;
                  if (oz < 0 || oz >= od || oy < 0 || oy >= oh || ox < 0 || ox >= ow) continue;
                  sum[at(oc, oz, oy, ox, od, oh, ow)] +=
                      v * weight[at(ic * cout + oc, kd, ky, kx, k, k, k)];
                }
        }
  std::vector<float> out(sum.size());
  const std::size_t slice = static_cast<std::size_t>(od) * oh * ow;
  for (int oc = 0; oc < cout; ++oc)
    for (std::size_t i = 0; i < slice; ++i) {
      const std::size_t o = static_cast<std::size_t>(oc) * slice + i;
      double v = sum[o] + (bias.empty() ? 0.0 : bias[oc]);
      if (!residual.empty()) v += residual[o];
      out[o] = static_cast<float>(activate(v, act));
    }
  return out;
}

}  // namespace banet::ref

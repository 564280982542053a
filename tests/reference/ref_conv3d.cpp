#include "tests/reference/ref_conv3d.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> conv3d(const std::vector<float>& in, const VolumeShape& s,
                          const std::vector<float>& weight, const std::vector<float>& bias,
                          int cout, int k, int stride, ops::Activation act,
                          const std::vector<float>& residual) {
  const int pad = k / 2;
  const auto outSize = [&](int n) { return (n + 2 * pad - k) / stride + 1; };
  const int od = outSize(s.d), oh = outSize(s.h), ow = outSize(s.w);
  const auto at = [](int c, int d, int y, int x, int dd, int hh, int ww) {
    return ((static_cast<std::size_t>(c) * dd + d) * hh + y) * ww + x;
  };
  std::vector<float> out(static_cast<std::size_t>(cout) * od * oh * ow);
  for (int oc = 0; oc < cout; ++oc)
    for (int z = 0; z < od; ++z)
      for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
          double sum = bias.empty() ? 0.0 : bias[oc];
          for (int ic = 0; ic < s.c; ++ic)
            for (int kd = 0; kd < k; ++kd)
              for (int ky = 0; ky < k; ++ky)
                for (int kx = 0; kx < k; ++kx) {
                  const int iz = z * stride - pad + kd, iy = y * stride - pad + ky,
                            ix = x * stride - pad + kx;
                  if (iz < 0 || iz >= s.d || iy < 0 || iy >= s.h || ix < 0 || ix >= s.w) continue;
                  sum += static_cast<double>(in[at(ic, iz, iy, ix, s.d, s.h, s.w)]) *
                         weight[at(oc * s.c + ic, kd, ky, kx, k, k, k)];
                }
          const std::size_t o = at(oc, z, y, x, od, oh, ow);
          if (!residual.empty()) sum += residual[o];
          out[o] = static_cast<float>(activate(sum, act));
        }
  return out;
}

}  // namespace banet::ref

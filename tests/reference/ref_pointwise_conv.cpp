#include "tests/reference/ref_pointwise_conv.h"

#include <Eigen/Dense>

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> pointwiseConv(const std::vector<float>& in, const Shape& s,
                                 const std::vector<float>& weight, const std::vector<float>& bias,
                                 int cout, ops::Activation act,
                                 const std::vector<float>& residual) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int hw = s.h * s.w;
  // Both operands are row-major in NCHW: weight is cout×cin, the input cin×(H·W).
  const Eigen::MatrixXd w = Eigen::Map<const RowMajor>(weight.data(), cout, s.c).cast<double>();
  const Eigen::MatrixXd x = Eigen::Map<const RowMajor>(in.data(), s.c, hw).cast<double>();
  Eigen::MatrixXd y = w * x;
  if (!bias.empty())
    y.colwise() += Eigen::Map<const Eigen::VectorXf>(bias.data(), cout).cast<double>();
  if (!residual.empty()) y += Eigen::Map<const RowMajor>(residual.data(), cout, hw).cast<double>();
  std::vector<float> out(static_cast<std::size_t>(cout) * hw);
  for (int oc = 0; oc < cout; ++oc)
    for (int p = 0; p < hw; ++p)
      out[static_cast<std::size_t>(oc) * hw + p] = static_cast<float>(activate(y(oc, p), act));
  return out;
}

}  // namespace banet::ref

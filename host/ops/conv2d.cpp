#include "host/ops/conv2d.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/conv2d.cl
}

std::vector<float> packConvWeight(const std::vector<float>& w, int cout, int cin, int k, int cb) {
  const int cin_pad = ceilDiv(cin, cb) * cb;
  const int oblocks = ceilDiv(cout, cb);
  std::vector<float> out(static_cast<std::size_t>(oblocks) * k * k * cin_pad * cb, 0.0f);
  for (int oc = 0; oc < cout; ++oc)
    for (int ic = 0; ic < cin; ++ic)
      for (int ky = 0; ky < k; ++ky)
        for (int kx = 0; kx < k; ++kx) {
          const std::size_t dst =
              ((((static_cast<std::size_t>(oc / cb) * k + ky) * k + kx) * cin_pad + ic) * cb) +
              oc % cb;
          out[dst] = w[((static_cast<std::size_t>(oc) * cin + ic) * k + ky) * k + kx];
        }
  return out;
}

Conv2d::Conv2d(runtime::Runtime& rt, const Conv2dDesc& desc, const std::vector<float>& weight,
               const std::vector<float>& bias, const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  const std::string op = "conv2d";
  require(desc.cin > 0 && desc.cout > 0, op, "channel counts must be positive");
  require(desc.ksize == 1 || desc.ksize == 3 || desc.ksize == 5, op,
          "kernel size must be 1, 3 or 5, got " + std::to_string(desc.ksize));
  require(desc.stride == 1 || desc.stride == 2, op,
          "stride must be 1 or 2, got " + std::to_string(desc.stride));
  const std::size_t expected =
      static_cast<std::size_t>(desc.cout) * desc.cin * desc.ksize * desc.ksize;
  requireWeightCount(op, weight.size(), expected, "cout x cin x k x k");
  requireBiasCount(op, bias.size(), desc.cout);
  kernel_ = rt.kernel("conv2d", "conv2d", config, "-DTW=" + std::to_string(kTileWidth));
  weight_ =
      uploadValues(rt, packConvWeight(weight, desc.cout, desc.cin, desc.ksize, config.cb), config);
  if (!bias.empty()) bias_ = uploadValues(rt, padChannels(bias, desc.cout, config.cb), config);
}

Shape Conv2d::outputShape(const Shape& in) const {
  return {desc_.cout, convOutSize(in.h, desc_.ksize, desc_.stride),
          convOutSize(in.w, desc_.ksize, desc_.stride)};
}

void Conv2d::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                     const std::string& label) const {
  const std::string op = "conv2d";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.cin, own, out, epi, config_);
  const runtime::Buffer& residual = residualBuffer(epi);
  kernel_.setArgs(in.buffer(), in.shape().c, in.shape().h, in.shape().w, weight_, bias_, residual,
                  out.buffer(), epi.channel_offset, own.h, own.w, desc_.cout, desc_.ksize,
                  desc_.stride, static_cast<int>(desc_.act));
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, kTileWidth));
  rt_.launch(kernel_,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops

#include "host/ops/conv2d.h"

#include "host/ops/conv_transpose2d.h"

namespace banet::ops {
namespace {
constexpr int kCpuTileWidth = 4;  // TW in cl_kernels/conv2d.cl for CPU-class tiles
}

std::vector<float> packTapWeights(const std::vector<float>& w, int cout, int cin, int taps,
                                  int cb) {
  const int cin_pad = ceilDiv(cin, cb) * cb;
  const int oblocks = ceilDiv(cout, cb);
  std::vector<float> out(static_cast<std::size_t>(oblocks) * taps * cin_pad * cb, 0.0f);
  for (int oc = 0; oc < cout; ++oc)
    for (int ic = 0; ic < cin; ++ic)
      for (int t = 0; t < taps; ++t) {
        const std::size_t dst =
            ((static_cast<std::size_t>(oc / cb) * taps + t) * cin_pad + ic) * cb + oc % cb;
        out[dst] = w[(static_cast<std::size_t>(oc) * cin + ic) * taps + t];
      }
  return out;
}

runtime::Buffer uploadTapWeights(runtime::Runtime& rt, const std::vector<float>& w, int cout,
                                 int cin, int taps, bool transposed, const KernelConfig& config) {
  const int cb = config.cb;
  const std::size_t cin_pad = static_cast<std::size_t>(ceilDiv(cin, cb)) * cb;
  return uploadWeights(rt,
                       transposed ? packTransposedTapWeights(w, cin, cout, taps, cb)
                                  : packTapWeights(w, cout, cin, taps, cb),
                       cin_pad, config);
}

bool useWinograd(const Conv2dDesc& desc, const KernelConfig& config) {
  const bool eligible =
      desc.ksize == 3 && desc.stride == 1 && !desc.narrow_input && winogradSupports(config);
  if (!eligible || config.conv3x3 == Conv3x3::kDirect) return false;
  if (config.conv3x3 == Conv3x3::kWinograd) return true;
  // GPU-class tiles keep the direct kernel until the transform is measured on a GPU.
  return config.tiles == TileClass::kCpu && desc.cin >= kWinogradMinChannels &&
         desc.cout >= kWinogradMinChannels;
}

std::vector<float> packOneOutputWeight(const std::vector<float>& w, int cin, int k, int cb) {
  const int cin_pad = ceilDiv(cin, cb) * cb;
  const int taps = k * k;
  std::vector<float> out(static_cast<std::size_t>(taps) * cin_pad, 0.0f);
  for (int ic = 0; ic < cin; ++ic)
    for (int t = 0; t < taps; ++t)
      out[static_cast<std::size_t>(t) * cin_pad + ic] = w[static_cast<std::size_t>(ic) * taps + t];
  return out;
}

std::vector<float> packConvWeight(const std::vector<float>& w, int cout, int cin, int k, int cb) {
  return packTapWeights(w, cout, cin, k * k, cb);
}

Conv2d::Conv2d(runtime::Runtime& rt, const Conv2dDesc& desc, const std::vector<float>& weight,
               const std::vector<float>& bias, const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tileWidth(rt.resolve(config), kCpuTileWidth)) {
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
  require(!desc.narrow_input || desc.cin <= kNarrowBlock, op,
          "a narrow input has at most " + std::to_string(kNarrowBlock) + " channels, got " +
              std::to_string(desc.cin));
  if (useWinograd(desc, rt.resolve(config))) {
    winograd_ =
        std::make_unique<Conv2dWinograd>(rt, desc.cin, desc.cout, desc.act, weight, bias, config);
    return;
  }
  if (oneOutput())
    weight_ = uploadWeights(rt, packOneOutputWeight(weight, desc.cin, desc.ksize, config.cb),
                            static_cast<std::size_t>(ceilDiv(desc.cin, config.cb)), config);
  else
    weight_ =
        uploadTapWeights(rt, weight, desc.cout, desc.cin, desc.ksize * desc.ksize, false, config);
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& Conv2d::kernel(bool residual) const {
  KernelDefines defines{{"KSIZE", desc_.ksize}, {"STRIDE", desc_.stride}, {"TW", tile_width_}};
  const int in_cb = inputLayout().cb;
  if (in_cb != config_.cb) defines.set("IN_CB", in_cb);  // else IN_CB is CB: the same program
  return (oneOutput() ? one_out_kernels_ : kernels_)
      .get(rt_, config_, desc_.act, defines, residual);
}

KernelConfig Conv2d::inputLayout() const {
  return desc_.narrow_input ? narrowLayout(config_) : config_;
}

Shape Conv2d::outputShape(const Shape& in) const {
  return {desc_.cout, convOutSize(in.h, desc_.ksize, desc_.stride),
          convOutSize(in.w, desc_.ksize, desc_.stride)};
}

void Conv2d::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                     const std::string& label) const {
  if (winograd_) {  // it checks the arguments as below (never a narrow input)
    winograd_->enqueue(in, out, epi, label);
    return;
  }
  const std::string op = "conv2d";
  const Shape own = outputShape(in.shape());
  requireTensor(in, op, "input", {desc_.cin, in.shape().h, in.shape().w}, inputLayout());
  requireOutput(out, epi, own, op, config_, {&in, epi.residual});
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, tile_width_));
  if (oneOutput()) {
    k.setArgs(in.arg(), in.shape().c, weight_, bias_, residualArg(epi, in), out.arg(),
              epi.channel_offset);
    rt_.launch(k, runtime::Range(tiles, static_cast<std::size_t>(own.h), 1),
               localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
    return;
  }
  k.setArgs(in.arg(), in.shape().c, 1, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, desc_.cout, 1);  // depths 1: a plane
  rt_.launch(k,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops

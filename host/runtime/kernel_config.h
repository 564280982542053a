// The compile-time form every kernel family is built in: precision, tensor storage, channel
// block, multiply-add and tile class. One kernel source serves every combination through the
// macros of cl_kernels/common.clh; the build options are assembled here and nowhere else.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace banet {

enum class Precision {
  kF32,         // fp32 storage, fp32 arithmetic
  kF16Storage,  // fp16 storage (vload_half/vstore_half or half images), fp32 arithmetic
  kF16,         // fp16 storage and fp16 arithmetic (cl_khr_fp16); softmax, regression and
                // the upsampling weights stay fp32
};

// Where tensors live: a channel-blocked buffer [C/CB][H][W][CB], or an RGBA image2d of
// width ceil(C/4)·W and height H (texel (b·W + x, y) = channels 4b..4b+3 of pixel (y, x));
// images need CB = 4.
enum class Storage { kBuffer, kImage };

// fma() where the device has a native fused multiply-add (CL_FP_FMA in
// CL_DEVICE_SINGLE_FP_CONFIG), mad() where fma would be emulated in software.
enum class MulAdd { kAuto, kFma, kMad };

// Work-item tiles and work-group sizes: CPU-class (a few long-running work-items with wide
// register tiles, fixed local sizes) or GPU-class (many work-items with small tiles, local
// sizes from the device). kAuto: from the device (Runtime::resolve).
enum class TileClass { kAuto, kCpu, kGpu };

// The algorithm of the dense 3×3 stride-1 convolutions: direct (cl_kernels/conv2d.cl) or
// Winograd F(2×2, 3×3) or F(4×4, 3×3) (cl_kernels/conv2d_winograd.cl, fp32 arithmetic
// only). kAuto: where it was measured faster (ops::Conv2d, host/ops/conv2d.cpp).
enum class Conv3x3 { kAuto, kDirect, kWinograd };

struct KernelConfig {
  Precision precision = Precision::kF32;
  // Channel block: the innermost tensor dimension and the vector width of the kernels.
  int cb = 8;
  Storage storage = Storage::kBuffer;
  MulAdd muladd = MulAdd::kAuto;
  TileClass tiles = TileClass::kAuto;
  Conv3x3 conv3x3 = Conv3x3::kAuto;
  // kF16 on a device without cl_khr_fp16, for testing: fp32 arithmetic with every
  // multiply-add, epilogue and stored value rounded to half (cl_kernels/common.clh, RND).
  bool fp16_emulated = false;

  // Throws InvalidArgument for a combination no kernel is built for.
  void validate() const;
  bool halfStorage() const { return precision != Precision::kF32; }
  std::size_t storageBytes() const { return halfStorage() ? 2 : 4; }
  // e.g. "f32_cb8", "f16s_cb4_img", "f16e_cb8_gpu": test names, bench output, cache keys.
  std::string name() const;
  // Tensors of `o` can be read by kernels of this config (precision, cb and storage agree).
  bool sameFormat(const KernelConfig& o) const {
    return precision == o.precision && cb == o.cb && storage == o.storage;
  }
  bool operator==(const KernelConfig& o) const {
    return sameFormat(o) && muladd == o.muladd && tiles == o.tiles && conv3x3 == o.conv3x3 &&
           fp16_emulated == o.fp16_emulated;
  }
  bool operator!=(const KernelConfig& o) const { return !(*this == o); }
};

// Narrow tensors: one of at most kNarrowBlock channels (a graph's input images and its
// disparity, full resolution) is held in blocks of kNarrowBlock lanes whatever the config's
// cb, so a 3-channel image at cb 16 takes 4 lanes a pixel, not 16. Its layout is
// narrowLayout(config): the config with that cb (the config itself with images, whose
// texels are 4 lanes, or with cb 4). Kernels that read or write such a tensor beside
// tensors of the config's own cb are told so by a macro (IN_NARROW, OUT_NARROW).
constexpr int kNarrowBlock = 4;
KernelConfig narrowLayout(const KernelConfig& config);

const char* precisionName(Precision p);  // "fp32", "fp16-storage", "fp16"
const char* storageName(Storage s);      // "buffer", "image"
const char* mulAddName(MulAdd m);        // "auto", "fma", "mad"
const char* tileClassName(TileClass t);  // "auto", "cpu", "gpu"
const char* conv3x3Name(Conv3x3 a);      // "auto", "direct", "winograd"

// Applies a comma-separated override spec to `base`: presets "gpu" (cb=4, storage=image,
// tiles=gpu) and "cpu" (cb=16, storage=buffer, tiles=cpu), and key=value pairs: cb=4|8|16,
// storage=buffer|image, precision=fp32|fp16-storage|fp16|fp16-emulated, muladd=fma|mad|auto,
// tiles=cpu|gpu|auto, conv3x3=direct|winograd|auto. Throws InvalidArgument naming the bad
// item. Empty: `base`.
KernelConfig parseConfigSpec(const std::string& spec, KernelConfig base);

// Per-op specialisation: values constant for a layer (kernel size, stride, activation, tile
// width, ...) become macros so loops unroll and branches fold. Kept sorted by name, so the
// same set always gives the same option string (and the same program-cache key).
class KernelDefines {
 public:
  KernelDefines() = default;
  KernelDefines(std::initializer_list<std::pair<std::string, long>> values);
  KernelDefines& set(const std::string& name, long value);
  const std::vector<std::pair<std::string, long>>& values() const { return values_; }

 private:
  std::vector<std::pair<std::string, long>> values_;
};

// The option string of one program (Runtime::program adds -cl-std): the config's macros (FLT, ACC,
// CB, STORAGE_IMAGE, USE_FMA, ...) and the op's defines. `config` must be resolved (no kAuto).
std::string kernelBuildOptions(const KernelConfig& config, const KernelDefines& defines);

}  // namespace banet

#include "host/api/arguments.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "host/api/enum_value.h"
#include "host/api/struct_versions.h"
#include "host/runtime/cl_error.h"

namespace banet::api {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

std::string deviceSpec(const banet_options& o) {
  switch (enumValue(o.device)) {
    case BANET_DEVICE_AUTO:
      return {};  // env BANET_DEVICE, else auto
    case BANET_DEVICE_CPU:
      return "cpu";
    case BANET_DEVICE_GPU:
      return "gpu";
    case BANET_DEVICE_EXPLICIT:
      require(o.platform_index >= 0 && o.device_index >= 0,
              "options->platform_index " + std::to_string(o.platform_index) + " and device_index " +
                  std::to_string(o.device_index) + " must not be negative");
      return std::to_string(o.platform_index) + ":" + std::to_string(o.device_index);
    default:
      throw InvalidArgument("options->device " + std::to_string(enumValue(o.device)) +
                            " is not a banet_device_kind");
  }
}

Precision precisionOf(const banet_options& o) {
  switch (enumValue(o.precision)) {
    case BANET_PRECISION_FP32:
      return Precision::kF32;
    case BANET_PRECISION_FP16_STORAGE:
      return Precision::kF16Storage;
    case BANET_PRECISION_FP16:
      return Precision::kF16;
    default:
      throw InvalidArgument("options->precision " + std::to_string(enumValue(o.precision)) +
                            " is not a banet_precision");
  }
}

std::optional<Storage> storageOf(const banet_options& o) {
  switch (enumValue(o.storage)) {
    case BANET_STORAGE_AUTO:
      return std::nullopt;
    case BANET_STORAGE_BUFFER:
      return Storage::kBuffer;
    case BANET_STORAGE_IMAGE:
      return Storage::kImage;
    default:
      throw InvalidArgument("options->storage " + std::to_string(enumValue(o.storage)) +
                            " is not a banet_storage");
  }
}

std::optional<MulAdd> mulAddOf(const banet_options& o) {
  switch (enumValue(o.muladd)) {
    case BANET_MULADD_AUTO:
      return std::nullopt;
    case BANET_MULADD_FMA:
      return MulAdd::kFma;
    case BANET_MULADD_MAD:
      return MulAdd::kMad;
    default:
      throw InvalidArgument("options->muladd " + std::to_string(enumValue(o.muladd)) +
                            " is not a banet_muladd");
  }
}

std::optional<TileClass> tilesOf(const banet_options& o) {
  switch (enumValue(o.tiles)) {
    case BANET_TILES_AUTO:
      return std::nullopt;
    case BANET_TILES_CPU:
      return TileClass::kCpu;
    case BANET_TILES_GPU:
      return TileClass::kGpu;
    default:
      throw InvalidArgument("options->tiles " + std::to_string(enumValue(o.tiles)) +
                            " is not a banet_tiles");
  }
}

// Whether `spec` sets the channel block / the storage itself (it gives one result from
// bases that differ there).
bool specSetsCb(const std::string& spec, KernelConfig base) {
  base.cb = 4;
  const int a = parseConfigSpec(spec, base).cb;
  base.cb = 16;
  return a == parseConfigSpec(spec, base).cb;
}

bool specSetsStorage(const std::string& spec, KernelConfig base) {
  base.storage = Storage::kBuffer;
  const Storage a = parseConfigSpec(spec, base).storage;
  base.storage = Storage::kImage;
  return a == parseConfigSpec(spec, base).storage;
}

}  // namespace

void requireStructSize(std::size_t struct_size, std::size_t known, const char* what) {
  require(struct_size >= known, std::string(what) + "->struct_size " + std::to_string(struct_size) +
                                    " is smaller than the " + std::to_string(known) +
                                    " bytes of this version's struct (" +
                                    "call its _init function or set sizeof)");
}

void requireStructSize(std::size_t struct_size, std::initializer_list<std::size_t> earlier,
                       std::size_t known, const char* what) {
  if (struct_size >= known) return;
  std::string sizes;
  for (std::size_t size : earlier) {
    if (struct_size == size) return;
    sizes += (sizes.empty() ? "" : ", ") + std::to_string(size);
  }
  throw InvalidArgument(std::string(what) + "->struct_size " + std::to_string(struct_size) +
                        " is neither an earlier version's struct (" + sizes +
                        " bytes) nor at least the " + std::to_string(known) +
                        " bytes of this version's (call its _init function or set sizeof)");
}

ContextOptions contextOptions(const banet_options* options) {
  banet_options o;
  banet_options_init(&o);
  if (options != nullptr) {
    requireStructSize(options->struct_size, {kOptionsSizeV0_1, kOptionsSizeWithConfig},
                      sizeof(banet_options), "options");
    // The fields this version knows and the caller's struct holds; the rest keep the
    // defaults of banet_options_init.
    std::memcpy(&o, options, std::min(options->struct_size, sizeof(o)));
    o.struct_size = sizeof(o);
  }
  ContextOptions out;
  out.runtime.device = deviceSpec(o);
  out.runtime.profiling = o.profiling != 0;
  if (o.cache_dir != nullptr) out.runtime.cache_dir = o.cache_dir;
  ConfigRequest& c = out.config;
  c.precision = precisionOf(o);
  require(
      o.channel_block == 0 || o.channel_block == 4 || o.channel_block == 8 || o.channel_block == 16,
      "options->channel_block " + std::to_string(o.channel_block) + " is not 0 (auto), 4, 8 or 16");
  c.cb = o.channel_block;
  c.storage = storageOf(o);
  c.muladd = mulAddOf(o);
  c.tiles = tilesOf(o);
  out.max_frames_in_flight =
      o.max_frames_in_flight == 0 ? kDefaultFramesInFlight : o.max_frames_in_flight;
  require(out.max_frames_in_flight >= 1 && out.max_frames_in_flight <= kMaxFramesInFlight,
          "options->max_frames_in_flight " + std::to_string(o.max_frames_in_flight) +
              " is not 0 (the default, " + std::to_string(kDefaultFramesInFlight) + ") or 1 .. " +
              std::to_string(kMaxFramesInFlight));
  if (o.config != nullptr) {
    c.spec = o.config;
    try {
      (void)parseConfigSpec(c.spec, {});  // the syntax, before a device is opened
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("options->config: ") + e.what());
    }
  }
  return out;
}

KernelConfig requestedConfig(const KernelConfig& base, const ConfigRequest& request) {
  KernelConfig c = base;
  c.precision = request.precision;
  c.fp16_emulated = false;
  // Where an explicit channel block and storage came from, for the conflict's message.
  std::string cb_from, storage_from;
  if (request.cb != 0) {
    c.cb = request.cb;
    cb_from = "options->channel_block";
  }
  if (request.storage) {
    c.storage = *request.storage;
    storage_from = std::string("options->storage ") +
                   (c.storage == Storage::kImage ? "BANET_STORAGE_IMAGE" : "BANET_STORAGE_BUFFER");
  }
  if (request.muladd) c.muladd = *request.muladd;
  if (request.tiles) c.tiles = *request.tiles;
  if (!request.spec.empty()) {
    const std::string from = "options->config '" + request.spec + "'";
    if (specSetsCb(request.spec, c)) cb_from = from;
    if (specSetsStorage(request.spec, c)) storage_from = from;
    c = parseConfigSpec(request.spec, c);
  }
  if (c.storage == Storage::kImage && c.cb != 4) {
    if (!cb_from.empty() && !storage_from.empty()) {
      const std::string cb = "channel block " + std::to_string(c.cb);
      throw InvalidArgument(
          "image storage holds 4 channels per texel and needs channel block 4, but " +
          (cb_from == storage_from
               ? cb_from + " asks for images with " + cb
               : storage_from + " asks for images and " + cb_from + " for " + cb) +
          " (use channel block 4 or auto, or buffer storage)");
    }
    if (!storage_from.empty())
      c.cb = 4;  // auto channel block with images
    else if (!cb_from.empty())
      c.storage = Storage::kBuffer;  // auto storage with a channel block images cannot hold
  }
  c.validate();
  return c;
}

ops::PixelFormat pixelFormat(const banet_pixel_format& field, const std::string& name) {
  const int format = enumValue(field);
  require(format >= BANET_PIXEL_RGB8 && format <= BANET_PIXEL_GRAY8,
          name + " has pixel format " + std::to_string(format) + ", not a banet_pixel_format");
  return static_cast<ops::PixelFormat>(format);
}

void requireImageSize(int width, int height, const std::string& name) {
  require(width >= kMinImageSide && height >= kMinImageSide && width <= kMaxImageSide &&
              height <= kMaxImageSide,
          name + " is " + std::to_string(width) + "x" + std::to_string(height) +
              "; each side must be " + std::to_string(kMinImageSide) + " to " +
              std::to_string(kMaxImageSide) + " pixels");
}

ops::HostImage hostImage(const banet_image* image, const char* which) {
  const std::string name = std::string(which) + " image";
  require(image != nullptr, name + " is NULL");
  const ops::PixelFormat format = pixelFormat(image->format, name);
  requireImageSize(image->width, image->height, name);
  require(image->data != nullptr, name + " data is NULL");
  ops::HostImage host;
  host.width = image->width;
  host.height = image->height;
  host.stride = image->stride;
  host.format = format;
  host.data = image->data;
  const std::ptrdiff_t row =
      static_cast<std::ptrdiff_t>(image->width) * ops::bytesPerPixel(host.format);
  require(image->stride >= row, name + " stride " + std::to_string(image->stride) +
                                    " is less than a row of " + std::to_string(image->width) + " " +
                                    ops::pixelFormatName(host.format) + " pixels (" +
                                    std::to_string(row) + " bytes)");
  return host;
}

void requireSameSize(const ops::HostImage& left, const ops::HostImage& right) {
  require(left.width == right.width && left.height == right.height,
          "left image is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right image is " + std::to_string(right.width) + "x" +
              std::to_string(right.height) + "; they must have one size");
}

model::NetworkOutputs outputPlanes(const banet_outputs* outputs, int width) {
  require(outputs != nullptr, "outputs is NULL");
  requireStructSize(outputs->struct_size, sizeof(banet_outputs), "outputs");
  require(outputs->disparity.data != nullptr,
          "outputs->disparity.data is NULL (the disparity is required)");
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width) * sizeof(float);
  model::NetworkOutputs planes;
  const struct {
    const banet_plane& in;
    model::OutputPlane& out;
    const char* name;
  } all[] = {{outputs->disparity, planes.disparity, "disparity"},
             {outputs->confidence, planes.confidence, "confidence"},
             {outputs->attention, planes.attention, "attention"}};
  for (const auto& p : all) {
    if (p.in.data == nullptr) continue;  // not wanted
    require(p.in.stride >= row, std::string("outputs->") + p.name + ".stride " +
                                    std::to_string(p.in.stride) + " is less than a row of " +
                                    std::to_string(width) + " floats (" + std::to_string(row) +
                                    " bytes)");
    p.out = {p.in.data, p.in.stride};
  }
  return planes;
}

}  // namespace banet::api

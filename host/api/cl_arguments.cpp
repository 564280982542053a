#include "host/api/cl_arguments.h"

#include <string>

#include "host/api/arguments.h"
#include "host/runtime/cl_error.h"
#include "host/runtime/opencl.h"

namespace banet::api {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

template <typename T>
T memInfo(cl_mem mem, cl_mem_info what, const std::string& name) {
  T value{};
  const cl_int err = clGetMemObjectInfo(mem, what, sizeof(value), &value, nullptr);
  require(err == CL_SUCCESS,
          name + " is not a valid cl_mem (clGetMemObjectInfo: " + clErrorName(err) + ")");
  return value;
}

template <typename T>
T imageInfo(cl_mem mem, cl_image_info what, const std::string& name) {
  T value{};
  const cl_int err = clGetImageInfo(mem, what, sizeof(value), &value, nullptr);
  require(err == CL_SUCCESS, name + ": clGetImageInfo failed (" + clErrorName(err) + ")");
  return value;
}

// The type of `mem` after checking it belongs to `context`.
cl_mem_object_type checkedType(cl_mem mem, cl_context context, const std::string& name) {
  require(mem != nullptr, name + " is NULL");
  const cl_mem_object_type type = memInfo<cl_mem_object_type>(mem, CL_MEM_TYPE, name);
  require(memInfo<cl_context>(mem, CL_MEM_CONTEXT, name) == context,
          name + " belongs to another OpenCL context than the BANet-CL context's");
  require(type == CL_MEM_OBJECT_BUFFER || type == CL_MEM_OBJECT_IMAGE2D,
          name + " is neither a buffer nor an image2d (CL_MEM_TYPE " + std::to_string(type) + ")");
  return type;
}

void checkImageSize(cl_mem mem, int width, int height, const std::string& name) {
  const std::size_t w = imageInfo<std::size_t>(mem, CL_IMAGE_WIDTH, name);
  const std::size_t h = imageInfo<std::size_t>(mem, CL_IMAGE_HEIGHT, name);
  require(w == static_cast<std::size_t>(width) && h == static_cast<std::size_t>(height),
          name + " is a " + std::to_string(w) + "x" + std::to_string(h) + " image; the pair is " +
              std::to_string(width) + "x" + std::to_string(height));
}

// A buffer of `bytes_per_row` bytes per row at offset + r · pitch must hold every row.
void checkBufferSize(cl_mem mem, std::size_t offset, std::size_t pitch, std::size_t row_bytes,
                     int height, const std::string& name) {
  const std::size_t size = memInfo<std::size_t>(mem, CL_MEM_SIZE, name);
  const std::size_t needed = offset + pitch * static_cast<std::size_t>(height - 1) + row_bytes;
  require(size >= needed, name + " holds " + std::to_string(size) + " bytes; rows of " +
                              std::to_string(row_bytes) + " bytes, " + std::to_string(pitch) +
                              " apart from offset " + std::to_string(offset) + " need " +
                              std::to_string(needed));
}

ops::DevicePlane devicePlane(const banet_cl_plane& plane, int width, int height, cl_context context,
                             const std::string& name) {
  ops::DevicePlane out;
  out.memory = plane.memory;
  const cl_mem_object_type type = checkedType(plane.memory, context, name + ".memory");
  const cl_mem_flags flags = memInfo<cl_mem_flags>(plane.memory, CL_MEM_FLAGS, name + ".memory");
  require((flags & CL_MEM_READ_ONLY) == 0,
          name + ".memory is CL_MEM_READ_ONLY: the library writes it");
  const std::size_t row = static_cast<std::size_t>(width) * sizeof(float);
  if (type == CL_MEM_OBJECT_IMAGE2D) {
    out.image = true;
    require(plane.row_pitch == 0 && plane.offset == 0,
            name + ": row_pitch and offset must be 0 for an image");
    const cl_image_format f = imageInfo<cl_image_format>(plane.memory, CL_IMAGE_FORMAT, name);
    require(f.image_channel_order == CL_R && f.image_channel_data_type == CL_FLOAT,
            name + ".memory must be a CL_R / CL_FLOAT image (channel order " +
                std::to_string(f.image_channel_order) + ", type " +
                std::to_string(f.image_channel_data_type) + ")");
    checkImageSize(plane.memory, width, height, name + ".memory");
    return out;
  }
  out.pitch = plane.row_pitch == 0 ? row : plane.row_pitch;
  out.offset = plane.offset;
  require(out.pitch % 4 == 0 && out.offset % 4 == 0,
          name + ": row_pitch " + std::to_string(out.pitch) + " and offset " +
              std::to_string(out.offset) + " must be multiples of 4 bytes (floats)");
  require(out.pitch >= row, name + ".row_pitch " + std::to_string(out.pitch) +
                                " is less than a row of " + std::to_string(width) + " floats");
  checkBufferSize(plane.memory, out.offset, out.pitch, row, height, name + ".memory");
  return out;
}

}  // namespace

ops::DeviceImage deviceImage(const banet_cl_image* image, const char* which, cl_context context) {
  const std::string name = std::string(which) + " image";
  require(image != nullptr, name + " is NULL");
  ops::DeviceImage out;
  out.format = pixelFormat(image->format, name);
  requireImageSize(image->width, image->height, name);
  const int format = static_cast<int>(out.format);
  out.memory = image->memory;
  out.width = image->width;
  out.height = image->height;
  const cl_mem_object_type type = checkedType(image->memory, context, name + " memory");
  if (type == CL_MEM_OBJECT_IMAGE2D) {
    out.image = true;
    require(image->row_pitch == 0 && image->offset == 0,
            name + ": row_pitch and offset must be 0 for an image");
    const cl_image_format f = imageInfo<cl_image_format>(image->memory, CL_IMAGE_FORMAT, name);
    const bool order_ok = (f.image_channel_order == CL_RGBA && format == BANET_PIXEL_RGBA8) ||
                          (f.image_channel_order == CL_BGRA && format == BANET_PIXEL_BGRA8) ||
                          (f.image_channel_order == CL_R && format == BANET_PIXEL_GRAY8);
    require(order_ok, name +
                          ": an image's channel order must be CL_RGBA, CL_BGRA or CL_R with "
                          "format RGBA8, BGRA8 or GRAY8 (channel order " +
                          std::to_string(f.image_channel_order) + ", format " +
                          ops::pixelFormatName(out.format) + ")");
    require(
        f.image_channel_data_type == CL_UNORM_INT8 || f.image_channel_data_type == CL_UNSIGNED_INT8,
        name + ": an image's data type must be CL_UNORM_INT8 or CL_UNSIGNED_INT8 (it is " +
            std::to_string(f.image_channel_data_type) + ")");
    out.unorm = f.image_channel_data_type == CL_UNORM_INT8;
    // read_image returns R, G, B in lanes 0, 1, 2 whatever the order; CL_R has one.
    if (f.image_channel_order == CL_R) out.r_lane = out.g_lane = out.b_lane = 0;
    checkImageSize(image->memory, image->width, image->height, name + " memory");
    return out;
  }
  const std::size_t row = static_cast<std::size_t>(image->width) * ops::bytesPerPixel(out.format);
  out.pitch = image->row_pitch == 0 ? row : image->row_pitch;
  out.offset = image->offset;
  require(out.pitch >= row, name + " row_pitch " + std::to_string(out.pitch) +
                                " is less than a row of " + std::to_string(image->width) + " " +
                                ops::pixelFormatName(out.format) + " pixels (" +
                                std::to_string(row) + " bytes)");
  checkBufferSize(image->memory, out.offset, out.pitch, row, image->height, name + " memory");
  return out;
}

model::Network::DeviceOutputs devicePlanes(const banet_cl_outputs* outputs, int width, int height,
                                           cl_context context) {
  require(outputs != nullptr, "outputs is NULL");
  requireStructSize(outputs->struct_size, sizeof(banet_cl_outputs), "outputs");
  require(outputs->disparity.memory != nullptr,
          "outputs->disparity.memory is NULL (the disparity is required)");
  model::Network::DeviceOutputs planes;
  planes.disparity = devicePlane(outputs->disparity, width, height, context, "outputs->disparity");
  if (outputs->confidence.memory != nullptr)
    planes.confidence =
        devicePlane(outputs->confidence, width, height, context, "outputs->confidence");
  if (outputs->attention.memory != nullptr)
    planes.attention =
        devicePlane(outputs->attention, width, height, context, "outputs->attention");
  return planes;
}

}  // namespace banet::api

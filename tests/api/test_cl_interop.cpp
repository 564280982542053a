// Tests of include/banet/banet_cl.h: BANet-CL on the application's own OpenCL context,
// queue, buffers and images. Results must be bit-identical to banet_compute on the same
// pixels (same device, same kernels), wait lists must hold the pass back, the objects the
// application releases early must stay alive for the library, and every bad object must be
// a clean status with a message.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "banet/banet.h"
#include "banet/banet_cl.h"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

#define CL_OK(call) ASSERT_EQ((call), CL_SUCCESS) << #call

// The device a default banet_create picks, found through its queue, and a context and
// queue of the test's own on it.
class AppOpenCl {
 public:
  explicit AppOpenCl(cl_command_queue_properties props = 0) {
    ContextPtr reference = createContext();
    cl_command_queue queue = nullptr;
    EXPECT_EQ(banet_get_cl_queue(reference.get(), &queue), BANET_OK) << banet_last_error();
    EXPECT_EQ(clGetCommandQueueInfo(queue, CL_QUEUE_DEVICE, sizeof(device), &device, nullptr),
              CL_SUCCESS);
    cl_int err = CL_SUCCESS;
    context = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
    EXPECT_EQ(err, CL_SUCCESS);
    this->queue = clCreateCommandQueue(context, device, props, &err);
    EXPECT_EQ(err, CL_SUCCESS);
  }
  ~AppOpenCl() {
    for (cl_mem m : mems) clReleaseMemObject(m);
    if (queue != nullptr) clReleaseCommandQueue(queue);
    if (context != nullptr) clReleaseContext(context);
  }
  AppOpenCl(const AppOpenCl&) = delete;
  AppOpenCl& operator=(const AppOpenCl&) = delete;

  bool images() const {
    cl_bool support = CL_FALSE;
    clGetDeviceInfo(device, CL_DEVICE_IMAGE_SUPPORT, sizeof(support), &support, nullptr);
    return support == CL_TRUE;
  }
  cl_mem buffer(std::size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE,
                const void* src = nullptr) {
    cl_int err = CL_SUCCESS;
    cl_mem m = clCreateBuffer(context, flags | (src != nullptr ? CL_MEM_COPY_HOST_PTR : 0), bytes,
                              const_cast<void*>(src), &err);
    EXPECT_EQ(err, CL_SUCCESS);
    mems.push_back(m);
    return m;
  }
  cl_mem image(int w, int h, cl_channel_order order, cl_channel_type type, const void* src,
               cl_mem_flags flags = CL_MEM_READ_WRITE) {
    const cl_image_format format = {order, type};
    cl_image_desc desc{};
    desc.image_type = CL_MEM_OBJECT_IMAGE2D;
    desc.image_width = static_cast<std::size_t>(w);
    desc.image_height = static_cast<std::size_t>(h);
    cl_int err = CL_SUCCESS;
    cl_mem m = clCreateImage(context, flags | (src != nullptr ? CL_MEM_COPY_HOST_PTR : 0), &format,
                             &desc, const_cast<void*>(src), &err);
    EXPECT_EQ(err, CL_SUCCESS) << "clCreateImage " << order << "/" << type;
    mems.push_back(m);
    return m;
  }
  std::vector<float> readPlane(cl_mem m, int w, int h, std::size_t pitch = 0,
                               std::size_t offset = 0) {
    if (pitch == 0) pitch = static_cast<std::size_t>(w) * sizeof(float);
    std::vector<float> all((offset + pitch * h) / sizeof(float));
    EXPECT_EQ(clEnqueueReadBuffer(queue, m, CL_TRUE, 0, all.size() * sizeof(float), all.data(), 0,
                                  nullptr, nullptr),
              CL_SUCCESS);
    std::vector<float> dense;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) dense.push_back(all[(offset + y * pitch) / sizeof(float) + x]);
    return dense;
  }
  std::vector<float> readImagePlane(cl_mem m, int w, int h) {
    std::vector<float> dense(static_cast<std::size_t>(w) * h);
    const std::size_t origin[3] = {0, 0, 0};
    const std::size_t region[3] = {static_cast<std::size_t>(w), static_cast<std::size_t>(h), 1};
    EXPECT_EQ(clEnqueueReadImage(queue, m, CL_TRUE, origin, region, 0, 0, dense.data(), 0, nullptr,
                                 nullptr),
              CL_SUCCESS);
    return dense;
  }

  cl_device_id device = nullptr;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;
  std::vector<cl_mem> mems;
};

banet_cl_objects objectsOf(const AppOpenCl& app, bool with_queue = true) {
  banet_cl_objects o;
  banet_cl_objects_init(&o);
  o.context = app.context;
  o.device = app.device;
  o.queue = with_queue ? app.queue : nullptr;
  return o;
}

ContextPtr createOn(const AppOpenCl& app, bool with_queue = true) {
  const banet_cl_objects o = objectsOf(app, with_queue);
  banet_context* context = nullptr;
  EXPECT_EQ(banet_create_cl(weightsPath().c_str(), nullptr, &o, &context), BANET_OK)
      << banet_last_error();
  return ContextPtr(context);
}

// The fixture pair as RGBA8 (alpha 255) and what banet_compute gives for it.
struct Reference {
  Pair pair = fixture("64x96").pair;
  std::vector<std::uint8_t> left_rgba, right_rgba, left_gray, right_gray;
  std::vector<float> disparity, confidence, attention, gray_disparity;
  Reference() {
    for (int i = 0; i < pair.width * pair.height; ++i)
      for (int side = 0; side < 2; ++side) {
        const std::vector<std::uint8_t>& rgb = side == 0 ? pair.left : pair.right;
        std::vector<std::uint8_t>& rgba = side == 0 ? left_rgba : right_rgba;
        rgba.insert(rgba.end(), {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], 255});
        (side == 0 ? left_gray : right_gray).push_back(rgb[3 * i + 1]);
      }
    ContextPtr context = createContext();
    Plane d(pair.width, pair.height), c(pair.width, pair.height), a(pair.width, pair.height);
    banet_outputs out;
    banet_outputs_init(&out);
    out.disparity = d.plane();
    out.confidence = c.plane();
    out.attention = a.plane();
    banet_image l = pair.leftImage(), r = pair.rightImage();
    EXPECT_EQ(banet_compute(context.get(), &l, &r, &out), BANET_OK) << banet_last_error();
    disparity = d.dense();
    confidence = c.dense();
    attention = a.dense();
    l.format = r.format = BANET_PIXEL_GRAY8;
    l.stride = r.stride = pair.width;
    l.data = left_gray.data();
    r.data = right_gray.data();
    banet_outputs only;
    banet_outputs_init(&only);
    only.disparity = d.plane();
    EXPECT_EQ(banet_compute(context.get(), &l, &r, &only), BANET_OK) << banet_last_error();
    gray_disparity = d.dense();
  }
};

const Reference& reference() {
  static const Reference r;
  return r;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// RGBA8 rows `pitch` bytes apart from `offset`, the bytes around them 0x5a.
std::vector<std::uint8_t> pitched(const std::vector<std::uint8_t>& rgba, int w, int h,
                                  std::size_t pitch, std::size_t offset) {
  std::vector<std::uint8_t> bytes(offset + pitch * h, 0x5a);
  for (int y = 0; y < h; ++y)
    std::memcpy(&bytes[offset + y * pitch], &rgba[static_cast<std::size_t>(y) * w * 4], w * 4);
  return bytes;
}

banet_cl_image clImage(cl_mem m, int w, int h, banet_pixel_format f, std::size_t pitch = 0,
                       std::size_t offset = 0) {
  return banet_cl_image{w, h, f, m, pitch, offset};
}

TEST(ApiCl, BuffersWithPitchAndOffsetGiveComputesBitsAndHonourTheWaitList) {
  const Reference& ref = reference();
  const int w = ref.pair.width, h = ref.pair.height;
  AppOpenCl app;
  ContextPtr context = createOn(app);
  ASSERT_TRUE(context);
  const std::size_t in_pitch = w * 4 + 12, in_offset = 36;
  const auto l_bytes = pitched(ref.left_rgba, w, h, in_pitch, in_offset);
  const auto r_bytes = pitched(ref.right_rgba, w, h, in_pitch, in_offset);
  cl_mem left = app.buffer(l_bytes.size(), CL_MEM_READ_ONLY, l_bytes.data());
  cl_mem right = app.buffer(r_bytes.size(), CL_MEM_READ_ONLY, r_bytes.data());
  const std::size_t out_pitch = (w + 3) * 4, out_offset = 8;
  std::vector<float> sentinel((out_offset + out_pitch * h) / 4, -7.0f);
  cl_mem planes[3];
  for (cl_mem& p : planes) p = app.buffer(sentinel.size() * 4, CL_MEM_READ_WRITE, sentinel.data());
  banet_cl_outputs out;
  banet_cl_outputs_init(&out);
  out.disparity = {planes[0], out_pitch, out_offset};
  out.confidence = {planes[1], out_pitch, out_offset};
  out.attention = {planes[2], out_pitch, out_offset};
  const banet_cl_image l = clImage(left, w, h, BANET_PIXEL_RGBA8, in_pitch, in_offset);
  const banet_cl_image r = clImage(right, w, h, BANET_PIXEL_RGBA8, in_pitch, in_offset);

  // Held back by an event of the application's until it says so.
  cl_int err = CL_SUCCESS;
  cl_event gate = clCreateUserEvent(app.context, &err);
  ASSERT_EQ(err, CL_SUCCESS);
  cl_event done = nullptr;
  ASSERT_EQ(banet_compute_cl(context.get(), &l, &r, &out, 1, &gate, &done), BANET_OK)
      << banet_last_error();
  ASSERT_NE(done, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  cl_int status = CL_COMPLETE;
  CL_OK(clGetEventInfo(done, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof(status), &status, nullptr));
  EXPECT_NE(status, CL_COMPLETE) << "the pass ran before its wait list";
  CL_OK(clSetUserEventStatus(gate, CL_COMPLETE));
  CL_OK(clWaitForEvents(1, &done));
  clReleaseEvent(done);
  clReleaseEvent(gate);

  EXPECT_TRUE(sameBits(app.readPlane(planes[0], w, h, out_pitch, out_offset), ref.disparity));
  EXPECT_TRUE(sameBits(app.readPlane(planes[1], w, h, out_pitch, out_offset), ref.confidence));
  EXPECT_TRUE(sameBits(app.readPlane(planes[2], w, h, out_pitch, out_offset), ref.attention));
  // Nothing outside the rows was written.
  std::vector<float> all(sentinel.size());
  CL_OK(clEnqueueReadBuffer(app.queue, planes[0], CL_TRUE, 0, all.size() * 4, all.data(), 0,
                            nullptr, nullptr));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::size_t byte = i * 4;
    const bool in_row = byte >= out_offset && (byte - out_offset) % out_pitch < w * 4u;
    if (!in_row) {
      ASSERT_EQ(all[i], -7.0f) << "float " << i << " outside the rows was written";
    }
  }
}

TEST(ApiCl, ImagesGiveComputesBits) {
  const Reference& ref = reference();
  const int w = ref.pair.width, h = ref.pair.height;
  AppOpenCl app;
  if (!app.images()) GTEST_SKIP() << "the device has no image support";
  ContextPtr context = createOn(app, /*with_queue=*/false);  // the library's own queue
  ASSERT_TRUE(context);
  struct Case {
    cl_channel_order order;
    cl_channel_type type;
    banet_pixel_format format;
  };
  for (const Case c : {Case{CL_RGBA, CL_UNORM_INT8, BANET_PIXEL_RGBA8},
                       Case{CL_RGBA, CL_UNSIGNED_INT8, BANET_PIXEL_RGBA8},
                       Case{CL_BGRA, CL_UNORM_INT8, BANET_PIXEL_BGRA8},
                       Case{CL_R, CL_UNORM_INT8, BANET_PIXEL_GRAY8}}) {
    SCOPED_TRACE("channel order " + std::to_string(c.order) + ", type " + std::to_string(c.type));
    std::vector<std::uint8_t> lb = ref.left_rgba, rb = ref.right_rgba;
    if (c.order == CL_BGRA)
      for (std::size_t i = 0; i < lb.size(); i += 4) {
        std::swap(lb[i], lb[i + 2]);
        std::swap(rb[i], rb[i + 2]);
      }
    if (c.order == CL_R) {
      lb = ref.left_gray;
      rb = ref.right_gray;
    }
    cl_mem left = app.image(w, h, c.order, c.type, lb.data(), CL_MEM_READ_ONLY);
    cl_mem right = app.image(w, h, c.order, c.type, rb.data(), CL_MEM_READ_ONLY);
    cl_mem disparity = app.image(w, h, CL_R, CL_FLOAT, nullptr);
    banet_cl_outputs out;
    banet_cl_outputs_init(&out);
    out.disparity.memory = disparity;
    const banet_cl_image l = clImage(left, w, h, c.format), r = clImage(right, w, h, c.format);
    cl_event done = nullptr;
    ASSERT_EQ(banet_compute_cl(context.get(), &l, &r, &out, 0, nullptr, &done), BANET_OK)
        << banet_last_error();
    // The library's own queue: the application waits on the event before reading.
    CL_OK(clWaitForEvents(1, &done));
    clReleaseEvent(done);
    EXPECT_TRUE(sameBits(app.readImagePlane(disparity, w, h),
                         c.order == CL_R ? ref.gray_disparity : ref.disparity));
  }
}

// The application may drop its references right after banet_create_cl: the library holds
// its own on the context and queue, and gives back exactly those.
TEST(ApiCl, ObjectsReleasedByTheApplicationStayAliveForTheContext) {
  const Reference& ref = reference();
  const int w = ref.pair.width, h = ref.pair.height;
  auto app = std::make_unique<AppOpenCl>();
  const auto l_bytes = pitched(ref.left_rgba, w, h, w * 4, 0);
  const auto r_bytes = pitched(ref.right_rgba, w, h, w * 4, 0);
  cl_mem left = app->buffer(l_bytes.size(), CL_MEM_READ_ONLY, l_bytes.data());
  cl_mem right = app->buffer(r_bytes.size(), CL_MEM_READ_ONLY, r_bytes.data());
  cl_mem disparity = app->buffer(static_cast<std::size_t>(w) * h * 4);
  for (cl_mem m : {left, right, disparity}) clRetainMemObject(m);  // outlive `app`
  ContextPtr context = createOn(*app);
  ASSERT_TRUE(context);
  cl_command_queue queue = app->queue;
  clRetainCommandQueue(queue);  // the test's own, to read the result back
  app.reset();                  // the application's references are gone
  banet_cl_outputs out;
  banet_cl_outputs_init(&out);
  out.disparity.memory = disparity;
  const banet_cl_image l = clImage(left, w, h, BANET_PIXEL_RGBA8);
  const banet_cl_image r = clImage(right, w, h, BANET_PIXEL_RGBA8);
  ASSERT_EQ(banet_compute_cl(context.get(), &l, &r, &out, 0, nullptr, nullptr), BANET_OK)
      << banet_last_error();
  std::vector<float> got(static_cast<std::size_t>(w) * h);
  CL_OK(clEnqueueReadBuffer(queue, disparity, CL_TRUE, 0, got.size() * 4, got.data(), 0, nullptr,
                            nullptr));
  EXPECT_TRUE(sameBits(got, ref.disparity));
  // banet_destroy gives back only its own references: the test's queue still works.
  // (Reference counts are not comparable across drivers, PoCL's commands hold some too; the
  // exact balance is checked by counting retains and releases in tests/fault.)
  context.reset();
  std::vector<float> again(got.size());
  CL_OK(clEnqueueReadBuffer(queue, disparity, CL_TRUE, 0, again.size() * 4, again.data(), 0,
                            nullptr, nullptr));
  EXPECT_TRUE(sameBits(again, ref.disparity));
  clReleaseCommandQueue(queue);
  for (cl_mem m : {left, right, disparity}) clReleaseMemObject(m);
}

void expectStatus(banet_status got, banet_status want, const std::string& what,
                  const std::string& message) {
  EXPECT_EQ(got, want) << what << ": " << banet_last_error();
  EXPECT_NE(std::string(banet_last_error()).find(message), std::string::npos)
      << what << ": '" << banet_last_error() << "' lacks '" << message << "'";
}

TEST(ApiCl, BadObjectsAtCreateAreRefused) {
  AppOpenCl app, other;
  const std::string weights = weightsPath();
  auto create = [&](const banet_cl_objects* o, const banet_options* options = nullptr) {
    banet_context* c = nullptr;
    const banet_status s = banet_create_cl(weights.c_str(), options, o, &c);
    EXPECT_EQ(c == nullptr, s != BANET_OK);
    banet_destroy(c);
    return s;
  };
  expectStatus(create(nullptr), BANET_INVALID_ARGUMENT, "NULL objects", "objects is NULL");
  banet_cl_objects o = objectsOf(app);
  o.struct_size = 4;
  expectStatus(create(&o), BANET_INVALID_ARGUMENT, "struct_size", "struct_size");
  o = objectsOf(app);
  o.context = nullptr;
  expectStatus(create(&o), BANET_INVALID_ARGUMENT, "NULL context", "context is NULL");
  o = objectsOf(app);
  o.device = nullptr;
  expectStatus(create(&o), BANET_INVALID_ARGUMENT, "NULL device", "device is NULL");
  o = objectsOf(app);
  o.queue = other.queue;
  expectStatus(create(&o), BANET_INVALID_ARGUMENT, "queue of another context",
               "belongs to another context");
  // Profiling needs the queue's profiling property.
  banet_options options;
  banet_options_init(&options);
  options.profiling = 1;
  o = objectsOf(app);
  expectStatus(create(&o, &options), BANET_UNSUPPORTED, "profiling", "CL_QUEUE_PROFILING_ENABLE");
  cl_command_queue_properties supported = 0;
  clGetDeviceInfo(app.device, CL_DEVICE_QUEUE_PROPERTIES, sizeof(supported), &supported, nullptr);
  if ((supported & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE) != 0) {
    AppOpenCl out_of_order(CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE);
    o = objectsOf(out_of_order);
    expectStatus(create(&o), BANET_INVALID_ARGUMENT, "out-of-order queue", "out-of-order");
  }
  // The library's own queue on the application's context works with profiling.
  o = objectsOf(app, false);
  EXPECT_EQ(create(&o, &options), BANET_OK) << banet_last_error();
}

TEST(ApiCl, BadObjectsAtComputeAreRefusedAndTheNextPassWorks) {
  const Reference& ref = reference();
  const int w = ref.pair.width, h = ref.pair.height;
  AppOpenCl app, other;
  ContextPtr context = createOn(app);
  ASSERT_TRUE(context);
  const auto l_bytes = pitched(ref.left_rgba, w, h, w * 4, 0);
  const auto r_bytes = pitched(ref.right_rgba, w, h, w * 4, 0);
  cl_mem left = app.buffer(l_bytes.size(), CL_MEM_READ_ONLY, l_bytes.data());
  cl_mem right = app.buffer(r_bytes.size(), CL_MEM_READ_ONLY, r_bytes.data());
  cl_mem disparity = app.buffer(static_cast<std::size_t>(w) * h * 4);
  cl_mem small = app.buffer(static_cast<std::size_t>(w) * h * 4 - 4);
  cl_mem read_only = app.buffer(static_cast<std::size_t>(w) * h * 4, CL_MEM_READ_ONLY);
  cl_mem foreign = other.buffer(static_cast<std::size_t>(w) * h * 4);
  const banet_cl_image l = clImage(left, w, h, BANET_PIXEL_RGBA8);
  const banet_cl_image r = clImage(right, w, h, BANET_PIXEL_RGBA8);
  banet_cl_outputs good;
  banet_cl_outputs_init(&good);
  good.disparity.memory = disparity;

  struct Case {
    std::string what;
    banet_cl_image left, right;
    banet_cl_outputs outputs;
    std::string message;
  };
  std::vector<Case> cases;
  auto add = [&](const std::string& what, const std::string& message, auto change) {
    Case c{what, l, r, good, message};
    change(c);
    cases.push_back(c);
  };
  add("NULL memory", "memory is NULL", [](Case& c) { c.left.memory = nullptr; });
  add("another context's buffer", "another OpenCL context",
      [&](Case& c) { c.right.memory = foreign; });
  add("too small a buffer", "holds", [&](Case& c) { c.left.memory = small; });
  add("short pitch", "row_pitch", [&](Case& c) { c.left.row_pitch = w * 4 - 1; });
  add("offset past the end", "holds", [&](Case& c) { c.left.offset = 8; });
  add("mismatched sizes", "one size", [&](Case& c) { c.right.width = w - 1; });
  add("too small", "32", [&](Case& c) { c.left.height = c.right.height = 16; });
  add("bad format", "pixel format", [&](Case& c) { c.left.format = (banet_pixel_format)9; });
  add("read-only output", "CL_MEM_READ_ONLY",
      [&](Case& c) { c.outputs.disparity.memory = read_only; });
  add("output too small", "holds", [&](Case& c) { c.outputs.disparity.memory = small; });
  add("output pitch not whole floats", "multiples of 4",
      [&](Case& c) { c.outputs.disparity.row_pitch = w * 4 + 2; });
  add("NULL disparity", "disparity is required",
      [&](Case& c) { c.outputs.disparity.memory = nullptr; });
  add("another context's output", "another OpenCL context",
      [&](Case& c) { c.outputs.confidence.memory = foreign; });
  add("outputs struct_size", "struct_size", [&](Case& c) { c.outputs.struct_size = 8; });
  if (app.images()) {
    cl_mem float_image = app.image(w, h, CL_RGBA, CL_FLOAT, nullptr);
    cl_mem wrong_size = app.image(w + 1, h, CL_RGBA, CL_UNORM_INT8, nullptr);
    cl_mem rgba_out = app.image(w, h, CL_RGBA, CL_FLOAT, nullptr);
    cl_mem rgba_in = app.image(w, h, CL_RGBA, CL_UNORM_INT8, nullptr);
    add("float input image", "data type", [&](Case& c) { c.left.memory = float_image; });
    add("image of another size", "image; the pair is",
        [&](Case& c) { c.left.memory = wrong_size; });
    add("image order and format disagree", "channel order", [&](Case& c) {
      c.left.memory = rgba_in;
      c.left.format = BANET_PIXEL_BGRA8;
    });
    add("image with a pitch", "must be 0", [&](Case& c) {
      c.left.memory = rgba_in;
      c.left.row_pitch = w * 4;
    });
    add("RGBA output image", "CL_R / CL_FLOAT",
        [&](Case& c) { c.outputs.disparity.memory = rgba_out; });
    // Another kind of memory object: a 1-D image.
    const cl_image_format format = {CL_RGBA, CL_UNORM_INT8};
    cl_image_desc desc{};
    desc.image_type = CL_MEM_OBJECT_IMAGE1D;
    desc.image_width = static_cast<std::size_t>(w) * h;
    cl_int err = CL_SUCCESS;
    cl_mem line = clCreateImage(app.context, CL_MEM_READ_WRITE, &format, &desc, nullptr, &err);
    ASSERT_EQ(err, CL_SUCCESS);
    app.mems.push_back(line);
    add("1-D image", "neither a buffer nor an image2d", [&](Case& c) { c.left.memory = line; });
  }
  for (const Case& c : cases) {
    cl_event event = reinterpret_cast<cl_event>(&context);  // must come back NULL
    expectStatus(banet_compute_cl(context.get(), &c.left, &c.right, &c.outputs, 0, nullptr, &event),
                 BANET_INVALID_ARGUMENT, c.what, c.message);
    EXPECT_EQ(event, nullptr) << c.what;
  }
  expectStatus(banet_compute_cl(context.get(), nullptr, &r, &good, 0, nullptr, nullptr),
               BANET_INVALID_ARGUMENT, "NULL left", "left image is NULL");
  expectStatus(banet_compute_cl(context.get(), &l, &r, nullptr, 0, nullptr, nullptr),
               BANET_INVALID_ARGUMENT, "NULL outputs", "outputs is NULL");
  expectStatus(banet_compute_cl(context.get(), &l, &r, &good, 1, nullptr, nullptr),
               BANET_INVALID_ARGUMENT, "NULL wait list", "wait_list is NULL");
  expectStatus(banet_compute_cl(nullptr, &l, &r, &good, 0, nullptr, nullptr),
               BANET_INVALID_ARGUMENT, "NULL context", "context is NULL");
  cl_int err = CL_SUCCESS;
  cl_event foreign_event = clCreateUserEvent(other.context, &err);
  ASSERT_EQ(err, CL_SUCCESS);
  expectStatus(banet_compute_cl(context.get(), &l, &r, &good, 1, &foreign_event, nullptr),
               BANET_INVALID_ARGUMENT, "event of another context", "wait list");
  clSetUserEventStatus(foreign_event, CL_COMPLETE);
  clReleaseEvent(foreign_event);
  // While frames are in flight, the device path waits its turn: BUSY.
  Plane plane(w, h);
  banet_outputs host_out;
  banet_outputs_init(&host_out);
  host_out.disparity = plane.plane();
  const banet_image hl = ref.pair.leftImage(), hr = ref.pair.rightImage();
  ASSERT_EQ(banet_submit(context.get(), &hl, &hr, &host_out, nullptr), BANET_OK)
      << banet_last_error();
  expectStatus(banet_compute_cl(context.get(), &l, &r, &good, 0, nullptr, nullptr), BANET_BUSY,
               "frames in flight", "in flight");
  ASSERT_EQ(banet_wait(context.get(), nullptr), BANET_OK) << banet_last_error();
  EXPECT_TRUE(sameBits(plane.dense(), ref.disparity));

  // After all that, a good pass on the application's queue.
  ASSERT_EQ(banet_compute_cl(context.get(), &l, &r, &good, 0, nullptr, nullptr), BANET_OK)
      << banet_last_error();
  EXPECT_TRUE(sameBits(app.readPlane(disparity, w, h), ref.disparity));
  cl_command_queue queue = nullptr;
  EXPECT_EQ(banet_get_cl_queue(nullptr, &queue), BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_get_cl_queue(context.get(), nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_get_cl_queue(context.get(), &queue), BANET_OK);
  EXPECT_EQ(queue, app.queue);
}

}  // namespace
}  // namespace banet_api_test

// banet_compute_cl as the interposer sees it (tests/fault/cl_interposer.h): the pass from
// and into the application's memory objects makes no host transfer at all (no read or
// write of a buffer or image: the pixels and the disparity never leave the device), and
// the references the library takes on the application's context and queue are given back
// (none kept), whenever the application drops its own.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "banet/banet.h"
#include "banet/banet_cl.h"
#include "tests/api/api_test_support.h"
#include "tests/fault/cl_interposer.h"

namespace banet_api_test {
namespace {

const std::set<std::string> kHostTransfers = {"clEnqueueReadBuffer",  "clEnqueueReadBufferRect",
                                              "clEnqueueWriteBuffer", "clEnqueueWriteBufferRect",
                                              "clEnqueueReadImage",   "clEnqueueWriteImage"};

TEST(InteropCalls, NoHostTransferAndEveryReferenceGivenBack) {
  const std::size_t live_before = cl_fault::liveObjects();
  const Pair& pair = fixture("64x96").pair;
  const int w = pair.width, h = pair.height;
  cl_device_id device = nullptr;
  {
    ContextPtr probe = createContext();  // the device banet_create picks
    ASSERT_TRUE(probe);
    cl_command_queue queue = nullptr;
    ASSERT_EQ(banet_get_cl_queue(probe.get(), &queue), BANET_OK);
    ASSERT_EQ(clGetCommandQueueInfo(queue, CL_QUEUE_DEVICE, sizeof(device), &device, nullptr),
              CL_SUCCESS);
  }
  cl_int err = CL_SUCCESS;
  cl_context cl = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
  ASSERT_EQ(err, CL_SUCCESS);
  cl_command_queue queue = clCreateCommandQueue(cl, device, 0, &err);
  ASSERT_EQ(err, CL_SUCCESS);
  std::vector<std::uint8_t> l_bytes = pair.left, r_bytes = pair.right;  // RGB8, tight rows
  cl_mem left = clCreateBuffer(cl, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, l_bytes.size(),
                               l_bytes.data(), &err);
  cl_mem right = clCreateBuffer(cl, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, r_bytes.size(),
                                r_bytes.data(), &err);
  cl_mem disparity =
      clCreateBuffer(cl, CL_MEM_READ_WRITE, static_cast<std::size_t>(w) * h * 4, nullptr, &err);
  ASSERT_EQ(err, CL_SUCCESS);

  banet_cl_objects objects;
  banet_cl_objects_init(&objects);
  objects.context = cl;
  objects.device = device;
  objects.queue = queue;
  banet_context* context = nullptr;
  ASSERT_EQ(banet_create_cl(weightsPath().c_str(), nullptr, &objects, &context), BANET_OK)
      << banet_last_error();
  // The application lets go of its context at once; the library's reference keeps it.
  clReleaseContext(cl);

  const banet_cl_image l{w, h, BANET_PIXEL_RGB8, left, 0, 0};
  const banet_cl_image r{w, h, BANET_PIXEL_RGB8, right, 0, 0};
  banet_cl_outputs outputs;
  banet_cl_outputs_init(&outputs);
  outputs.disparity.memory = disparity;
  for (int pass = 0; pass < 2; ++pass) {  // the first allocates the tensors
    cl_fault::resetCalls();
    cl_event done = nullptr;
    ASSERT_EQ(banet_compute_cl(context, &l, &r, &outputs, 0, nullptr, &done), BANET_OK)
        << banet_last_error();
    const std::vector<cl_fault::Call> calls = cl_fault::calls();
    ASSERT_EQ(clWaitForEvents(1, &done), CL_SUCCESS);
    clReleaseEvent(done);
    int launches = 0;
    for (const cl_fault::Call& c : calls) {
      EXPECT_EQ(kHostTransfers.count(c.name), 0u) << "pass " << pass << " calls " << c.name;
      launches += c.name == "clEnqueueNDRangeKernel" ? 1 : 0;
    }
    EXPECT_GT(launches, 50) << "pass " << pass << ": the network ran";
  }
  std::vector<float> got(static_cast<std::size_t>(w) * h);
  ASSERT_EQ(clEnqueueReadBuffer(queue, disparity, CL_TRUE, 0, got.size() * 4, got.data(), 0,
                                nullptr, nullptr),
            CL_SUCCESS);
  {
    ContextPtr host = createContext();
    EXPECT_EQ(got, banet_api_test::disparity(host.get(), pair))
        << "the pass on the application's objects";
  }

  clReleaseCommandQueue(queue);
  banet_destroy(context);
  for (cl_mem m : {left, right, disparity}) clReleaseMemObject(m);
  EXPECT_EQ(cl_fault::liveObjects(), live_before)
      << "a reference on the application's objects (or an object of the library's) was kept";
}

}  // namespace
}  // namespace banet_api_test

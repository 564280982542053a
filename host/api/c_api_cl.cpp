// The functions of include/banet/banet_cl.h: a context on the application's OpenCL
// objects, and the pass from and into its cl_mem objects (host/api/cl_arguments.h checks
// them). Like host/api/c_api.cpp, each one catches every exception and try-locks its
// context.
#include <cstring>
#include <string>

#include "banet/banet_cl.h"
#include "host/api/arguments.h"
#include "host/api/cl_arguments.h"
#include "host/api/context.h"
#include "host/api/error_status.h"
#include "host/api/struct_versions.h"

using banet::api::ContextLock;
using banet::api::fail;
using banet::api::guarded;

extern "C" {

void banet_cl_objects_init(banet_cl_objects* objects) {
  if (objects == nullptr) return;
  std::memset(objects, 0, sizeof(*objects));
  objects->struct_size = sizeof(*objects);
}

void banet_cl_outputs_init(banet_cl_outputs* outputs) {
  if (outputs == nullptr) return;
  std::memset(outputs, 0, sizeof(*outputs));
  outputs->struct_size = sizeof(*outputs);
}

banet_status banet_create_cl(const char* model_path, const banet_options* options,
                             const banet_cl_objects* objects, banet_context** context) {
  if (context != nullptr) *context = nullptr;
  return guarded("banet_create_cl", [&] {
    if (context == nullptr)
      throw banet::InvalidArgument("context is NULL (it receives the new one)");
    if (model_path == nullptr) throw banet::InvalidArgument("model_path is NULL");
    if (objects == nullptr) throw banet::InvalidArgument("objects is NULL");
    banet::api::requireStructSize(objects->struct_size, sizeof(banet_cl_objects), "objects");
    banet::api::ContextOptions parsed = banet::api::contextOptions(options);
    if (objects->context == nullptr) throw banet::InvalidArgument("objects->context is NULL");
    if (objects->device == nullptr) throw banet::InvalidArgument("objects->device is NULL");
    parsed.runtime.app_context = objects->context;
    parsed.runtime.app_device = objects->device;
    parsed.runtime.app_queue = objects->queue;
    return banet::api::createContext(banet::model::SafeTensors::fromFile(model_path), parsed,
                                     context);
  });
}

banet_status banet_compute_cl(banet_context* context, const banet_cl_image* left,
                              const banet_cl_image* right, const banet_cl_outputs* outputs,
                              cl_uint num_wait, const cl_event* wait_list, cl_event* event) {
  if (event != nullptr) *event = nullptr;
  return guarded("banet_compute_cl", [&] {
    banet::api::requireContext(context);
    const ContextLock lock(*context);
    if (!lock.owned())
      return fail(BANET_BUSY, std::string("banet_compute_cl: ") + banet::api::kBusy);
    if (!context->frames_in_flight.empty())
      return fail(BANET_BUSY, "banet_compute_cl: " + banet::api::framesInFlight(*context));
    if (num_wait > 0 && wait_list == nullptr)
      throw banet::InvalidArgument("wait_list is NULL with num_wait " + std::to_string(num_wait));
    if (num_wait == 0 && wait_list != nullptr)
      throw banet::InvalidArgument("wait_list is set with num_wait 0");
    const cl_context cl = context->runtime->context();
    const banet::ops::DeviceImage l = banet::api::deviceImage(left, "left", cl);
    const banet::ops::DeviceImage r = banet::api::deviceImage(right, "right", cl);
    if (l.width != r.width || l.height != r.height)
      throw banet::InvalidArgument("left image is " + std::to_string(l.width) + "x" +
                                   std::to_string(l.height) + ", right image is " +
                                   std::to_string(r.width) + "x" + std::to_string(r.height) +
                                   "; they must have one size");
    const banet::model::Network::DeviceOutputs planes =
        banet::api::devicePlanes(outputs, l.width, l.height, cl);
    if (context->profiling) context->runtime->takeLaunchRecords();
    // Allocation may wait on the queue: before the wait list, which may hold it back until
    // the application acts after this call returns.
    context->model.prepare(l.width, l.height, planes.confidence.memory != nullptr,
                           planes.attention.memory != nullptr);
    context->runtime->waitFor(num_wait, wait_list);
    context->model.enqueue(l, r, planes);
    banet::EventHandle done;
    try {
      if (event != nullptr) done = context->runtime->marker();
      context->runtime->flush();
    } catch (...) {
      try {
        context->runtime->finish();    // nothing of the pass may run on after a failure
      } catch (const banet::Error&) {  // the queue is broken too; report the first error
      }
      throw;
    }
    if (event != nullptr) *event = done.release();
    return BANET_OK;
  });
}

banet_status banet_get_cl_queue(const banet_context* context, cl_command_queue* queue) {
  if (queue != nullptr) *queue = nullptr;
  return guarded("banet_get_cl_queue", [&] {
    banet::api::requireContext(context);
    if (queue == nullptr) throw banet::InvalidArgument("queue is NULL");
    *queue = context->runtime->queue();
    return BANET_OK;
  });
}

}  // extern "C"

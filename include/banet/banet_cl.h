/*
 * BANet-CL with the application's own OpenCL objects (zero copy): a context created on
 * the application's cl_context, cl_device_id and, optionally, cl_command_queue, computing
 * from and into the application's cl_mem objects with wait lists and an output event, no
 * host round trip. Needs the OpenCL headers (banet.h alone does not). docs/integration.md
 * has a complete example.
 *
 * Ownership: banet_create_cl retains the context and the queue it is given and releases
 * exactly those references in banet_destroy; the application may release its own
 * references at any time after banet_create_cl returns. The cl_mem objects and events
 * passed to banet_compute_cl are the caller's: the library retains them only for the
 * commands it enqueues (as OpenCL does).
 * Queue: it must be in-order (an out-of-order queue is BANET_INVALID_ARGUMENT) and on the
 * given device and context. Everything the library enqueues goes on it, after the wait
 * list; work the application enqueues on the same queue afterwards runs after ours. With
 * banet_options.profiling the queue must have CL_QUEUE_PROFILING_ENABLE
 * (BANET_UNSUPPORTED otherwise). With queue NULL the library makes its own in-order queue
 * on the context; order against it through the wait list and the output event.
 * Threads: as banet.h; a context is one thread's at a time (BANET_BUSY otherwise), and the
 * application must not release the queue's last reference while a call runs on it.
 * Inputs: 8-bit images width × height (32 .. 32768 each side) of one size:
 *  - a buffer (CL_MEM_OBJECT_BUFFER): pixels in `format` (RGB8, BGR8, RGBA8, BGRA8,
 *    GRAY8), row r at byte offset + r · row_pitch (row_pitch 0: tightly packed);
 *  - an image2d_t of exactly width × height with channel order CL_RGBA, CL_BGRA or CL_R
 *    (format BANET_PIXEL_RGBA8, BGRA8 or GRAY8 respectively) and data type CL_UNORM_INT8
 *    or CL_UNSIGNED_INT8; row_pitch and offset must be 0.
 * Outputs: float planes of the input's size (disparity required, the others optional):
 *  - a buffer, row r at byte offset + r · row_pitch (row_pitch 0: width · 4; both
 *    multiples of 4), not CL_MEM_READ_ONLY;
 *  - an image2d_t of exactly width × height, CL_R / CL_FLOAT, not CL_MEM_READ_ONLY.
 * Results are bit-identical to banet_compute on the same pixels. A wrong object type,
 * size, format, flag, or an object of another context is BANET_INVALID_ARGUMENT naming it.
 */
#ifndef BANET_BANET_CL_H
#define BANET_BANET_CL_H

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "banet/banet.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct banet_cl_objects {
  size_t struct_size; /* sizeof(banet_cl_objects); set by banet_cl_objects_init */
  cl_context context;
  cl_device_id device;    /* a device of `context` */
  cl_command_queue queue; /* in-order, on `context` and `device`; NULL: the library's own */
} banet_cl_objects;

/* An 8-bit input on the device (see above). */
typedef struct banet_cl_image {
  int width;
  int height;
  banet_pixel_format format;
  cl_mem memory;
  size_t row_pitch; /* buffers: bytes between rows, 0 = width · bytes per pixel */
  size_t offset;    /* buffers: bytes before the first pixel */
} banet_cl_image;

/* A float output plane on the device (see above); memory NULL: not wanted. */
typedef struct banet_cl_plane {
  cl_mem memory;
  size_t row_pitch; /* buffers: bytes between rows, 0 = width · 4 */
  size_t offset;    /* buffers: bytes before the first pixel */
} banet_cl_plane;

typedef struct banet_cl_outputs {
  size_t struct_size;       /* sizeof(banet_cl_outputs); set by banet_cl_outputs_init */
  banet_cl_plane disparity; /* required */
  banet_cl_plane confidence;
  banet_cl_plane attention;
} banet_cl_outputs;

BANET_API void banet_cl_objects_init(banet_cl_objects* objects);
BANET_API void banet_cl_outputs_init(banet_cl_outputs* outputs);

/* banet_create on the application's OpenCL objects (options->device is not used). */
BANET_API banet_status banet_create_cl(const char* model_path, const banet_options* options,
                                       const banet_cl_objects* objects, banet_context** context);

/* Enqueues the whole pass on the context's queue after `wait_list` (may be NULL when
   num_wait is 0) and returns without waiting. *event (event may be NULL) receives an
   event that completes when every output is written; the caller releases it. If the call
   fails, nothing of the pass is left running and *event is NULL. While asynchronous
   frames (banet_submit) are in flight it returns BANET_BUSY. */
BANET_API banet_status banet_compute_cl(banet_context* context, const banet_cl_image* left,
                                        const banet_cl_image* right,
                                        const banet_cl_outputs* outputs, cl_uint num_wait,
                                        const cl_event* wait_list, cl_event* event);

/* The queue the context enqueues on (the application's, or the library's own), not
   retained for the caller. */
BANET_API banet_status banet_get_cl_queue(const banet_context* context, cl_command_queue* queue);

#ifdef __cplusplus
}
#endif

#endif /* BANET_BANET_CL_H */

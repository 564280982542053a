/*
 * BANet-CL public C API: stereo disparity from a rectified image pair on any OpenCL
 * device. C99 and C++ compatible; the ABI is stable across minor versions: structs that
 * may grow start with their size, and the library reads only the fields it knows.
 *
 * Typical use:
 *   banet_options opt;
 *   banet_options_init(&opt);
 *   banet_context* ctx = NULL;
 *   if (banet_create("models/banet2d.safetensors", &opt, &ctx) != BANET_OK)
 *     fprintf(stderr, "%s\n", banet_last_error());
 *   banet_image left = {w, h, w * 3, BANET_PIXEL_RGB8, left_pixels};
 *   banet_image right = {w, h, w * 3, BANET_PIXEL_RGB8, right_pixels};
 *   banet_outputs out;
 *   banet_outputs_init(&out);
 *   out.disparity.data = disparity;            // w * h floats
 *   out.disparity.stride = w * sizeof(float);  // bytes between rows
 *   banet_compute(ctx, &left, &right, &out);
 *   banet_destroy(ctx);
 *
 * Threads: contexts share nothing, so several contexts may run in parallel on as many
 * threads. A context is not re-entrant: a call on a context that another thread is using
 * returns BANET_BUSY at once (it does not wait) and changes nothing. banet_destroy must
 * not run while another thread uses the context (it cannot answer BUSY).
 * Errors: every function returns a status; banet_last_error() gives the message of the
 * last failed call on the calling thread. No function aborts or leaks on bad input.
 */
#ifndef BANET_BANET_H
#define BANET_BANET_H

#include <stddef.h>
#include <stdint.h>

#include "banet/version.h"

#if defined(_WIN32)
#define BANET_API __declspec(dllexport)
#elif defined(__GNUC__)
#define BANET_API __attribute__((visibility("default")))
#else
#define BANET_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum banet_status {
  BANET_OK = 0,
  BANET_INVALID_ARGUMENT = 1, /* NULL pointer, bad size, stride, format, mismatched pair */
  BANET_MODEL_FILE = 2,       /* the model file is missing or unreadable */
  BANET_MODEL_FORMAT = 3,     /* not a valid model: header, keys, shapes, dtypes, NaN, D */
  BANET_DEVICE_NOT_FOUND = 4, /* no OpenCL device matches the options (or env BANET_DEVICE),
                                 or, in a build that opens OpenCL at run time, no usable
                                 OpenCL library (env BANET_OPENCL_LIBRARY; the message lists
                                 the paths tried: docs/integration.md) */
  BANET_OPENCL_ERROR = 5,     /* an OpenCL call failed (message names call and error), or
                                 the kernel sources could not be read (BANET_KERNEL_DIR) */
  BANET_OUT_OF_MEMORY = 6,    /* the pair does not fit the device, or an allocation failed */
  BANET_BUSY = 7,             /* the context is in use by another thread */
  BANET_INTERNAL = 8,         /* a bug: please report the message */
  BANET_UNSUPPORTED = 9       /* the device lacks what the options ask for (the message names
                                 it, e.g. cl_khr_fp16 for BANET_PRECISION_FP16) */
} banet_status;

typedef enum banet_device_kind {
  BANET_DEVICE_AUTO = 0, /* the first GPU, else the first CPU (env BANET_DEVICE wins) */
  BANET_DEVICE_CPU = 1,
  BANET_DEVICE_GPU = 2,
  BANET_DEVICE_EXPLICIT = 3 /* platform_index / device_index, as banet_devices lists them */
} banet_device_kind;

typedef enum banet_precision {
  BANET_PRECISION_FP32 = 0,         /* fp32 storage and compute */
  BANET_PRECISION_FP16_STORAGE = 1, /* fp16 tensors and weights, fp32 arithmetic */
  /* fp16 tensors, weights and arithmetic (softmax, regression and the upsampling weights
     stay fp32). Needs cl_khr_fp16: on a device without it banet_create returns
     BANET_UNSUPPORTED, never a silent fallback. */
  BANET_PRECISION_FP16 = 2
} banet_precision;

/* Where tensors live (the "auto" choice: banet_devices prints it per device). */
typedef enum banet_storage {
  BANET_STORAGE_AUTO = 0,   /* images where work-items are SIMD lanes (GPUs, llvmpipe) and
                               the device has images, else buffers */
  BANET_STORAGE_BUFFER = 1, /* channel-blocked buffers */
  BANET_STORAGE_IMAGE = 2   /* RGBA image2d, 4 channels per texel: channel block 4 */
} banet_storage;

/* The kernels' multiply-add. */
typedef enum banet_muladd {
  BANET_MULADD_AUTO = 0, /* fma where the device has native FMA, else mad */
  BANET_MULADD_FMA = 1,  /* fma(): exact, slow where the device emulates it */
  BANET_MULADD_MAD = 2   /* mad(): the device's fastest multiply-add */
} banet_muladd;

/* Work-item tiles and work-group sizes of the kernels. */
typedef enum banet_tiles {
  BANET_TILES_AUTO = 0, /* GPU-class on GPUs and devices with local memory, else CPU-class */
  BANET_TILES_CPU = 1,  /* few work-items, wide register tiles, fixed work-groups */
  BANET_TILES_GPU = 2   /* many work-items, small tiles, work-groups from the device */
} banet_tiles;

typedef struct banet_options {
  size_t struct_size; /* sizeof(banet_options); set by banet_options_init */
  banet_device_kind device;
  int platform_index; /* BANET_DEVICE_EXPLICIT only */
  int device_index;   /* BANET_DEVICE_EXPLICIT only */
  banet_precision precision;
  /* Directory for compiled kernels, so that later banet_create calls skip the compiler
     (seconds on mobile drivers). Created when missing; a file per program, keyed by
     library, device, driver, source and options; stale or corrupt files are rebuilt and
     replaced. A cache that cannot be used never fails banet_create: see
     banet_get_cache_info. NULL or "": no cache. */
  const char* cache_dir;
  int profiling; /* nonzero: record per-stage timings (banet_get_timings) */

  /* The kernel configuration; banet_get_config_info reports the one in use. It is built
     in layers: what the device's capabilities pick (banet_devices prints it; env
     BANET_CONFIG may override it), then each field below that is not auto (precision
     always), then `config`. Image storage holds 4 channels per texel: with
     BANET_STORAGE_IMAGE an auto channel block is 4 and an explicit other one is
     BANET_INVALID_ARGUMENT; an explicit channel block other than 4 with auto storage gives
     buffers. A configuration the device cannot run is BANET_UNSUPPORTED.
     These fields were added after the first release: a caller whose struct_size is that
     release's gets their defaults (auto, no spec). */
  /* Overrides applied last, comma-separated: presets "gpu" (cb=4, storage=image,
     tiles=gpu) and "cpu" (cb=16, storage=buffer, tiles=cpu), and key=value pairs
     cb=4|8|16, storage=buffer|image, precision=fp32|fp16-storage|fp16|fp16-emulated,
     muladd=fma|mad|auto, tiles=cpu|gpu|auto ("cb=4,storage=image,muladd=mad"), and
     conv3x3=direct|winograd|auto: the algorithm of the dense 3x3 stride-1 convolutions
     (auto: Winograd F(4x4,3x3) with cb 16, F(2x2,3x3) with narrower blocks, in fp32 with
     CPU-class tiles, where it was measured faster; direct elsewhere; winograd where it
     applies, fp32 only). A bad spec is
     BANET_INVALID_ARGUMENT. NULL or "": none. */
  const char* config;
  int channel_block; /* 0 = auto (4 on GPU-class devices, 16 on CPUs, at most 8 for
                        BANet-3D, whose 8-channel volumes a block of 16 pads to twice their
                        size), 4, 8 or 16 */
  banet_storage storage;
  banet_muladd muladd;
  banet_tiles tiles;
  /* banet_submit: how many frames may be in flight on this context at once, 1 .. 16; 0 is
     the default, 2. Added after the kernel-configuration fields: a caller whose struct_size
     ends before it gets the default. */
  int max_frames_in_flight;
} banet_options;

typedef enum banet_pixel_format {
  BANET_PIXEL_RGB8 = 0,
  BANET_PIXEL_BGR8 = 1,
  BANET_PIXEL_RGBA8 = 2,
  BANET_PIXEL_BGRA8 = 3,
  BANET_PIXEL_GRAY8 = 4 /* replicated to three channels */
} banet_pixel_format;

/* The image sides the network accepts, each of width and height. */
#define BANET_MIN_IMAGE_SIDE 32
#define BANET_MAX_IMAGE_SIDE 32768

/* An interleaved 8-bit image; rows are `stride` bytes apart (stride >= width * bpp). */
typedef struct banet_image {
  int width;  /* BANET_MIN_IMAGE_SIDE .. BANET_MAX_IMAGE_SIDE */
  int height; /* BANET_MIN_IMAGE_SIDE .. BANET_MAX_IMAGE_SIDE */
  ptrdiff_t stride;
  banet_pixel_format format;
  const uint8_t* data;
} banet_image;

/* A caller-allocated float plane of the input's width × height. */
typedef struct banet_plane {
  float* data;      /* NULL: not wanted (disparity is required) */
  ptrdiff_t stride; /* bytes between rows, >= width * sizeof(float) */
} banet_plane;

typedef struct banet_outputs {
  size_t struct_size;    /* sizeof(banet_outputs); set by banet_outputs_init */
  banet_plane disparity; /* pixels of the input resolution, left image's view */
  /* Probability mass of the disparity distribution within one level (4 px) of the
     estimate, in [0, 1]; computed at 1/4 resolution and upsampled bilinearly. */
  banet_plane confidence;
  /* The attention map A in [0, 1]: near 1 where the detail branch leads (edges, thin
     structures), near 0 where the smooth branch does; 1/4 resolution upsampled. */
  banet_plane attention;
} banet_outputs;

typedef enum banet_stage {
  BANET_STAGE_FEATURES = 0,    /* both feature nets and stems */
  BANET_STAGE_CORRELATION = 1, /* matching features, correlation volume, cost stem */
  BANET_STAGE_ATTENTION = 2,   /* scale-aware spatial attention, bilateral split */
  BANET_STAGE_DETAIL_AGGREGATION = 3,
  BANET_STAGE_SMOOTH_AGGREGATION = 4,
  BANET_STAGE_REGRESSION_UPSAMPLE = 5, /* fusion, softmax, regression, upsampling, I/O */
  BANET_STAGE_COUNT = 6
} banet_stage;

/* Where per-stage times come from. */
typedef enum banet_timing_source {
  BANET_TIMING_NONE = 0,   /* no stage times: profiling off, no pass yet, or none usable */
  BANET_TIMING_DEVICE = 1, /* the device's profiling timestamps */
  BANET_TIMING_HOST = 2    /* the host clock around each launch, waited for one by one:
                              the driver's timestamps are implausible (rusticl) */
} banet_timing_source;

typedef struct banet_timings {
  size_t struct_size; /* sizeof(banet_timings); set by the caller */
  double total_ms;    /* wall time of the last successful banet_compute */
  /* Time per stage: with profiling, the sum of its launches' times (NaN when the driver
     gave no usable time for some of them, as rusticl on the first pass); else 0. */
  double stage_ms[BANET_STAGE_COUNT];
  /* Added after the first release (written only when struct_size covers it). */
  banet_timing_source source; /* where stage_ms came from */
} banet_timings;

typedef struct banet_device_info {
  size_t struct_size; /* sizeof(banet_device_info); set by the caller */
  char name[256];
  char vendor[256];
  char version[256]; /* OpenCL version string of the device */
  char driver[256];
  int is_gpu;
  int compute_units;
  uint64_t global_memory_bytes;
  int fp16_compute; /* cl_khr_fp16 */
} banet_device_info;

/* The kernel configuration a context really uses: the options resolved on its device. */
typedef struct banet_config_info {
  size_t struct_size; /* sizeof(banet_config_info); set by the caller */
  banet_precision precision;
  int fp16_emulated;     /* BANET_PRECISION_FP16 emulated in fp32 arithmetic rounded to half
                            ("precision=fp16-emulated", for testing without cl_khr_fp16) */
  banet_storage storage; /* BUFFER or IMAGE */
  int channel_block;     /* 4, 8 or 16 */
  banet_muladd muladd;   /* FMA or MAD */
  banet_tiles tiles;     /* CPU or GPU */
  char name[64];         /* short form, e.g. "f32_cb4_img_mad_gpu" (as banet_bench prints) */
} banet_config_info;

/* The network a context runs: the model file's metadata names it (tools/convert_checkpoint.py
   writes model=banet-2d or banet-3d; a file without it is told by its keys). */
typedef enum banet_network {
  BANET_NETWORK_2D = 0, /* BANet-2D: 2-D cost aggregation (the mobile network) */
  BANET_NETWORK_3D = 1  /* BANet-3D: a 4-D cost volume, two 3-D hourglasses */
} banet_network;

typedef struct banet_model_info {
  size_t struct_size; /* sizeof(banet_model_info); set by the caller */
  banet_network network;
  char name[16];          /* "banet-2d" or "banet-3d" */
  int max_disparity;      /* full-resolution pixels the regression spans: 192 */
  int disparity_planes;   /* D, the planes at 1/4 resolution: max_disparity / 4 */
  uint64_t weight_values; /* numbers in the model file (its tensors' elements) */
} banet_model_info;

/* What the kernel cache (banet_options.cache_dir) did while banet_create built the
   context's programs. */
typedef struct banet_cache_info {
  size_t struct_size;     /* sizeof(banet_cache_info); set by the caller */
  int enabled;            /* a cache_dir was given */
  int programs_loaded;    /* built from cached binaries */
  int programs_compiled;  /* compiled from source: no cache, a miss, or a rejected file */
  int files_rejected;     /* found but unusable (corrupt, another driver); replaced */
  int files_written;      /* binaries stored after compiling */
  char last_problem[512]; /* why the last file was rejected or not written; "" if none */
} banet_cache_info;

typedef struct banet_context banet_context;

/* Fills defaults: auto device, fp32, no cache directory, no profiling, auto kernel
   configuration, 2 frames in flight. */
BANET_API void banet_options_init(banet_options* options);
BANET_API void banet_outputs_init(banet_outputs* outputs);

/* Loads a BANet-2D model (safetensors, see docs/model.md) onto a device. options may be
   NULL for the defaults. On failure *context is NULL. */
BANET_API banet_status banet_create(const char* model_path, const banet_options* options,
                                    banet_context** context);
/* The same from a model held in memory (the bytes are copied; the caller may free them). */
BANET_API banet_status banet_create_from_memory(const void* data, size_t size,
                                                const banet_options* options,
                                                banet_context** context);
/* Disparity (and the optional outputs) of a rectified pair of one size. Blocks until the
   results are written. A size within 32 .. 32768 whose tensors do not fit the device
   (more than 90% of its global memory, on a CPU device also of the process's cgroup
   memory.max, or one tensor past CL_DEVICE_MAX_MEM_ALLOC_SIZE; with buffer storage a size is
   one allocation, the tensors, the staging of the pixels and the disparity plane together:
   BANet-2D's about 71 MB at 960x544 in fp32, BANet-3D's about 186 MB; the weights take 22 and
   15 MB) gets BANET_OUT_OF_MEMORY before anything is allocated, and so does an allocation that
   fails; the context stays usable for a smaller pair. */
BANET_API banet_status banet_compute(banet_context* context, const banet_image* left,
                                     const banet_image* right, const banet_outputs* outputs);
/* Asynchronous frames: the upload of one frame, the network on the one before and the
   read-back of the one before that overlap, and the caller's own work (decoding the next
   picture, showing the last result) overlaps them all.
   banet_submit checks its arguments as banet_compute does, copies the pixels (left and
   right may be reused or freed on return), enqueues the whole pass and returns without
   waiting; *frame_id (may be NULL) receives the frame's number, 1, 2, 3... per context.
   The outputs' planes are written while the frame is in flight: they must stay valid and
   must not be read until banet_wait has returned that frame. At most
   banet_options.max_frames_in_flight frames (default 2) are in flight: one more submit
   returns BANET_BUSY and changes nothing. A submit that fails leaves nothing of its frame
   running (no output is written after it returns) and is not in flight.
   banet_wait waits for the oldest frame in flight, which leaves flight however it ended:
   frames complete in submission order. *frame_id (may be NULL) receives its number, also
   when it failed; the status is that frame's (BANET_OPENCL_ERROR for a failure on the
   device), and a failed frame does not affect the ones after it. With no frame in flight it
   returns BANET_INVALID_ARGUMENT. Results are bit-identical to banet_compute's.
   While frames are in flight banet_compute returns BANET_BUSY; banet_destroy waits for
   them (their outputs are written) before freeing the context. A pair of another size than
   the frames in flight waits for them before the new size's tensors are allocated.
   banet_get_timings after banet_wait: total_ms is the frame's submit-to-wait latency; with
   profiling, the stage times are those of every launch since the last report (frames in
   flight included), and banet_wait then waits for all frames in flight. */
BANET_API banet_status banet_submit(banet_context* context, const banet_image* left,
                                    const banet_image* right, const banet_outputs* outputs,
                                    uint64_t* frame_id);
BANET_API banet_status banet_wait(banet_context* context, uint64_t* frame_id);
/* Frees everything the context holds, after waiting for frames in flight; NULL is
   ignored. */
BANET_API void banet_destroy(banet_context* context);

BANET_API banet_status banet_get_device_info(const banet_context* context, banet_device_info* info);
BANET_API banet_status banet_get_timings(const banet_context* context, banet_timings* timings);
BANET_API banet_status banet_get_cache_info(const banet_context* context, banet_cache_info* info);
BANET_API banet_status banet_get_config_info(const banet_context* context, banet_config_info* info);
BANET_API banet_status banet_get_model_info(const banet_context* context, banet_model_info* info);

/* Message of the last failed call on this thread ("" if none); valid until the next call
   on this thread. */
BANET_API const char* banet_last_error(void);
BANET_API const char* banet_status_name(banet_status status); /* "BANET_BUSY" */
BANET_API const char* banet_stage_name(banet_stage stage);    /* "features" */
/* "fp32", "fp16-storage", "fp16"; "buffer", "image"; "fma", "mad"; "cpu", "gpu"; "auto"
   for the AUTO values, "unknown" for values outside the enums. */
BANET_API const char* banet_precision_name(banet_precision precision);
BANET_API const char* banet_storage_name(banet_storage storage);
BANET_API const char* banet_muladd_name(banet_muladd muladd);
BANET_API const char* banet_tiles_name(banet_tiles tiles);
/* "device", "host", "n/a" */
BANET_API const char* banet_timing_source_name(banet_timing_source source);
BANET_API const char* banet_version(void); /* "0.1.0" */

#ifdef __cplusplus
}
#endif

#endif /* BANET_BANET_H */

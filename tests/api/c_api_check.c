/* The C API from C99 (built with -std=c99 -Wall -Wextra -Werror -pedantic-errors): creates
 * a context, computes a synthetic pair with every output, and gets the status of every bad
 * input: NULL pointers, sizes, strides, formats, mismatched pairs, and missing, truncated,
 * corrupt, wrong-shape, wrong-dtype, NaN-holding and other-D models (edited in memory).
 * Exit status 0 when every check passes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "banet/banet.h"

#define W 64
#define H 40

static int failures = 0;

/* The status is `want` and banet_last_error() has a message. */
static void expect(banet_status got, banet_status want, const char* what) {
  const char* message = banet_last_error();
  if (got != want || (want != BANET_OK && message[0] == '\0')) {
    fprintf(stderr, "FAIL %s: %s (expected %s), last error '%s'\n", what, banet_status_name(got),
            banet_status_name(want), message);
    ++failures;
  } else {
    printf("ok   %s: %s%s%s\n", what, banet_status_name(got), want != BANET_OK ? " - " : "",
           want != BANET_OK ? message : "");
  }
}

static unsigned char* readFile(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  unsigned char* bytes;
  long n;
  if (f == NULL) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  bytes = (unsigned char*)malloc((size_t)n);
  if (bytes != NULL && fread(bytes, 1, (size_t)n, f) != (size_t)n) {
    free(bytes);
    bytes = NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return bytes;
}

/* Offset of `needle` inside the first `n` bytes of `hay`, or -1. */
static long find(const unsigned char* hay, size_t n, const char* needle) {
  const size_t len = strlen(needle);
  size_t i;
  for (i = 0; i + len <= n; ++i)
    if (memcmp(hay + i, needle, len) == 0) return (long)i;
  return -1;
}

/* banet_create_from_memory of a copy of the model with `from` replaced by `to` (same length)
   in its JSON header; NULL `from`: the first `keep` bytes only. */
static banet_status createEdited(const unsigned char* model, size_t size, const char* from,
                                 const char* to, size_t keep) {
  unsigned char* copy = (unsigned char*)malloc(size);
  banet_context* context = NULL;
  banet_status status;
  memcpy(copy, model, size);
  if (from != NULL) {
    const long at = find(copy, size, from);
    if (at < 0 || strlen(from) != strlen(to)) {
      fprintf(stderr, "FAIL the fixture header has no '%s'\n", from);
      ++failures;
    } else {
      memcpy(copy + at, to, strlen(to));
    }
  } else {
    size = keep;
  }
  status = banet_create_from_memory(copy, size, NULL, &context);
  free(copy);
  if (status == BANET_OK) banet_destroy(context);
  if (status != BANET_OK && context != NULL) {
    fprintf(stderr, "FAIL a failed create left a context\n");
    ++failures;
  }
  return status;
}

/* A copy of the model with element 0 of `key` (an F16 tensor) set to NaN. */
static banet_status createWithNan(const unsigned char* model, size_t size, const char* key) {
  unsigned char* copy = (unsigned char*)malloc(size);
  banet_context* context = NULL;
  banet_status status;
  unsigned long long header = 0, begin;
  long at;
  int i;
  for (i = 7; i >= 0; --i) header = (header << 8) | model[i];
  memcpy(copy, model, size);
  at = find(copy, (size_t)header + 8, key);
  at = at < 0 ? -1 : find(copy + at, (size_t)header + 8 - (size_t)at, "\"data_offsets\":[") + at;
  if (at < 0) {
    fprintf(stderr, "FAIL no data_offsets for %s\n", key);
    ++failures;
    free(copy);
    return BANET_INTERNAL;
  }
  begin = strtoull((const char*)copy + at + strlen("\"data_offsets\":["), NULL, 10);
  copy[8 + header + begin] = 0x00; /* F16 0x7e00, little-endian: NaN */
  copy[8 + header + begin + 1] = 0x7e;
  status = banet_create_from_memory(copy, size, NULL, &context);
  free(copy);
  if (status == BANET_OK) banet_destroy(context);
  return status;
}

/* The names of values outside each enum: a C caller may pass any int. */
static void checkNamesOfUnknownValues(void) {
  const struct {
    const char* got;
    const char* want;
  } names[] = {
      {banet_status_name((banet_status)-7), "BANET_UNKNOWN_STATUS"},
      {banet_stage_name((banet_stage)BANET_STAGE_COUNT), "unknown"},
      {banet_precision_name((banet_precision)9), "unknown"},
      {banet_storage_name((banet_storage)-1), "unknown"},
      {banet_muladd_name((banet_muladd)1000), "unknown"},
      {banet_tiles_name((banet_tiles)4), "unknown"},
      {banet_timing_source_name((banet_timing_source)-1), "n/a"},
  };
  size_t i;
  for (i = 0; i < sizeof(names) / sizeof(names[0]); ++i) {
    if (strcmp(names[i].got, names[i].want) != 0) {
      fprintf(stderr, "FAIL name %u of an unknown value: '%s', not '%s'\n", (unsigned)i,
              names[i].got, names[i].want);
      ++failures;
    }
  }
  printf("ok   names of unknown enum values\n");
}

int main(void) {
  const char* path = BANET_TEST_DATA_DIR "/banet2d_fixture_weights.safetensors";
  static uint8_t left[H][W][3], right[H][W][3], gray[H][W];
  static float disparity[H][W], confidence[H][W + 2], attention[H][W];
  banet_options options;
  banet_outputs outputs;
  banet_context* context = NULL;
  banet_image l, r, bad;
  banet_outputs bad_out;
  banet_timings timings;
  banet_device_info device;
  banet_config_info config;
  int fp16 = 0;
  size_t size = 0, i;
  unsigned char* model = readFile(path, &size);
  int x, y, c;

  if (model == NULL) {
    fprintf(stderr, "cannot read %s\n", path);
    return 1;
  }
  printf("BANet-CL %s\n", banet_version());
  for (y = 0; y < H; ++y)
    for (x = 0; x < W; ++x) {
      for (c = 0; c < 3; ++c) {
        left[y][x][c] = (uint8_t)((x * 37 + y * 91 + c * 53 + (x * y) % 29) % 256);
        right[y][x][c] = (uint8_t)(((x + 5) * 37 + y * 91 + c * 53 + ((x + 5) * y) % 29) % 256);
      }
      gray[y][x] = left[y][x][1];
    }

  banet_options_init(&options);
  expect(banet_create(path, &options, &context), BANET_OK, "create");
  if (context == NULL) return 1;

  l.width = r.width = W;
  l.height = r.height = H;
  l.stride = r.stride = W * 3;
  l.format = r.format = BANET_PIXEL_RGB8;
  l.data = &left[0][0][0];
  r.data = &right[0][0][0];
  banet_outputs_init(&outputs);
  outputs.disparity.data = &disparity[0][0];
  outputs.disparity.stride = sizeof(disparity[0]);
  outputs.confidence.data = &confidence[0][0];
  outputs.confidence.stride = sizeof(confidence[0]);
  outputs.attention.data = &attention[0][0];
  outputs.attention.stride = sizeof(attention[0]);
  expect(banet_compute(context, &l, &r, &outputs), BANET_OK, "compute a pair");
  for (y = 0; y < H; ++y)
    for (x = 0; x < W; ++x)
      if (!(disparity[y][x] >= 0 && disparity[y][x] <= 188.001f) ||
          !(confidence[y][x] >= 0 && confidence[y][x] <= 1) ||
          !(attention[y][x] >= 0 && attention[y][x] <= 1)) {
        fprintf(stderr, "FAIL output out of range at %d,%d\n", x, y);
        ++failures;
        y = H;
        break;
      }
  timings.struct_size = sizeof(timings);
  expect(banet_get_timings(context, &timings), BANET_OK, "timings");
  printf("     %dx%d pair: %.1f ms\n", W, H, timings.total_ms);

  /* NULL pointers */
  expect(banet_compute(NULL, &l, &r, &outputs), BANET_INVALID_ARGUMENT, "NULL context");
  expect(banet_compute(context, NULL, &r, &outputs), BANET_INVALID_ARGUMENT, "NULL left");
  expect(banet_compute(context, &l, NULL, &outputs), BANET_INVALID_ARGUMENT, "NULL right");
  expect(banet_compute(context, &l, &r, NULL), BANET_INVALID_ARGUMENT, "NULL outputs");
  bad = l;
  bad.data = NULL;
  expect(banet_compute(context, &bad, &r, &outputs), BANET_INVALID_ARGUMENT, "NULL image data");
  bad_out = outputs;
  bad_out.disparity.data = NULL;
  expect(banet_compute(context, &l, &r, &bad_out), BANET_INVALID_ARGUMENT, "NULL disparity");
  expect(banet_create(NULL, NULL, &context), BANET_INVALID_ARGUMENT, "NULL model path");
  if (context != NULL) {
    fprintf(stderr, "FAIL a failed create did not set *context to NULL\n");
    ++failures;
  }
  expect(banet_create(path, NULL, &context), BANET_OK, "create again");
  if (context == NULL) return 1;

  /* sizes, strides, formats */
  bad = l;
  bad.width = 0;
  expect(banet_compute(context, &bad, &bad, &outputs), BANET_INVALID_ARGUMENT, "zero width");
  bad = l;
  bad.height = -40;
  expect(banet_compute(context, &bad, &bad, &outputs), BANET_INVALID_ARGUMENT, "negative height");
  bad = l;
  bad.width = 31;
  expect(banet_compute(context, &bad, &bad, &outputs), BANET_INVALID_ARGUMENT, "width below 32");
  bad = l;
  bad.stride = W * 3 - 1;
  expect(banet_compute(context, &bad, &r, &outputs), BANET_INVALID_ARGUMENT, "short stride");
  bad = r;
  bad.width = W - 1;
  expect(banet_compute(context, &l, &bad, &outputs), BANET_INVALID_ARGUMENT, "size mismatch");
  bad = r;
  bad.format = (banet_pixel_format)7;
  expect(banet_compute(context, &l, &bad, &outputs), BANET_INVALID_ARGUMENT, "unknown format");
  bad_out = outputs;
  bad_out.attention.stride = W * 4 - 4;
  expect(banet_compute(context, &l, &r, &bad_out), BANET_INVALID_ARGUMENT, "short plane stride");
  bad_out = outputs;
  bad_out.struct_size = 0;
  expect(banet_compute(context, &l, &r, &bad_out), BANET_INVALID_ARGUMENT, "outputs struct_size");

  checkNamesOfUnknownValues();

  /* the configuration in use */
  device.struct_size = sizeof(device);
  expect(banet_get_device_info(context, &device), BANET_OK, "device info");
  fp16 = device.fp16_compute;
  config.struct_size = sizeof(config);
  expect(banet_get_config_info(context, &config), BANET_OK, "config info");
  printf("     config %s: %s, %s storage, cb %d, %s, %s tiles\n", config.name,
         banet_precision_name(config.precision), banet_storage_name(config.storage),
         config.channel_block, banet_muladd_name(config.muladd), banet_tiles_name(config.tiles));
  if (config.precision != BANET_PRECISION_FP32 || config.storage == BANET_STORAGE_AUTO ||
      config.muladd == BANET_MULADD_AUTO || config.tiles == BANET_TILES_AUTO) {
    fprintf(stderr, "FAIL the default config is not fp32 or not resolved\n");
    ++failures;
  }

  /* GRAY8 */
  bad = l;
  bad.format = BANET_PIXEL_GRAY8;
  bad.stride = W;
  bad.data = &gray[0][0];
  expect(banet_compute(context, &bad, &bad, &outputs), BANET_OK, "gray pair");
  banet_destroy(context);

  /* options */
  options.precision = (banet_precision)5;
  expect(banet_create(path, &options, &context), BANET_INVALID_ARGUMENT, "unknown precision");
  banet_options_init(&options);
  options.storage = (banet_storage)9;
  expect(banet_create(path, &options, &context), BANET_INVALID_ARGUMENT, "unknown storage");
  banet_options_init(&options);
  options.channel_block = 12;
  expect(banet_create(path, &options, &context), BANET_INVALID_ARGUMENT, "bad channel block");
  banet_options_init(&options);
  options.storage = BANET_STORAGE_IMAGE;
  options.channel_block = 16;
  expect(banet_create(path, &options, &context), BANET_INVALID_ARGUMENT, "images with cb 16");
  banet_options_init(&options);
  options.config = "cb=3";
  expect(banet_create(path, &options, &context), BANET_INVALID_ARGUMENT, "bad config spec");
  banet_options_init(&options);
  options.precision = BANET_PRECISION_FP16;
  expect(banet_create(path, &options, &context), fp16 ? BANET_OK : BANET_UNSUPPORTED,
         "fp16 arithmetic");
  banet_destroy(context);
  context = NULL;
  banet_options_init(&options);
  options.device = BANET_DEVICE_EXPLICIT;
  options.platform_index = 42;
  expect(banet_create(path, &options, &context), BANET_DEVICE_NOT_FOUND, "no such device");

  /* models */
  expect(banet_create(BANET_TEST_DATA_DIR "/no_such_model.safetensors", NULL, &context),
         BANET_MODEL_FILE, "missing model");
  expect(createEdited(model, size, NULL, NULL, size / 2), BANET_MODEL_FORMAT, "truncated model");
  expect(createEdited(model, size, "{\"__metadata__\"", "[\"__metadata__\"", 0), BANET_MODEL_FORMAT,
         "corrupt model");
  expect(
      createEdited(model, size, "\"fnet.conv_stem.weight\":{\"dtype\":\"F16\",\"shape\":[32,3,3,3]",
                   "\"fnet.conv_stem.weight\":{\"dtype\":\"F16\",\"shape\":[32,3,9,1]", 0),
      BANET_MODEL_FORMAT, "wrong-shape model");
  expect(createEdited(model, size, "\"fnet.bn1.running_var\":{\"dtype\":\"F16\"",
                      "\"fnet.bn1.running_var\":{\"dtype\":\"I16\"", 0),
         BANET_MODEL_FORMAT, "wrong-dtype model");
  expect(createWithNan(model, size, "\"spx_4.0.conv.weight\""), BANET_MODEL_FORMAT,
         "NaN-holding model");
  expect(createEdited(model, size, "\"max_disp\":\"192\"", "\"max_disp\":\"160\"", 0),
         BANET_MODEL_FORMAT, "other-D model");
  for (i = 0; i < 8; ++i) model[i] = 0xff; /* header length beyond the file */
  expect(createEdited(model, size, NULL, NULL, size), BANET_MODEL_FORMAT, "bad header length");
  free(model);

  if (failures > 0) {
    fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  printf("all checks passed\n");
  return 0;
}

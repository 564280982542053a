/* A C99 program against the installed BANet-CL: reads a pair of binary PPM (P6) images,
 * computes the disparity with the C API and prints the centre pixel's value.
 *   banet_consumer_c MODEL LEFT.ppm RIGHT.ppm [EXPECTED]
 * With EXPECTED it fails (exit 1) unless the centre disparity is within 1e-3 px of it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <banet/banet.h>

/* Reads a P6 PPM with maxval 255 (no comments); returns malloc'ed RGB8 or NULL. */
static unsigned char* read_ppm(const char* path, int* width, int* height) {
  FILE* f = fopen(path, "rb");
  unsigned char* rgb = NULL;
  int maxval = 0;
  size_t n = 0;
  if (f == NULL) return NULL;
  if (fscanf(f, "P6 %d %d %d", width, height, &maxval) == 3 && maxval == 255 && fgetc(f) != EOF &&
      *width > 0 && *height > 0) {
    n = (size_t)*width * (size_t)*height * 3;
    rgb = (unsigned char*)malloc(n);
    if (rgb != NULL && fread(rgb, 1, n, f) != n) {
      free(rgb);
      rgb = NULL;
    }
  }
  fclose(f);
  return rgb;
}

int main(int argc, char** argv) {
  banet_options options;
  banet_context* context = NULL;
  banet_image left, right;
  banet_outputs outputs;
  banet_status status;
  float* disparity = NULL;
  float centre = 0.f;
  int w = 0, h = 0, rw = 0, rh = 0, rc = 1;
  unsigned char* l = NULL;
  unsigned char* r = NULL;

  if (argc != 4 && argc != 5) {
    fprintf(stderr, "usage: %s MODEL LEFT.ppm RIGHT.ppm [EXPECTED]\n", argv[0]);
    return 2;
  }
  printf("libbanet %s\n", banet_version());
  l = read_ppm(argv[2], &w, &h);
  r = read_ppm(argv[3], &rw, &rh);
  if (l == NULL || r == NULL || w != rw || h != rh) {
    fprintf(stderr, "cannot read the pair %s %s\n", argv[2], argv[3]);
    goto done;
  }

  banet_options_init(&options);
  status = banet_create(argv[1], &options, &context);
  if (status != BANET_OK) {
    fprintf(stderr, "banet_create: %s: %s\n", banet_status_name(status), banet_last_error());
    goto done;
  }
  left.width = w;
  left.height = h;
  left.stride = (ptrdiff_t)w * 3;
  left.format = BANET_PIXEL_RGB8;
  left.data = l;
  right = left;
  right.data = r;
  disparity = (float*)malloc((size_t)w * (size_t)h * sizeof(float));
  if (disparity == NULL) goto done;
  banet_outputs_init(&outputs);
  outputs.disparity.data = disparity;
  outputs.disparity.stride = (ptrdiff_t)(w * sizeof(float));
  status = banet_compute(context, &left, &right, &outputs);
  if (status != BANET_OK) {
    fprintf(stderr, "banet_compute: %s: %s\n", banet_status_name(status), banet_last_error());
    goto done;
  }
  centre = disparity[(size_t)(h / 2) * (size_t)w + (size_t)(w / 2)];
  printf("centre disparity (%d, %d) of %dx%d: %.6f px\n", w / 2, h / 2, w, h, centre);
  rc = 0;
  if (argc == 5 && !(fabs(centre - atof(argv[4])) <= 1e-3)) {
    fprintf(stderr, "expected %s px\n", argv[4]);
    rc = 1;
  }

done:
  banet_destroy(context);
  free(disparity);
  free(l);
  free(r);
  return rc;
}

/* Compiled as C: proves oic/oic.h is a C header, and exercises the API from C. c_api_test.cc compares what
 * these functions compute with the C++ decoder's results. */
#include <stdlib.h>
#include <string.h>

#include "oic/oic.h"

/* Decodes data and returns the sum of all voxel coordinates, or -1 - status on failure. */
long long oic_c_sum_of_coordinates(const uint8_t* data, size_t size) {
  oic_object* object = NULL;
  char error[128];
  oic_status status = oic_decode(data, size, NULL, &object, error, sizeof error);
  if (status != OIC_OK) return -1 - (long long)status;
  uint64_t n = oic_voxel_count(object);
  uint32_t* xyz = (uint32_t*)malloc((size_t)(n * 3 + 1) * sizeof *xyz);
  long long sum = 0;
  if (xyz && oic_voxels(object, xyz, (size_t)n * 3) == OIC_OK) {
    for (uint64_t i = 0; i < n * 3; ++i) sum += xyz[i];
  }
  free(xyz);
  oic_object_destroy(object);
  return sum;
}

/* Everything the C API reads out of one stream, reduced to numbers. c_api_test.cc holds the same struct. */
typedef struct oic_c_summary {
  int status; /* of the decode, or of the first query that failed */
  uint32_t version_major, version_minor, profile, resolution, depth, image_count, camera_count, has_tbvo;
  uint64_t voxel_count, node_count;
  uint64_t level_counts[17];
  uint64_t level_coordinate_sums[17]; /* per level 0..depth: x + y + z over the cut's cells */
  double camera_sum;                  /* every float field of every camera */
  uint64_t camera_size_sum;           /* width + 2 * height + 4 * orthographic over the cameras */
  uint64_t pixel_sum;                 /* every RGBA byte of every image, byte i weighted by (i % 7 + 1) */
  uint32_t alpha_images, jpeg_images;
  uint64_t tbvo_sum; /* index i weighted by (i % 5 + 1) */
} oic_c_summary;

size_t oic_c_summary_size(void) { return sizeof(oic_c_summary); }

static int summarize(const oic_object* object, oic_c_summary* s) {
  oic_status status = oic_format_version(object, &s->version_major, &s->version_minor);
  if (status != OIC_OK) return status;
  s->profile = (uint32_t)oic_object_profile(object);
  s->resolution = oic_resolution(object);
  s->depth = oic_depth(object);
  s->image_count = oic_image_count(object);
  s->camera_count = oic_camera_count(object);
  s->has_tbvo = (uint32_t)oic_has_voxel_image_index(object);
  s->voxel_count = oic_voxel_count(object);
  s->node_count = oic_node_count(object);
  if (s->depth > 16) return OIC_ERROR_CORRUPT;
  status = oic_level_counts(object, s->level_counts, 17);
  if (status != OIC_OK) return status;
  for (uint32_t level = 0; level <= s->depth; ++level) {
    const uint64_t cells = s->level_counts[level];
    uint32_t* xyz = (uint32_t*)malloc((size_t)(cells * 3 + 1) * sizeof *xyz);
    if (!xyz) return OIC_ERROR_OUT_OF_MEMORY;
    status = oic_voxels_at_level(object, level, xyz, (size_t)cells * 3);
    for (uint64_t i = 0; status == OIC_OK && i < cells * 3; ++i) s->level_coordinate_sums[level] += xyz[i];
    free(xyz);
    if (status != OIC_OK) return status;
  }
  for (uint32_t i = 0; i < s->camera_count; ++i) {
    oic_camera c;
    uint32_t width = 0, height = 0;
    int has_alpha = 0;
    oic_image_codec codec = OIC_IMAGE_CODEC_PNG;
    status = oic_camera_at(object, i, &c);
    if (status != OIC_OK) return status;
    for (int k = 0; k < 3; ++k) s->camera_sum += c.position[k];
    for (int k = 0; k < 4; ++k) s->camera_sum += c.orientation[k];
    s->camera_sum += c.field_of_view[0] + c.field_of_view[1] + c.near_plane + c.far_plane;
    s->camera_size_sum += c.width + 2 * (uint64_t)c.height + 4 * (uint64_t)c.orthographic;
    status = oic_image_info(object, i, &width, &height, &has_alpha, &codec);
    if (status != OIC_OK) return status;
    if (width != c.width || height != c.height) return OIC_ERROR_CORRUPT;
    s->alpha_images += has_alpha ? 1 : 0;
    s->jpeg_images += codec == OIC_IMAGE_CODEC_JPEG ? 1 : 0;
    const uint8_t* rgba = oic_image_rgba(object, i);
    if (!rgba) return OIC_ERROR_CORRUPT;
    for (size_t p = 0; p < (size_t)width * height * 4; ++p) s->pixel_sum += rgba[p] * (uint64_t)(p % 7 + 1);
  }
  const uint8_t* index = oic_voxel_image_index(object);
  if ((index != NULL) != (s->has_tbvo != 0)) return OIC_ERROR_CORRUPT;
  for (uint64_t i = 0; index && i < s->voxel_count; ++i) s->tbvo_sum += index[i] * (i % 5 + 1);
  return OIC_OK;
}

/* Decodes data (or, when path is not NULL, the file at path) and summarizes it into *out. */
int oic_c_summarize(const uint8_t* data, size_t size, const char* path, oic_c_summary* out) {
  memset(out, 0, sizeof *out);
  oic_object* object = NULL;
  out->status =
      path ? oic_decode_file(path, NULL, &object, NULL, 0) : oic_decode(data, size, NULL, &object, NULL, 0);
  if (out->status != OIC_OK) return out->status;
  out->status = summarize(object, out);
  oic_object_destroy(object);
  return out->status;
}

/* The argument checks, from C: 0 when every one holds, else the line of the first that does not. data must be
 * a valid stream with at least one voxel and one image. */
#define CHECK(condition)               \
  do {                                 \
    if (!(condition)) return __LINE__; \
  } while (0)
int oic_c_argument_checks(const uint8_t* data, size_t size) {
  oic_object* object = NULL;
  CHECK(oic_decode(data, size, NULL, &object, NULL, 0) == OIC_OK && object != NULL);
  const uint32_t depth = oic_depth(object);
  uint64_t counts[17];
  uint32_t xyz[3] = {7, 7, 7};
  oic_camera camera;
  const uint32_t images = oic_image_count(object);
  CHECK(images > 0 && oic_voxel_count(object) > 0 && depth > 0);
  CHECK(oic_level_counts(object, counts, depth) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_level_counts(object, NULL, 17) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_level_counts(object, counts, depth + 1) == OIC_OK && counts[depth] == oic_voxel_count(object));
  CHECK(oic_voxels(object, NULL, 0) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxels_at_level(object, depth + 1, xyz, 3) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxels_at_level(object, 0, xyz, 2) == OIC_ERROR_INVALID_ARGUMENT && xyz[0] == 7);
  CHECK(oic_voxels_at_level(object, 0, xyz, 3) == OIC_OK && xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0);
  CHECK(oic_camera_at(object, images, &camera) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_camera_at(object, 0, NULL) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_image_info(object, images, NULL, NULL, NULL, NULL) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_image_info(object, 0, NULL, NULL, NULL, NULL) == OIC_OK);
  CHECK(oic_image_rgba(object, images) == NULL && oic_image_rgba(object, 0) != NULL);
  CHECK(oic_format_version(object, NULL, NULL) == OIC_OK);
  oic_object_destroy(object);

  /* A NULL object. */
  CHECK(oic_resolution(NULL) == 0 && oic_depth(NULL) == 0 && oic_voxel_count(NULL) == 0);
  CHECK(oic_node_count(NULL) == 0 && oic_node_bytes(NULL) == NULL && oic_image_count(NULL) == 0);
  CHECK(oic_camera_count(NULL) == 0 && oic_has_voxel_image_index(NULL) == 0 &&
        oic_voxel_image_index(NULL) == NULL);
  CHECK(oic_object_profile(NULL) == OIC_PROFILE_RAW && oic_image_rgba(NULL, 0) == NULL);
  CHECK(oic_format_version(NULL, NULL, NULL) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_level_counts(NULL, counts, 17) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxels(NULL, xyz, 3) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxels_at_level(NULL, 0, xyz, 3) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_camera_at(NULL, 0, &camera) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_image_info(NULL, 0, NULL, NULL, NULL, NULL) == OIC_ERROR_INVALID_ARGUMENT);
  oic_cube_mapping(NULL, NULL, NULL);
  oic_object_destroy(NULL);

  /* Limits from C. */
  oic_limits limits;
  CHECK(oic_limits_init(&limits, sizeof limits - 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_limits_init(NULL, sizeof limits) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_limits_init(&limits, sizeof limits) == OIC_OK && limits.struct_size == sizeof limits);
  limits.max_depth = depth - 1;
  char error[256];
  CHECK(oic_decode(data, size, &limits, &object, error, sizeof error) == OIC_ERROR_LIMIT_EXCEEDED &&
        object == NULL);
  CHECK(strstr(error, "octree levels") != NULL);
  limits.max_depth = depth;
  CHECK(oic_decode(data, size, &limits, &object, error, sizeof error) == OIC_OK);
  oic_object_destroy(object);
  CHECK(oic_decode_file(NULL, NULL, &object, error, sizeof error) == OIC_ERROR_INVALID_ARGUMENT &&
        object == NULL);
  CHECK(oic_decode_file("/nonexistent/oic/file.oic", NULL, NULL, NULL, 0) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_decode_file("/nonexistent/oic/file.oic", NULL, &object, error, sizeof error) == OIC_ERROR_IO);
  CHECK(strstr(error, "'/nonexistent/oic/file.oic'") != NULL);
  return 0;
}

/* The voxel colour calls, from C: 0 when every check holds, else the line of the first that does not. data
 * must be a valid stream with voxels and images, bare one with voxels and without images. *colour_sum
 * receives the sum of every RGBA byte of every level's colours (byte i weighted by i % 7 + 1) and *image_sum
 * that of every level's chosen images (image + 1, weighted by i % 5 + 1), for c_api_test.cc to compare. */
int oic_c_voxel_colour_checks(const uint8_t* data, size_t size, const uint8_t* bare, size_t bare_size,
                              uint64_t* colour_sum, uint64_t* image_sum) {
  oic_object* object = NULL;
  *colour_sum = *image_sum = 0;
  CHECK(oic_decode(data, size, NULL, &object, NULL, 0) == OIC_OK);
  const uint32_t depth = oic_depth(object);
  const uint32_t images = oic_image_count(object);
  uint64_t counts[17];
  CHECK(depth <= 16 && oic_level_counts(object, counts, 17) == OIC_OK && counts[depth] > 0 && images > 0);
  for (uint32_t level = 0; level <= depth; ++level) {
    const uint64_t n = counts[level];
    uint8_t* rgba = (uint8_t*)malloc((size_t)n * 4 + 1);
    int32_t* chosen = (int32_t*)malloc(((size_t)n + 1) * sizeof *chosen);
    CHECK(rgba && chosen);
    rgba[n * 4] = 77;
    chosen[n] = 77;
    CHECK(oic_voxel_colours_at_level(object, level, rgba, (size_t)n * 4) == OIC_OK && rgba[n * 4] == 77);
    CHECK(oic_voxel_chosen_images_at_level(object, level, chosen, (size_t)n) == OIC_OK && chosen[n] == 77);
    for (uint64_t i = 0; i < n * 4; ++i) *colour_sum += rgba[i] * (i % 7 + 1);
    for (uint64_t i = 0; i < n; ++i) {
      CHECK(chosen[i] >= -1 && chosen[i] < (int32_t)images);
      *image_sum += (uint64_t)(chosen[i] + 1) * (i % 5 + 1);
    }
    /* One value short: refused, nothing written. */
    memset(rgba, 9, (size_t)n * 4);
    CHECK(oic_voxel_colours_at_level(object, level, rgba, (size_t)n * 4 - 1) == OIC_ERROR_INVALID_ARGUMENT);
    CHECK(rgba[0] == 9 && rgba[n * 4 - 1] == 9);
    chosen[0] = 55;
    CHECK(oic_voxel_chosen_images_at_level(object, level, chosen, (size_t)n - 1) ==
          OIC_ERROR_INVALID_ARGUMENT);
    CHECK(chosen[0] == 55);
    if (level == depth) {
      /* The full-depth calls are the last level's. */
      uint8_t* again = (uint8_t*)malloc((size_t)n * 4);
      CHECK(again != NULL);
      CHECK(oic_voxel_colours(object, again, (size_t)n * 4) == OIC_OK);
      CHECK(oic_voxel_colours_at_level(object, level, rgba, (size_t)n * 4) == OIC_OK);
      const int same = memcmp(again, rgba, (size_t)n * 4) == 0;
      free(again);
      CHECK(same);
      CHECK(oic_voxel_colours(object, rgba, (size_t)n * 4 - 1) == OIC_ERROR_INVALID_ARGUMENT);
      CHECK(oic_voxel_chosen_images(object, chosen, (size_t)n) == OIC_OK);
      CHECK(oic_voxel_chosen_images(object, chosen, (size_t)n - 1) == OIC_ERROR_INVALID_ARGUMENT);
    }
    free(rgba);
    free(chosen);
  }
  uint8_t rgba[4] = {1, 2, 3, 4};
  int32_t chosen[1] = {5};
  CHECK(oic_voxel_colours(object, NULL, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_chosen_images(object, NULL, 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_colours_at_level(object, depth + 1, rgba, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_colours_at_level(object, UINT32_MAX, rgba, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_chosen_images_at_level(object, depth + 1, chosen, 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(rgba[0] == 1 && chosen[0] == 5);
  oic_object_destroy(object);

  /* A NULL object; a stream without reference images. */
  CHECK(oic_voxel_colours(NULL, rgba, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_colours_at_level(NULL, 0, rgba, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_chosen_images(NULL, chosen, 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_chosen_images_at_level(NULL, 0, chosen, 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_decode(bare, bare_size, NULL, &object, NULL, 0) == OIC_OK);
  CHECK(oic_image_count(object) == 0 && oic_voxel_count(object) > 0);
  CHECK(oic_voxel_colours_at_level(object, 0, rgba, 4) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(oic_voxel_chosen_images_at_level(object, 0, chosen, 1) == OIC_ERROR_INVALID_ARGUMENT);
  CHECK(rgba[0] == 1 && chosen[0] == 5);
  oic_object_destroy(object);
  return 0;
}

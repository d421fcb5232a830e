/* Decodes a .oic file with the C API and prints what it holds: header, octree, cameras, images and the
 * voxels' mean colour.
 *
 *   decode model.oic
 *
 * Errors go to stderr as one line; the exit status is 0 on success, 1 when the file cannot be decoded, 2 on a
 * usage error. Builds against the installed package (examples/CMakeLists.txt) or with pkg-config:
 *   cc decode.c $(pkg-config --cflags --libs oic) -o decode
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <oic/oic.h>

static const char* profile_name(oic_profile profile) { return profile == OIC_PROFILE_AFX ? "afx" : "raw"; }
static const char* codec_name(oic_image_codec codec) {
  return codec == OIC_IMAGE_CODEC_JPEG ? "JPEG" : "PNG";
}

/* The octree's levels and the bounding box of its voxels; 0, or 1 after printing why it failed. */
static int print_octree(const oic_object* object) {
  const uint32_t depth = oic_depth(object);
  const uint64_t voxels = oic_voxel_count(object);
  uint64_t* counts = malloc((depth + 1) * sizeof *counts);
  uint32_t* xyz = malloc((size_t)(voxels * 3 + 1) * sizeof *xyz);
  oic_status status = OIC_ERROR_OUT_OF_MEMORY;
  if (counts && xyz && (status = oic_level_counts(object, counts, depth + 1)) == OIC_OK &&
      (status = oic_voxels(object, xyz, (size_t)voxels * 3)) == OIC_OK) {
    printf("nodes: %llu\n", (unsigned long long)oic_node_count(object));
    printf("voxels: %llu\n", (unsigned long long)voxels);
    for (uint32_t level = 0; level <= depth; ++level) {
      printf("level %u: %llu\n", level, (unsigned long long)counts[level]);
    }
    if (voxels > 0) {
      uint32_t lo[3] = {xyz[0], xyz[1], xyz[2]}, hi[3] = {xyz[0], xyz[1], xyz[2]};
      for (uint64_t i = 1; i < voxels; ++i) {
        for (int a = 0; a < 3; ++a) {
          const uint32_t v = xyz[3 * i + a];
          if (v < lo[a]) lo[a] = v;
          if (v > hi[a]) hi[a] = v;
        }
      }
      printf("voxel bounds: (%u, %u, %u) to (%u, %u, %u)\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    }
  }
  free(counts);
  free(xyz);
  if (status != OIC_OK) fprintf(stderr, "decode: reading the octree: %s\n", oic_status_string(status));
  return status == OIC_OK ? 0 : 1;
}

static int print_views(const oic_object* object) {
  const uint32_t cameras = oic_camera_count(object);
  printf("cameras: %u\n", cameras);
  for (uint32_t i = 0; i < cameras; ++i) {
    oic_camera c;
    uint32_t width = 0, height = 0;
    int has_alpha = 0;
    oic_image_codec codec = OIC_IMAGE_CODEC_PNG;
    oic_status status = oic_camera_at(object, i, &c);
    if (status == OIC_OK) status = oic_image_info(object, i, &width, &height, &has_alpha, &codec);
    if (status != OIC_OK) {
      fprintf(stderr, "decode: reading camera %u: %s\n", i, oic_status_string(status));
      return 1;
    }
    printf(
        "camera %u: %s, position (%g, %g, %g), orientation (%g, %g, %g, %g), field of view (%g, %g), "
        "near %g, far %g\n",
        i, c.orthographic ? "orthographic" : "perspective", c.position[0], c.position[1], c.position[2],
        c.orientation[0], c.orientation[1], c.orientation[2], c.orientation[3], c.field_of_view[0],
        c.field_of_view[1], c.near_plane, c.far_plane);
    printf("image %u: %ux%u, %s%s\n", i, width, height, codec_name(codec), has_alpha ? ", alpha" : "");
  }
  printf("voxel image index: %s\n", oic_has_voxel_image_index(object) ? "yes" : "no");
  return 0;
}

/* The voxels' mean colour from the reference images (what `oicdec -o x.ply` writes, averaged); 0, or 1 after
 * printing why it failed. A stream without images has no colours. */
static int print_colour(const oic_object* object) {
  const uint64_t voxels = oic_voxel_count(object);
  if (oic_image_count(object) == 0 || voxels == 0) return 0;
  uint8_t* rgba = malloc((size_t)voxels * 4);
  oic_status status = OIC_ERROR_OUT_OF_MEMORY;
  if (rgba && (status = oic_voxel_colours(object, rgba, (size_t)voxels * 4)) == OIC_OK) {
    uint64_t sum[3] = {0, 0, 0};
    for (uint64_t i = 0; i < voxels; ++i) {
      for (int c = 0; c < 3; ++c) sum[c] += rgba[4 * i + c];
    }
    printf("mean voxel colour: (%llu, %llu, %llu)\n", (unsigned long long)(sum[0] / voxels),
           (unsigned long long)(sum[1] / voxels), (unsigned long long)(sum[2] / voxels));
  }
  free(rgba);
  if (status != OIC_OK) fprintf(stderr, "decode: colouring the voxels: %s\n", oic_status_string(status));
  return status == OIC_OK ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s FILE.oic\n", argc > 0 ? argv[0] : "decode");
    return 2;
  }
  oic_object* object = NULL;
  char error[512];
  const oic_status status = oic_decode_file(argv[1], NULL, &object, error, sizeof error);
  if (status != OIC_OK) {
    fprintf(stderr, "decode: %s\n", error);
    return 1;
  }
  uint32_t major = 0, minor = 0;
  double origin[3], scale = 0;
  oic_format_version(object, &major, &minor);
  oic_cube_mapping(object, origin, &scale);
  printf("oic %s\n", oic_version_string());
  printf("format: %u.%u, profile %s\n", major, minor, profile_name(oic_object_profile(object)));
  printf("resolution: %u, depth %u\n", oic_resolution(object), oic_depth(object));
  printf("cube: origin (%g, %g, %g), scale %g\n", origin[0], origin[1], origin[2], scale);
  const int failed = print_octree(object) || print_views(object) || print_colour(object);
  oic_object_destroy(object);
  return failed ? 1 : 0;
}

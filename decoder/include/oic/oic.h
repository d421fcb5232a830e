/* oic: the embedded OctreeImage decoder's C API. Stable: functions are only ever added.
 *
 * Decode a whole .oic bitstream held in memory into an object, read the octree out of it, destroy it:
 *
 *   oic_object* object = NULL;
 *   char error[256];
 *   if (oic_decode(data, size, NULL, &object, error, sizeof error) != OIC_OK) { puts(error); return; }
 *   uint64_t n = oic_voxel_count(object);
 *   uint32_t* xyz = malloc(n * 3 * sizeof *xyz);
 *   oic_voxels(object, xyz, n * 3);
 *   oic_object_destroy(object);
 *
 * Every function is safe on hostile input: errors are returned, never raised, and allocation is bounded by
 * the limits (oic_default_limits). No global state: objects are independent and may live on different threads.
 */
#ifndef OIC_OIC_H_
#define OIC_OIC_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum oic_status {
  OIC_OK = 0,
  OIC_ERROR_INVALID_ARGUMENT = 1, /* a NULL pointer, a buffer too small */
  OIC_ERROR_TRUNCATED = 2,        /* the stream ends before its structure does */
  OIC_ERROR_CORRUPT = 3,          /* malformed: bad magic, CRC mismatch, inconsistent counts */
  OIC_ERROR_LIMIT_EXCEEDED = 4,   /* the stream asks for more than the limits allow */
  OIC_ERROR_UNSUPPORTED = 5,      /* a newer format version or an unknown coding profile */
  OIC_ERROR_IO = 6,
  OIC_ERROR_OUT_OF_MEMORY = 7
} oic_status;

typedef struct oic_limits {
  uint64_t max_nodes;        /* internal node bytes of the octree */
  uint64_t max_voxels;       /* occupied voxels */
  uint32_t max_images;       /* reference images */
  uint64_t max_image_pixels; /* pixels of one reference image */
  uint64_t max_memory_bytes; /* everything one decode allocates */
} oic_limits;

typedef struct oic_object oic_object;

/* "0.1.0" */
const char* oic_version_string(void);
/* A short English name of a status ("corrupt"). */
const char* oic_status_string(oic_status status);
void oic_default_limits(oic_limits* limits);

/* Decodes a whole bitstream. limits may be NULL (defaults). On success *out owns the result; on failure *out is
 * NULL and, when error is not NULL, a one-line message naming the chunk, field and byte offset is written there
 * (truncated to error_size, always NUL-terminated). */
oic_status oic_decode(const uint8_t* data, size_t size, const oic_limits* limits, oic_object** out, char* error,
                      size_t error_size);
void oic_object_destroy(oic_object* object);

/* The octree. */
uint32_t oic_resolution(const oic_object* object); /* octreeResolution R */
uint32_t oic_depth(const oic_object* object);      /* L = ceil(log2 R) */
uint64_t oic_voxel_count(const oic_object* object);
uint64_t oic_node_count(const oic_object* object);
/* The breadth-first node bytes (the node's `octree` field); valid until the object is destroyed. */
const uint8_t* oic_node_bytes(const oic_object* object);
/* Voxel i's centre in model coordinates is origin + (index + 0.5) * scale. */
void oic_cube_mapping(const oic_object* object, double origin[3], double* scale);
/* Writes x, y, z of every voxel (Morton order) into xyz, which holds capacity values (>= 3 * voxel count). */
oic_status oic_voxels(const oic_object* object, uint32_t* xyz, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* OIC_OIC_H_ */

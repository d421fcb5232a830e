/* oic: the embedded OctreeImage decoder's C API. Stable: functions are only ever added.
 *
 * Decode a whole .oic bitstream (from memory or a file) into an object, read the octree, cameras and images
 * out of it, destroy it:
 *
 *   oic_object* object = NULL;
 *   char error[256];
 *   if (oic_decode_file("model.oic", NULL, &object, error, sizeof error) != OIC_OK) { puts(error); return; }
 *   uint64_t n = oic_voxel_count(object);
 *   uint32_t* xyz = malloc(n * 3 * sizeof *xyz);
 *   oic_voxels(object, xyz, n * 3);
 *   oic_object_destroy(object);
 *
 * Conventions:
 * - Every function is safe on hostile input and on NULL arguments: errors are returned, never raised (no C++
 *   exception crosses this API), and allocation is bounded by the limits (oic_default_limits).
 * - A query on a NULL object returns 0 (or NULL, or OIC_ERROR_INVALID_ARGUMENT when it returns a status).
 * - Arrays the object owns (node bytes, image pixels, voxel image indices) come back as pointers valid until
 *   oic_object_destroy; arrays computed on request (voxels, level counts, voxel colours) are copied into the
 *   caller's buffer, whose capacity (in elements) is checked: too small is OIC_ERROR_INVALID_ARGUMENT and
 *   nothing is written. The buffer may be NULL only when there is nothing to write (an empty octree).
 * - No global state: objects are independent, may live on different threads, and a const query may run on
 *   several threads at once.
 *
 * ABI (liboic.so.0): within soname 0, functions and enum values are only added and never change meaning;
 * oic_camera is frozen (it mirrors the format's camera record); oic_limits only grows at its end, and its
 * struct_size says how much of it the caller has (see oic_limits).
 */
#ifndef OIC_OIC_H_
#define OIC_OIC_H_

#include <stddef.h>
#include <stdint.h>

/* Marks the exported functions. liboic.so is built with hidden visibility, so only these are exported. */
#ifndef OIC_API
#if defined(__GNUC__) || defined(__clang__)
#define OIC_API __attribute__((visibility("default")))
#else
#define OIC_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum oic_status {
  OIC_OK = 0,
  OIC_ERROR_INVALID_ARGUMENT = 1, /* a NULL pointer, a buffer too small, an index out of range */
  OIC_ERROR_TRUNCATED = 2,        /* the stream ends before its structure does */
  OIC_ERROR_CORRUPT = 3,          /* malformed: bad magic, CRC mismatch, inconsistent counts */
  OIC_ERROR_LIMIT_EXCEEDED = 4,   /* the stream (or file) asks for more than the limits allow */
  OIC_ERROR_UNSUPPORTED = 5,      /* a newer format version or an unknown coding profile */
  OIC_ERROR_IO = 6,               /* a file could not be opened or read */
  OIC_ERROR_OUT_OF_MEMORY = 7,    /* the system refused an allocation within the limits */
  OIC_ERROR_INTERNAL = 8          /* a broken invariant of oic itself, never the stream's fault: a bug */
} oic_status;

/* How the octree's node bytes are coded in the stream (the header's profile field). */
typedef enum oic_profile {
  OIC_PROFILE_RAW = 0, /* stored as they are */
  OIC_PROFILE_AFX = 1, /* adaptive range coding with symmetry-reduced contexts */
  OIC_PROFILE_CM = 2   /* oic's extension: context-mixed binary arithmetic coding */
} oic_profile;

/* How a reference image's colour is coded (the IMAG chunk's colour_codec field). */
/* OIC_IMAGE_CODEC_AV1 is oic's extension to the AFX codecs (docs/bitstream.md §5). */
typedef enum oic_image_codec {
  OIC_IMAGE_CODEC_PNG = 1,
  OIC_IMAGE_CODEC_JPEG = 2,
  OIC_IMAGE_CODEC_AV1 = 3
} oic_image_codec;

/* What one decode may be asked to build; every count read from a stream is checked against these before
 * anything it sizes is allocated. Fill it with oic_default_limits (or oic_limits_init), then lower fields.
 *
 * Growth: later versions only append fields. struct_size is the size of the struct the caller has; a decode
 * takes the fields that lie within it and the defaults for the rest, and refuses (OIC_ERROR_INVALID_ARGUMENT)
 * a struct_size smaller than this first layout's (48 bytes) or larger than the library's own. */
typedef struct oic_limits {
  uint32_t struct_size;      /* bytes of this struct the caller has: sizeof(oic_limits) */
  uint32_t max_depth;        /* octree levels L = ceil(log2 octreeResolution); the format's maximum is 16 */
  uint64_t max_nodes;        /* internal node bytes of the octree */
  uint64_t max_voxels;       /* occupied voxels */
  uint64_t max_image_pixels; /* pixels of one reference image */
  uint64_t max_memory_bytes; /* everything one decode allocates; oic_decode_file refuses a larger file */
  uint32_t max_images;       /* reference images */
  uint32_t reserved;         /* 0; explicit padding, so a later field never lands in bytes left unset */
} oic_limits;

/* A reference camera: the fields of one DepthImage node (VRML conventions, docs/bitstream.md section 4) and
 * the size of its image. The default camera looks down -Z with +Y up; orientation rotates it. */
typedef struct oic_camera {
  float position[3];      /* the eye */
  float orientation[4];   /* rotation axis x, y, z and angle in radians */
  float field_of_view[2]; /* perspective: full horizontal and vertical angles; orthographic: view width,
                             height */
  float near_plane;
  float far_plane;
  uint32_t orthographic; /* 1 orthographic, 0 perspective */
  uint32_t width;        /* the image size in pixels */
  uint32_t height;
} oic_camera;

typedef struct oic_object oic_object;

/* "0.1.0" */
OIC_API const char* oic_version_string(void);
/* A short English name of a status ("corrupt"). */
OIC_API const char* oic_status_string(oic_status status);

/* The default limits for the layout of this header version (struct_size = 48, max_depth = 16, 2^28 nodes,
 * 2^30 voxels, 4096 images, 2^26 pixels an image, 4 GiB). Later versions keep filling exactly this layout;
 * oic_limits_init is the form that follows the struct as it grows. */
OIC_API void oic_default_limits(oic_limits* limits);
/* The defaults for a struct of struct_size bytes (pass sizeof(oic_limits)): writes only the fields within it
 * and sets limits->struct_size. OIC_ERROR_INVALID_ARGUMENT (nothing written) for a NULL pointer or a size the
 * library does not know. */
OIC_API oic_status oic_limits_init(oic_limits* limits, size_t struct_size);

/* Decodes a whole bitstream. limits may be NULL (defaults). On success *out owns the result; on failure *out
 * is NULL and, when error is not NULL, a one-line message naming the chunk, field and byte offset is written
 * there (truncated to error_size, always NUL-terminated). */
OIC_API oic_status oic_decode(const uint8_t* data, size_t size, const oic_limits* limits, oic_object** out,
                              char* error, size_t error_size);
/* The same for the file at path. A file larger than limits->max_memory_bytes is refused
 * (OIC_ERROR_LIMIT_EXCEEDED) before it is read; a file that cannot be opened or read is OIC_ERROR_IO with a
 * message naming the path. */
OIC_API oic_status oic_decode_file(const char* path, const oic_limits* limits, oic_object** out, char* error,
                                   size_t error_size);
OIC_API void oic_object_destroy(oic_object* object);

/* The header. */
/* The stream's format version (major is 1 for every stream this library reads). */
OIC_API oic_status oic_format_version(const oic_object* object, uint32_t* major, uint32_t* minor);
OIC_API oic_profile oic_object_profile(const oic_object* object);
OIC_API uint32_t oic_resolution(const oic_object* object); /* octreeResolution R */
OIC_API uint32_t oic_depth(const oic_object* object);      /* L = ceil(log2 R) */
/* Voxel i's centre in model coordinates is origin + (index + 0.5) * scale. */
OIC_API void oic_cube_mapping(const oic_object* object, double origin[3], double* scale);
OIC_API uint32_t oic_image_count(const oic_object* object); /* reference images, one per camera */
/* 1 when the stream carries a TBVO voxel image index (and the octree has voxels), else 0. */
OIC_API int oic_has_voxel_image_index(const oic_object* object);

/* The octree. */
OIC_API uint64_t oic_voxel_count(const oic_object* object);
OIC_API uint64_t oic_node_count(const oic_object* object);
/* The breadth-first node bytes (the node's `octree` field); valid until the object is destroyed. */
OIC_API const uint8_t* oic_node_bytes(const oic_object* object);
/* The occupied cells at each level 0..L (level 0 the root, level L the voxels) into counts, which holds
 * capacity values (>= depth + 1). */
OIC_API oic_status oic_level_counts(const oic_object* object, uint64_t* counts, size_t capacity);
/* Writes x, y, z of every voxel (Morton order) into xyz, which holds capacity values (>= 3 * voxel count). */
OIC_API oic_status oic_voxels(const oic_object* object, uint32_t* xyz, size_t capacity);
/* The level-of-detail cut at level 0..L: x, y, z of each occupied cell of that level (Morton order), in that
 * level's grid of side ceil(R / 2^(L - level)), whose cells are 2^(L - level) voxels wide (same origin);
 * capacity >= 3 * level count. Level L is oic_voxels. A level above L is OIC_ERROR_INVALID_ARGUMENT. */
OIC_API oic_status oic_voxels_at_level(const oic_object* object, uint32_t level, uint32_t* xyz,
                                       size_t capacity);

/* Cameras and reference images, index 0 .. oic_image_count - 1. */
OIC_API uint32_t oic_camera_count(const oic_object* object); /* the same as oic_image_count */
OIC_API oic_status oic_camera_at(const oic_object* object, uint32_t index, oic_camera* camera);
/* Image index's size (its camera's), whether the stream keeps an alpha plane, and how its colour was coded;
 * each output may be NULL. */
OIC_API oic_status oic_image_info(const oic_object* object, uint32_t index, uint32_t* width, uint32_t* height,
                                  int* has_alpha, oic_image_codec* codec);
/* Image index's pixels: width * height * 4 bytes of 8-bit RGBA, rows top to bottom (alpha 255 when the image
 * has none); valid until the object is destroyed. NULL for a NULL object or an index out of range. */
OIC_API const uint8_t* oic_image_rgba(const oic_object* object, uint32_t index);
/* The TBVO's voxelImageIndex: for each voxel, in oic_voxels order, the image that colours it (oic_voxel_count
 * bytes); valid until the object is destroyed. NULL when the stream has none. */
OIC_API const uint8_t* oic_voxel_image_index(const oic_object* object);

/* Voxel colours from the reference images: what `oicdec -o x.ply` writes. Each voxel, or each cell of a
 * level-of-detail cut, takes the pixel under its centre in the image chosen for it:
 * - with a TBVO, its voxelImageIndex; at a cut, each cell's own index (the TBVO's label of that node: of
 *   its children's indices, the one whose children cover the most voxels, the smaller on a tie);
 * - without one, the camera that sees the voxel best (the flattest view of the surface there; the rule is
 *   decoder/voxel_views.h), a voxel no camera sees taking the choice of its neighbour in Morton order.
 * A voxel whose centre falls outside its image, or for which no image was chosen, is grey (128, 128, 128,
 * 255). Without a TBVO the choice searches every (voxel, camera) pair anew on each call, about 25 ns a pair;
 * more than 2^30 pairs (about 30 s) are refused with OIC_ERROR_LIMIT_EXCEEDED: a coarser level fits.
 * Capacities count elements and are checked like oic_voxels's; on any error nothing is written.
 * OIC_ERROR_INVALID_ARGUMENT for a NULL object, a stream without reference images, a level above L, a buffer
 * too small (or NULL with voxels to write). */
/* RGBA of every voxel (4 bytes each, oic_voxels order; alpha 255 when the image has no alpha plane) into
 * rgba, which holds capacity bytes (>= 4 * voxel count). */
OIC_API oic_status oic_voxel_colours(const oic_object* object, uint8_t* rgba, size_t capacity);
/* The same for the cells of level 0..L (oic_voxels_at_level order; capacity >= 4 * level count). Level L is
 * oic_voxel_colours. */
OIC_API oic_status oic_voxel_colours_at_level(const oic_object* object, uint32_t level, uint8_t* rgba,
                                              size_t capacity);
/* The image each voxel's colour comes from (oic_voxels order; capacity >= voxel count): 0 .. image count - 1,
 * or -1 for every voxel when no camera sees any of them. With a TBVO, oic_voxel_image_index widened. */
OIC_API oic_status oic_voxel_chosen_images(const oic_object* object, int32_t* images, size_t capacity);
/* The same for the cells of level 0..L (oic_voxels_at_level order; capacity >= level count). */
OIC_API oic_status oic_voxel_chosen_images_at_level(const oic_object* object, uint32_t level, int32_t* images,
                                                    size_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* OIC_OIC_H_ */

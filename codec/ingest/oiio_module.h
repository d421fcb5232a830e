// The C interface between oic::ingest and oic_oiio.so, the OpenImageIO image reader that ingest loads at run
// time, only when a file is in a format it does not read itself (codec/ingest/image_reader.h; the module is
// codec/ingest/oiio_module/oic_oiio.cc). Plain C types and one versioned entry point: a change of meaning
// gets a new name (oic_oiio_read_v2), and the loader refuses a module without the name it knows.
#pragma once

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define OIC_OIIO_MODULE_FILE "oic_oiio.so"
#define OIC_OIIO_READ_SYMBOL "oic_oiio_read_v1"

// Sample types, the values of oic::SampleType.
enum { OIC_OIIO_U8 = 0, OIC_OIIO_U16 = 1, OIC_OIIO_U32 = 2, OIC_OIIO_F32 = 3 };

// What oic_oiio_read_v1 returns.
enum { OIC_OIIO_OK = 0, OIC_OIIO_READ_ERROR = 1, OIC_OIIO_UNSUPPORTED = 2 };

typedef struct oic_oiio_header_v1 {
  uint32_t width, height, channel_count;
  uint32_t sample_type;              // OIC_OIIO_*: 8/16/32-bit unsigned as stored, every float type as 32-bit
  int32_t alpha_channel;             // its index, -1 for none; colour is never premultiplied by it
  const char* const* channel_names;  // channel_count names, valid during the call
} oic_oiio_header_v1;

// Called once with the header; returns where the pixels go (width * height * channel_count samples of
// sample_type, interleaved, rows top to bottom), or NULL to stop after the header (header only, or a limit).
typedef void* (*oic_oiio_pixels_fn)(void* context, const oic_oiio_header_v1* header);

// Reads the first subimage of the file `path`, or, with path NULL, of the `size` bytes at `bytes`, whose
// format the file extension `format_hint` names ("tga"). Returns OIC_OIIO_OK once the pixels are written or
// `pixels` returned NULL; otherwise a one-line message (NUL-terminated, at most error_size bytes) in `error`.
// Never throws.
typedef int (*oic_oiio_read_v1_fn)(const char* path, const void* bytes, size_t size, const char* format_hint,
                                   oic_oiio_pixels_fn pixels, void* context, char* error, size_t error_size);

#ifdef __cplusplus
}  // extern "C"
#endif

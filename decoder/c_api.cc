// The C API of include/oic/oic.h over the C++ decoder: Status -> oic_status, no exception crosses it.
#include <algorithm>
#include <cstring>
#include <new>

#include "decoder/octree_image_decoder.h"
#include "oic/oic.h"

struct oic_object {
  oic::OctreeImage image;
};

namespace {

oic_status ToCStatus(oic::StatusCode code) {
  switch (code) {
    case oic::StatusCode::kOk: return OIC_OK;
    case oic::StatusCode::kInvalidArgument: return OIC_ERROR_INVALID_ARGUMENT;
    case oic::StatusCode::kTruncated: return OIC_ERROR_TRUNCATED;
    case oic::StatusCode::kCorrupt: return OIC_ERROR_CORRUPT;
    case oic::StatusCode::kLimitExceeded: return OIC_ERROR_LIMIT_EXCEEDED;
    case oic::StatusCode::kUnsupported: return OIC_ERROR_UNSUPPORTED;
    case oic::StatusCode::kIoError: return OIC_ERROR_IO;
  }
  return OIC_ERROR_CORRUPT;
}

void WriteError(const std::string& message, char* error, size_t error_size) {
  if (!error || error_size == 0) return;
  const size_t n = std::min(message.size(), error_size - 1);
  std::memcpy(error, message.data(), n);
  error[n] = '\0';
}

}  // namespace

extern "C" {

const char* oic_version_string(void) { return OIC_VERSION; }

const char* oic_status_string(oic_status status) {
  switch (status) {
    case OIC_OK: return "ok";
    case OIC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case OIC_ERROR_TRUNCATED: return "truncated";
    case OIC_ERROR_CORRUPT: return "corrupt";
    case OIC_ERROR_LIMIT_EXCEEDED: return "limit exceeded";
    case OIC_ERROR_UNSUPPORTED: return "unsupported";
    case OIC_ERROR_IO: return "i/o error";
    case OIC_ERROR_OUT_OF_MEMORY: return "out of memory";
  }
  return "unknown";
}

void oic_default_limits(oic_limits* limits) {
  if (!limits) return;
  const oic::DecodeLimits d;
  *limits = oic_limits{d.max_nodes, d.max_voxels, d.max_images, d.max_image_pixels, d.max_memory_bytes};
}

oic_status oic_decode(const uint8_t* data, size_t size, const oic_limits* limits, oic_object** out, char* error,
                      size_t error_size) {
  if (out) *out = nullptr;
  if (!out || (!data && size > 0)) {
    WriteError("oic_decode: data and out must not be NULL", error, error_size);
    return OIC_ERROR_INVALID_ARGUMENT;
  }
  oic::DecodeLimits decode_limits;
  if (limits) {
    decode_limits = oic::DecodeLimits{limits->max_nodes, limits->max_voxels, limits->max_images,
                                      limits->max_image_pixels, limits->max_memory_bytes};
  }
  try {
    auto image = oic::DecodeOctreeImage(std::span<const uint8_t>(data, size), decode_limits);
    if (!image.ok()) {
      WriteError(image.status().ToString(), error, error_size);
      return ToCStatus(image.status().code());
    }
    *out = new oic_object{std::move(image).value()};
    return OIC_OK;
  } catch (const std::bad_alloc&) {
    WriteError("out of memory", error, error_size);
    return OIC_ERROR_OUT_OF_MEMORY;
  } catch (...) {  // nothing may unwind into C
    WriteError("internal error", error, error_size);
    return OIC_ERROR_CORRUPT;
  }
}

void oic_object_destroy(oic_object* object) { delete object; }

uint32_t oic_resolution(const oic_object* object) { return object ? object->image.bvo.resolution() : 0; }
uint32_t oic_depth(const oic_object* object) {
  return object ? static_cast<uint32_t>(object->image.bvo.depth()) : 0;
}
uint64_t oic_voxel_count(const oic_object* object) { return object ? object->image.bvo.voxel_count() : 0; }
uint64_t oic_node_count(const oic_object* object) { return object ? object->image.bvo.node_count() : 0; }
const uint8_t* oic_node_bytes(const oic_object* object) {
  return object ? object->image.bvo.nodes().data() : nullptr;
}

void oic_cube_mapping(const oic_object* object, double origin[3], double* scale) {
  if (!object) return;
  const oic::CubeMapping& m = object->image.bvo.mapping();
  if (origin) std::copy(m.origin.begin(), m.origin.end(), origin);
  if (scale) *scale = m.scale;
}

oic_status oic_voxels(const oic_object* object, uint32_t* xyz, size_t capacity) {
  if (!object || !xyz) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::Bvo& bvo = object->image.bvo;
  if (capacity / 3 < bvo.voxel_count()) return OIC_ERROR_INVALID_ARGUMENT;
  try {
    const std::vector<oic::Voxel> voxels = bvo.ToVoxels();
    for (size_t i = 0; i < voxels.size(); ++i) {
      xyz[3 * i] = voxels[i].x;
      xyz[3 * i + 1] = voxels[i].y;
      xyz[3 * i + 2] = voxels[i].z;
    }
  } catch (...) {  // only allocation can throw here
    return OIC_ERROR_OUT_OF_MEMORY;
  }
  return OIC_OK;
}

}  // extern "C"

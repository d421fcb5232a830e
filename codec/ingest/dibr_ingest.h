// DIBR input: a rig of cameras, each with a colour image and a depth image, back-projected into points and
// then voxels (DESIGN.md section 4, step 1). The file format, with the depth and colour mappings, is
// docs/dibr-rig.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/encoders/voxel_set.h"
#include "codec/ingest/point_cloud.h"
#include "decoder/camera.h"
#include "decoder/image.h"
#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

struct DibrRig {
  std::vector<Camera> cameras;
  std::vector<RgbaImage> colours;  // per camera, camera.width x camera.height
  std::vector<std::vector<float>>
      depths;  // per camera, depth along the viewing axis per pixel; +inf = no surface
};

// Whether a depth value is a surface for the camera: finite, positive and inside [near, far]. A pixel is a
// surface point when its depth is one and its alpha is not 0.
bool IsSurfaceDepth(const Camera& camera, float depth);

// The rig is consistent: as many colour images and depth images as cameras, every camera passes CheckCamera
// with the limits, and every image has its camera's size. InvalidArgument (or LimitExceeded) naming the
// camera.
Status CheckDibrRig(const DibrRig& rig, const DecodeLimits& limits = {});

// Reads rig.json: the camera members of codec/ingest/camera_json.h plus "colour" (alias "color") and "depth",
// image paths relative to the rig file's folder. width and height may be left out and are then the colour
// image's; when given they must match both images. Depths that are no surface (IsSurfaceDepth) load as +inf.
// Errors name the file: IoError (missing, unreadable), InvalidArgument (malformed JSON, sizes that do not
// match, a depth sample type that is neither 8/16-bit unsigned nor float), LimitExceeded (more cameras than
// limits.max_images, an image over limits.max_image_pixels, or the rig over limits.max_memory_bytes at
// 8 bytes a pixel; each checked before any pixel is read).
StatusOr<DibrRig> LoadDibrRig(const std::string& rig_path, const DecodeLimits& limits = {});

// Every surface pixel of every camera, unprojected at its pixel centre (i + 0.5, j + 0.5) with its depth, and
// coloured by the pixel. Cameras whose images do not match them (CheckDibrRig) contribute nothing.
PointCloud BackProjectDibr(const DibrRig& rig);

// Back-projection, then quantization into a voxel set of side `resolution` with fit placement
// (FitCubeMapping of the points' bounds). A rig without surface pixels gives an empty set.
StatusOr<VoxelSet> VoxelizeDibr(const DibrRig& rig, uint32_t resolution);

// Writes a rig into a folder (created if needed): rig.json, colour_<k>.png (RGB, or RGBA when some alpha is
// below 255) and depth_<k>.png (16-bit grey, docs/dibr-rig.md) per camera k, k zero-padded to 3 digits.
Status WriteDibrRig(const std::string& folder, const DibrRig& rig);

}  // namespace oic

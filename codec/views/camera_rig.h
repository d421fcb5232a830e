// Camera rigs for the encoder's reference views (DESIGN.md §4.2): the cameras around the BVO's cube, given in
// model units as [origin, origin + side]^3. `--cameras` takes the rig as text (ParseRigSpec).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "decoder/camera.h"
#include "decoder/status.h"

namespace oic {

struct RigSpec {
  // kAuto: layers for a voxel set (a point cloud), box6 for a mesh. kLayers: the layered rig of voxel views
  // (codec/views/layer_rig.h); for a mesh, box6.
  enum class Kind { kAuto, kLayers, kBox6, kSphere, kFile } kind = Kind::kAuto;
  int count = 6;     // cameras: 6 for box6, N for sphere:N, 0 for a file or the layers (known once chosen)
  std::string path;  // kFile only
};

// "auto", "layers", "box6", "sphere:N" (decimal digits only, 1 <= N <= 1024), or a path ending in ".json"
// (any case) -> kFile.
// Anything else: InvalidArgument naming the text and the accepted forms.
StatusOr<RigSpec> ParseRigSpec(const std::string& text);

// Box6Rig (six orthographic cameras on the cube's faces) is in decoder/camera.h: the renderer uses it too.

// `count` perspective cameras on a sphere around the cube's centre, in golden-spiral (Fibonacci) order:
// camera i at height y = 1 - (2 i + 1) / count (unit sphere, +Y first), azimuth i * pi * (3 - sqrt 5) from +X
// towards +Z. Each looks at the centre from distance 3 R (R = side * sqrt(3) / 2, the cube's bounding sphere)
// with a square field of view that fits that sphere with 1% to spare, and near, far = 3 R -+ 1.01 R.
// Up: +Y, or +Z for a view within about 8 degrees of vertical (|y| > 0.99). count is clamped to [1, 1024].
std::vector<Camera> SphereRig(int count, const std::array<double, 3>& cube_origin, double cube_side,
                              uint32_t image_size);

}  // namespace oic

// One frame of a preprocessed OctreeImage (renderer/render_model.h) from a viewing camera: the seed paper's
// splatting renderer with its view-dependent extensions (DESIGN.md §5).
//
// Traversal: hierarchical from the root, children in the view's order (front to back for opaque modes, back
// to front for `transparent`), frustum culling against the frame (or the band of rows a thread draws), and a
// level-of-detail stop where a node's side projects under `lod_pixels`: the node is drawn whole with the
// attributes preprocessing blended for it. Opaque modes skip what is hidden, exactly: an inner node or a
// splat whose every reachable pixel already shows a nearer surface (by more than the tolerance) is not drawn.
// Splats: a square footprint covering the node's projected bounding box (at least the pixel under its
// centre), widened to a node side from the centre when zoomed in past 2 pixels per node so that neighbours
// overlap, weighted by a tent falling from the centre. Pixels keep the nearest surface: a splat more than
// `depth_tolerance` node sides in front of a pixel's surface replaces it, one within the tolerance blends
// into it (weighted), one behind is dropped. Colour is Σ w c / Σ w: bilinear-like when zoomed in, a box
// average of the nodes under a pixel when zoomed out. Modes (combinable):
// - diffuse (no flag): the node's view-independent colour;
// - view_dependent: the Implicit Light Field, c = Σ K_i f_i / Σ K_i over the node's oriented samples with
//   K_i = weight_i * δ_dir(angle between the sample's direction and the direction to the eye);
// - transparent: the nodes' alphas composited back to front with "over", one layer per surface (splats within
//   the depth tolerance of each other blend first, so a surface a few voxels thick counts once);
// - lit: Phong with the preprocessed normals, the nodes' colours as albedo, lights and material given here.
//   Opaque frames shade once per pixel after splatting; transparent ones shade every splat.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "decoder/camera.h"
#include "decoder/image.h"
#include "decoder/status.h"
#include "renderer/kernel.h"
#include "renderer/render_model.h"

namespace oic {

struct Light {
  bool point = false;              // false: directional
  Vec3 vector = {0.4, 0.8, 0.45};  // directional: towards the light (normalised here); point: its position
  std::array<double, 3> colour = {1, 1, 1};
};

struct Material {
  double ambient = 0.25, diffuse = 0.75, specular = 0.3, shininess = 32;
};

struct RenderMode {
  bool view_dependent = false, transparent = false, lit = false;
  friend bool operator==(const RenderMode&, const RenderMode&) = default;
};

struct RenderOptions {
  Camera camera;  // the viewing camera (decoder/camera.h conventions); its width x height is the frame size
  RenderMode mode;
  // δ_dir over the angle in radians; a = 0 picks DefaultDirectionKernel(number of reference cameras).
  Kernel direction_kernel = {0.0, 0.0, 0.0};
  std::vector<Light> lights = {Light{}};
  Material material;
  std::array<double, 4> background = {0, 0, 0, 0};  // RGBA in [0, 1], straight alpha
  double lod_pixels = 1.0;       // draw a node whole when its side projects under this many pixels
  double depth_tolerance = 1.5;  // in node sides: splats this close in depth are one surface
  unsigned threads = 1;          // 0: all cores; bands of rows, the image does not depend on it
};

struct Frame {
  uint32_t width = 0, height = 0;
  std::vector<float> rgba;   // 4 per pixel, straight alpha in [0, 1], rows top to bottom
  std::vector<float> depth;  // per pixel: the nearest surface's depth along the viewing axis, +inf where none
};

struct RenderStats {
  uint64_t nodes_visited = 0;  // nodes the traversal entered (all bands)
  uint64_t splats = 0;         // nodes drawn
  uint64_t occluded = 0;       // nodes and splats skipped, hidden behind what was drawn (opaque modes)
  uint64_t covered_pixels = 0;
};

// The direction kernel for n reference cameras: sharper as n grows (the cameras' typical angular spacing
// sqrt(4 pi / n) sets its width), so that in the limit of many cameras it returns the nearest camera's
// colour.
Kernel DefaultDirectionKernel(size_t camera_count);

// Draws frames, keeping its per-pixel buffers (and the frame's) from one frame to the next: an animation or a
// benchmark allocates once. Not for concurrent use; one per thread.
class FrameRenderer {
 public:
  FrameRenderer();
  ~FrameRenderer();
  FrameRenderer(FrameRenderer&&) noexcept;
  FrameRenderer& operator=(FrameRenderer&&) noexcept;

  // InvalidArgument for an invalid camera (CheckCamera), kernel, material or light; `frame` is then
  // untouched.
  Status Render(const RenderModel& model, const RenderOptions& options, Frame& frame,
                RenderStats* stats = nullptr);

 private:
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

// One frame with fresh buffers.
StatusOr<Frame> RenderFrame(const RenderModel& model, const RenderOptions& options,
                            RenderStats* stats = nullptr);

// 8-bit RGBA (rounded, clamped) of a frame.
RgbaImage FrameToRgba8(const Frame& frame);

}  // namespace oic

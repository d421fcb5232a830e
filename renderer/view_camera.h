// Viewing cameras for frames (renderer/frame_renderer.h): an orbit around the object's bounding sphere, a
// camera placed by hand with planes and lens fitted to the object, and a reference camera resized to a frame
// size. All follow decoder/camera.h's conventions (VRML DepthImage fields: perspective fieldOfView = the full
// horizontal and vertical angles, orthographic fieldOfView = the view area's width and height in world
// units).
#pragma once

#include <array>
#include <cstdint>

#include "decoder/camera.h"
#include "decoder/status.h"
#include "decoder/vec3.h"
#include "renderer/render_model.h"

namespace oic {

struct ObjectBounds {
  Vec3 centre = {0, 0, 0};
  double radius = 1;
  Vec3 extent = {2, 2, 2};  // the sides of the box of the cells, world units
};

// A bounding sphere of the occupied cells at a coarse level of the octree (at most 2^7 cells across the cube,
// so cells are at most 1/128 of the cube's side): centred on their box, its radius the distance to the
// farthest corner of an occupied cell (no more than the box's half diagonal, and less for most shapes), in
// world coordinates. Stray parts are left out, so a few outliers do not shrink and shift the framing: cells
// are grouped into parts that touch (26-neighbours at the next coarser level), and the parts that each hold
// under 1 % of the voxels are dropped when together they hold no more than 1 %. An empty model gives the unit
// sphere at the origin.
ObjectBounds BoundsOf(const RenderModel& model);
// The same bounds from the octree alone, before preprocessing (so a tool can place its camera and refuse a
// bad view before the expensive step).
ObjectBounds BoundsOf(const Bvo& bvo);

// The sphere's image fills this fraction of the smaller image side when the lens is fitted to it.
inline constexpr double kFitFill = 1 / 1.05;

// An axis of the world, signed: which way is up for an orbit view.
struct UpAxis {
  int axis = 1;  // 0 x, 1 y, 2 z
  bool negative = false;
  friend bool operator==(const UpAxis&, const UpAxis&) = default;
};

// The axis along which the bounds are longest, when it is at least 1.25 times as long as each other (a
// standing figure, a tower), else -1: the up axis the object's extent suggests, without its sign.
int LongestAxis(const ObjectBounds& bounds);

// Azimuth and elevation are taken about the up axis: for +Y (the default) azimuth turns about +Y from +Z
// towards +X and elevation rises above the XZ plane; another up axis is the same frame turned so that +Y goes
// to it: +Z up turns +Z to -Y (azimuth 0 looks from -Y, the front of a Z-up scan), -Y up turns +Z to -Z, -Z
// up turns +Z to +Y, and +X / -X up keep +Z (azimuth 90 looks from -Y / +Y).
struct OrbitView {
  double azimuth_deg = 30;    // about the up axis, from its front towards its right
  double elevation_deg = 20;  // above the plane across the up axis
  UpAxis up;
  double distance = 2.6;  // from the centre, in bounding radii; > 1
  // Perspective: the full angle across the smaller image side, or 0 to fit the sphere (kFitFill of that
  // side). The other side's angle follows from the aspect, so pixels are square.
  double fov_deg = 0;
  bool orthographic = false;  // view area: the sphere's diameter / kFitFill across the smaller side
  uint32_t width = 512, height = 512;
};

// InvalidArgument naming the field: angles and distance finite, distance > 1, fov_deg 0 or in (0, 180), size
// at least 1x1.
Status CheckOrbitView(const OrbitView& view);

// The camera at centre + distance * radius * (cos el sin az right + sin el up + cos el cos az front), with
// the up axis's frame (right, up, front) as OrbitView says ((+X, +Y, +Z) for +Y up), looking at the centre
// with the orbit's tangent towards +elevation as up (the up axis at elevation 0; never parallel to the view,
// so elevation ±90 is well defined), near and far bracketing the sphere. Expects CheckOrbitView to pass.
Camera OrbitCamera(const ObjectBounds& bounds, const OrbitView& view);

// A camera at `position` with a VRML `orientation` (axis, angle in radians): perspective with fov_deg across
// the smaller image side, or orthographic with the view area fitted to the sphere as OrbitCamera does; near
// and far bracket the sphere along the viewing axis (near at least 1e-3 radii for perspective, 0 for
// orthographic). InvalidArgument for a non-finite field, a zero axis with a non-zero angle, fov_deg outside
// (0, 180), a zero size, or a sphere wholly behind the camera.
StatusOr<Camera> PosedCamera(const Vec3& position, const std::array<double, 4>& orientation,
                             const ObjectBounds& bounds, double fov_deg, bool orthographic, uint32_t width,
                             uint32_t height);

// The camera with a new image size. When the aspect ratio changes, the vertical field of view stays and the
// horizontal one follows, so pixels keep their shape; same aspect, same fields.
Camera WithImageSize(Camera camera, uint32_t width, uint32_t height);

}  // namespace oic

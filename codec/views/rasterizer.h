// The encoder's reference-view rasterizer: a mesh or a point cloud seen by one Camera (decoder/camera.h,
// whose conventions are normative here) -> colour, alpha and depth per pixel.
//
// Meshes: every triangle is drawn from both sides (meshes may be open) into a z-buffer sampled at the pixel
// centres. Vertices are snapped to 1/256 pixel and covered centres found with exact integer edge functions
// and a top-left fill rule, so an edge shared by two triangles draws each centre on it exactly once (no
// cracks, no double draws: the image does not depend on triangle order except where depths tie exactly).
// Triangles are clipped against the near plane (and against a guard band one image wide around the image,
// which keeps the fixed-point coordinates bounded); depth outside [near, far] is dropped per pixel.
// Barycentrics are interpolated perspective-correctly and the colour comes from SurfaceColour
// (codec/ingest/mesh.h), evaluated once per pixel for the nearest surface. Triangles with an invalid index, a
// non-finite coordinate or no area on screen are skipped; so is triangle t when Mesh::triangle_textures is
// non-empty but has no entry t. One thread: an encoder with many views does better running views in parallel.
//
// An invalid camera (CheckCamera fails with the default limits) renders nothing: the view comes back 0 x 0.
#pragma once

#include <array>
#include <vector>

#include "codec/ingest/mesh.h"
#include "codec/ingest/point_cloud.h"
#include "decoder/camera.h"
#include "decoder/image.h"

namespace oic {

struct RenderedView {
  RgbaImage colour;          // camera.width x camera.height; background (0,0,0,0)
  std::vector<float> depth;  // per pixel, depth along the viewing axis; +infinity where nothing was drawn
};

struct Shading {
  bool specular = false;  // false: colour = the surface colour (SurfaceColour), unlit
  // With specular: c = albedo * (ambient + diffuse * max(0, n.l)) + specular * max(0, r.v)^shininess (white
  // light), n the triangle's geometric normal turned towards the viewer, l the unit direction towards a fixed
  // light, r = 2 (n.l) n - l its reflection, v the unit direction towards the camera. The specular term is 0
  // where n.l <= 0 (light behind the surface). Alpha stays the surface colour's alpha.
  std::array<double, 3> light_direction = {0.4, 0.8,
                                           0.45};  // towards the light, world space, normalized internally
  double ambient = 0.25, diffuse = 0.75, specular_strength = 0.6, shininess = 32;
};

RenderedView RenderMesh(const Mesh& mesh, const Camera& camera, const Shading& shading = {});

// Each point a square splat point_size world units on a side, z-buffered (the nearest point wins, the first
// one drawn on an exact tie). The side in pixels is n = max(1, round(point_size / PixelSize(depth))), and the
// splat covers the n x n pixels whose centres lie in (x - n/2, x + n/2] x (y - n/2, y + n/2] around the
// projected point (x, y): for n = 1 the pixel containing it. Points with depth outside [near, far] are
// dropped. Colour: cloud.colours when parallel to the positions, else white.
RenderedView RenderPointCloud(const PointCloud& cloud, const Camera& camera, double point_size);

}  // namespace oic

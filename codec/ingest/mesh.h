// A triangle mesh with its colour: what mesh import and the procedural models produce, and what the voxelizer
// and the reference-view rasterizer consume.
//
// Colour model (one rule, applied by SurfaceColour below, so every consumer agrees):
//   colour(point) = base_colour * vertex colour (interpolated; white when vertex_colours is empty)
//                               * texture sample at the interpolated uv (white when the triangle has no
//                               texture)
// with every factor in [0, 1] per channel, alpha included. Import bakes per-material colours into the vertex
// colours when the submeshes of a file disagree, so base_colour is a single mesh-wide factor.
//
// Textures: a mesh may carry several base-colour textures; triangle_textures says which one each triangle
// uses. UV convention: the OpenGL / OBJ one, v = 0 at the bottom row of the image, v = 1 at the top. Assimp
// delivers OBJ and PLY coordinates like that and flips glTF's (v = 0 at the top) into it on import, so both
// come out right.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/voxel_set.h"

namespace oic {

struct Texture {
  int width = 0, height = 0;
  std::vector<Rgba8> pixels;  // width * height, row 0 = top of the image

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }

  // Bilinear between texel centres, wrapping (repeat) in both directions; v = 0 is the bottom of the image.
  // An empty texture samples white.
  Rgba8 Sample(float u, float v) const {
    if (empty()) return {255, 255, 255, 255};
    if (!std::isfinite(u) || !std::isfinite(v)) u = v = 0.0f;  // a broken uv must not index out of the image
    const double x = (static_cast<double>(u) - std::floor(static_cast<double>(u))) * width - 0.5;
    const double y = (1.0 - (static_cast<double>(v) - std::floor(static_cast<double>(v)))) * height - 0.5;
    const double x0f = std::floor(x), y0f = std::floor(y);
    const double fx = x - x0f, fy = y - y0f;
    auto wrap = [](long long i, int n) { return static_cast<size_t>(((i % n) + n) % n); };
    const size_t x0 = wrap(static_cast<long long>(x0f), width),
                 x1 = wrap(static_cast<long long>(x0f) + 1, width);
    const size_t y0 = wrap(static_cast<long long>(y0f), height),
                 y1 = wrap(static_cast<long long>(y0f) + 1, height);
    const size_t w = static_cast<size_t>(width);
    const Rgba8& p00 = pixels[y0 * w + x0];
    const Rgba8& p10 = pixels[y0 * w + x1];
    const Rgba8& p01 = pixels[y1 * w + x0];
    const Rgba8& p11 = pixels[y1 * w + x1];
    Rgba8 out;
    for (int c = 0; c < 4; ++c) {
      const double top = p00[c] + (p10[c] - p00[c]) * fx;
      const double bottom = p01[c] + (p11[c] - p01[c]) * fx;
      out[c] = static_cast<uint8_t>(std::clamp(top + (bottom - top) * fy + 0.5, 0.0, 255.0));
    }
    return out;
  }
};

struct Mesh {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<uint32_t, 3>>
      triangles;                          // counter-clockwise seen from outside, indices into positions
  std::vector<Rgba8> vertex_colours;      // empty or parallel to positions
  std::vector<std::array<float, 2>> uvs;  // empty or parallel to positions
  std::vector<Texture> textures;          // base-colour textures
  // Empty, or parallel to triangles: the index into textures of each triangle's texture, -1 for none.
  // When empty and textures is not, every triangle uses textures[0].
  std::vector<int32_t> triangle_textures;
  Rgba8 base_colour{255, 255, 255, 255};
};

// The texture triangle t uses, or nullptr (no texture, or no uvs to sample it with).
inline const Texture* TriangleTexture(const Mesh& mesh, size_t t) {
  if (mesh.textures.empty() || mesh.uvs.size() != mesh.positions.size()) return nullptr;
  const int32_t index = mesh.triangle_textures.empty() ? 0 : mesh.triangle_textures[t];
  if (index < 0 || static_cast<size_t>(index) >= mesh.textures.size()) return nullptr;
  const Texture& texture = mesh.textures[static_cast<size_t>(index)];
  return texture.empty() ? nullptr : &texture;
}

// True when every point of the mesh has the colour base_colour (no vertex colours, no texture in use).
inline bool HasUniformColour(const Mesh& mesh) {
  if (mesh.vertex_colours.size() == mesh.positions.size() && !mesh.positions.empty()) return false;
  if (mesh.textures.empty() || mesh.uvs.size() != mesh.positions.size()) return true;
  if (mesh.triangle_textures.empty()) return mesh.textures[0].empty();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (TriangleTexture(mesh, t) != nullptr) return false;
  }
  return true;
}

// The colour of triangle t at barycentric coordinates (w0, w1, w2) (weights of its three vertices, sum 1).
// The triangle's indices must be valid.
inline Rgba8 SurfaceColour(const Mesh& mesh, size_t t, const std::array<float, 3>& w) {
  const std::array<uint32_t, 3>& tri = mesh.triangles[t];
  std::array<float, 4> c = {1.0f, 1.0f, 1.0f, 1.0f};
  if (mesh.vertex_colours.size() == mesh.positions.size() && !mesh.positions.empty()) {
    for (int k = 0; k < 4; ++k) {
      c[k] = (w[0] * mesh.vertex_colours[tri[0]][k] + w[1] * mesh.vertex_colours[tri[1]][k] +
              w[2] * mesh.vertex_colours[tri[2]][k]) *
             (1.0f / 255.0f);
    }
  }
  if (const Texture* texture = TriangleTexture(mesh, t)) {
    const float u = w[0] * mesh.uvs[tri[0]][0] + w[1] * mesh.uvs[tri[1]][0] + w[2] * mesh.uvs[tri[2]][0];
    const float v = w[0] * mesh.uvs[tri[0]][1] + w[1] * mesh.uvs[tri[1]][1] + w[2] * mesh.uvs[tri[2]][1];
    const Rgba8 s = texture->Sample(u, v);
    for (int k = 0; k < 4; ++k) c[k] *= s[k] * (1.0f / 255.0f);
  }
  Rgba8 out;
  for (int k = 0; k < 4; ++k) {
    out[k] = static_cast<uint8_t>(std::clamp(c[k] * mesh.base_colour[k] + 0.5f, 0.0f, 255.0f));
  }
  return out;
}

// Axis-aligned bounds {min, max} of all positions; {0, 0} for an empty mesh.
inline std::array<std::array<double, 3>, 2> Bounds(const Mesh& mesh) {
  if (mesh.positions.empty()) return {};
  std::array<std::array<double, 3>, 2> b;
  for (int k = 0; k < 3; ++k) b[0][k] = b[1][k] = mesh.positions[0][k];
  for (const std::array<float, 3>& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      b[0][k] = std::min(b[0][k], static_cast<double>(p[k]));
      b[1][k] = std::max(b[1][k], static_cast<double>(p[k]));
    }
  }
  return b;
}

}  // namespace oic

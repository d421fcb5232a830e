#include "codec/ingest/procedural.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace oic {
namespace {

// Gives every vertex the colour of its position inside the mesh's bounds (see procedural.h).
void ColourByPosition(Mesh& mesh) {
  const std::array<std::array<double, 3>, 2> b = Bounds(mesh);
  mesh.vertex_colours.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    Rgba8& c = mesh.vertex_colours[i];
    for (int k = 0; k < 3; ++k) {
      const double extent = b[1][k] - b[0][k];
      const double f = extent > 0.0 ? (mesh.positions[i][k] - b[0][k]) / extent : 0.5;
      c[k] = static_cast<uint8_t>(std::clamp(f * 255.0 + 0.5, 0.0, 255.0));
    }
    c[3] = 255;
  }
}

uint32_t U32(int v) { return static_cast<uint32_t>(v); }

}  // namespace

Mesh MakeSphereMesh(int segments, float radius) {
  segments = std::max(segments, 3);
  const int stacks = std::max(2, segments / 2);
  Mesh mesh;
  const double pi = std::numbers::pi;
  mesh.positions.push_back({0.0f, 0.0f, radius});  // north pole
  for (int s = 1; s < stacks; ++s) {
    const double theta = pi * s / stacks;
    for (int i = 0; i < segments; ++i) {
      const double phi = 2.0 * pi * i / segments;
      mesh.positions.push_back({static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
                                static_cast<float>(radius * std::sin(theta) * std::sin(phi)),
                                static_cast<float>(radius * std::cos(theta))});
    }
  }
  mesh.positions.push_back({0.0f, 0.0f, -radius});  // south pole
  const uint32_t south = static_cast<uint32_t>(mesh.positions.size() - 1);
  auto ring = [&](int s, int i) { return U32(1 + (s - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) mesh.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
  for (int s = 1; s + 1 < stacks; ++s) {
    for (int i = 0; i < segments; ++i) {
      mesh.triangles.push_back({ring(s, i), ring(s + 1, i), ring(s + 1, i + 1)});
      mesh.triangles.push_back({ring(s, i), ring(s + 1, i + 1), ring(s, i + 1)});
    }
  }
  for (int i = 0; i < segments; ++i)
    mesh.triangles.push_back({south, ring(stacks - 1, i + 1), ring(stacks - 1, i)});
  ColourByPosition(mesh);
  return mesh;
}

Mesh MakeTorusMesh(int major_segments, int minor_segments, float major_radius, float minor_radius) {
  major_segments = std::max(major_segments, 3);
  minor_segments = std::max(minor_segments, 3);
  Mesh mesh;
  const double pi = std::numbers::pi;
  for (int i = 0; i < major_segments; ++i) {
    const double phi = 2.0 * pi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double theta = 2.0 * pi * j / minor_segments;
      const double r = major_radius + minor_radius * std::cos(theta);
      mesh.positions.push_back({static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                                static_cast<float>(minor_radius * std::sin(theta))});
    }
  }
  auto index = [&](int i, int j) {
    return U32((i % major_segments) * minor_segments + (j % minor_segments));
  };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      mesh.triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      mesh.triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  ColourByPosition(mesh);
  return mesh;
}

Mesh MakeBoxMesh(std::array<float, 3> size) {
  Mesh mesh;
  // Vertex i has coordinate k at +size/2 when bit k of i is set.
  for (uint32_t i = 0; i < 8; ++i) {
    std::array<float, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = ((i >> k) & 1) ? 0.5f * size[k] : -0.5f * size[k];
    mesh.positions.push_back(p);
  }
  // Two counter-clockwise (seen from outside) triangles per face.
  mesh.triangles = {{0, 2, 3}, {0, 3, 1},   // z = min
                    {4, 5, 7}, {4, 7, 6},   // z = max
                    {0, 1, 5}, {0, 5, 4},   // y = min
                    {2, 6, 7}, {2, 7, 3},   // y = max
                    {0, 4, 6}, {0, 6, 2},   // x = min
                    {1, 3, 7}, {1, 7, 5}};  // x = max
  ColourByPosition(mesh);
  return mesh;
}

Mesh MakeTriangleMesh(const std::array<float, 3>& a, const std::array<float, 3>& b,
                      const std::array<float, 3>& c) {
  Mesh mesh;
  mesh.positions = {a, b, c};
  mesh.triangles = {{0, 1, 2}};
  mesh.vertex_colours = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}};
  return mesh;
}

std::string ProceduralModelNames() { return "sphere, torus, box"; }

StatusOr<Mesh> MakeProceduralModel(const std::string& name) {
  if (name == "sphere") return MakeSphereMesh(96, 1.0f);
  if (name == "torus") return MakeTorusMesh(96, 48, 1.0f, 0.35f);
  if (name == "box") return MakeBoxMesh({2.0f, 1.5f, 1.0f});
  return InvalidArgument("unknown example model '", name, "' (known: ", ProceduralModelNames(), ")");
}

}  // namespace oic

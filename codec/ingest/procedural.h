// Deterministic procedural meshes with vertex colours, for tests and the tools' `--example NAME`.
// Colours follow position: red grows with x, green with y, blue with z, linearly from 0 at the mesh's minimum
// to 255 at its maximum on each axis (alpha 255), so the average colour of any region is the colour at its
// centroid and colour tests can check averages.
#pragma once

#include <array>
#include <string>

#include "codec/ingest/mesh.h"
#include "decoder/status.h"

namespace oic {

// A UV sphere centred at the origin: `segments` slices around the z axis and max(2, segments / 2) stacks from
// pole to pole (one vertex per pole). segments is raised to at least 3. 2 * segments * (stacks - 1)
// triangles.
Mesh MakeSphereMesh(int segments, float radius);

// A torus around the z axis centred at the origin; both segment counts are raised to at least 3.
// major_segments * minor_segments * 2 triangles.
Mesh MakeTorusMesh(int major_segments, int minor_segments, float major_radius, float minor_radius);

// An axis-aligned box centred at the origin with the given edge lengths: 8 vertices, 12 triangles.
Mesh MakeBoxMesh(std::array<float, 3> size);

// One triangle (a, b, c), its vertices pure red, green and blue.
Mesh MakeTriangleMesh(const std::array<float, 3>& a, const std::array<float, 3>& b,
                      const std::array<float, 3>& c);

// "sphere, torus, box": the names MakeProceduralModel knows, for help texts.
std::string ProceduralModelNames();
// The named model with default parameters; InvalidArgument for an unknown name.
StatusOr<Mesh> MakeProceduralModel(const std::string& name);

}  // namespace oic

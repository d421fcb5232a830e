// Exact overlap of a triangle and an axis-aligned box by the separating axis theorem (Akenine-Möller's
// formulation: the 3 box face normals, the triangle normal, and the 9 cross products of a triangle edge with
// a box axis). Both shapes are closed: a triangle that only touches the box (a vertex on a face, an edge
// along an edge, the triangle lying in a face plane) overlaps it. So a triangle lying exactly on the plane
// between two voxels touches both of them, and one through a grid corner touches all eight voxels around it;
// the voxelizer relies on this to leave no gaps and accepts the thicker surface it gives on grid planes.
// Degenerate triangles (a segment or a point) are handled: the zero axes they produce never separate, and the
// remaining axes are exactly those of the segment / point versus box test.
#pragma once

#include <array>

namespace oic {

using Vec3d = std::array<double, 3>;

// Precomputes the 13 axes and the triangle's extent on each, then tests boxes of one fixed size quickly.
class TriangleBoxTester {
 public:
  TriangleBoxTester(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& box_half_size);

  // Whether the closed box centre ± half_size shares a point with the closed triangle.
  bool Overlaps(const Vec3d& box_centre) const {
    for (int i = 0; i < kAxes; ++i) {
      const Vec3d& l = axes_[i];
      const double centre = l[0] * box_centre[0] + l[1] * box_centre[1] + l[2] * box_centre[2];
      // Separated when the box interval [centre - r, centre + r] misses [min, max]; lo_/hi_ include r.
      if (centre < lo_[i] || centre > hi_[i]) return false;
    }
    return true;
  }

 private:
  // Triangle normal and the 9 edge axes first: the voxelizer only asks about boxes inside the triangle's
  // bounding box, where the three face-normal axes cannot separate, so they come last.
  static constexpr int kAxes = 13;
  std::array<Vec3d, kAxes> axes_;
  std::array<double, kAxes> lo_, hi_;  // triangle extent on the axis widened by the box radius on it
};

// Whether the closed box [box_min, box_max] and the closed triangle (a, b, c) share at least one point.
bool TriangleBoxOverlap(const Vec3d& box_min, const Vec3d& box_max, const Vec3d& a, const Vec3d& b,
                        const Vec3d& c);

}  // namespace oic

#include "codec/ingest/triangle_box.h"

#include <algorithm>
#include <cmath>

namespace oic {
namespace {

Vec3d Sub(const Vec3d& p, const Vec3d& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
Vec3d Cross(const Vec3d& p, const Vec3d& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
double Dot(const Vec3d& p, const Vec3d& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }

}  // namespace

TriangleBoxTester::TriangleBoxTester(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& h) {
  const std::array<Vec3d, 3> edges = {Sub(b, a), Sub(c, b), Sub(a, c)};
  int n = 0;
  axes_[n++] = Cross(edges[0], edges[1]);  // the triangle normal (zero for a degenerate triangle)
  for (const Vec3d& e : edges) {
    for (int k = 0; k < 3; ++k) {
      Vec3d unit = {0.0, 0.0, 0.0};
      unit[k] = 1.0;
      axes_[n++] = Cross(e, unit);
    }
  }
  for (int k = 0; k < 3; ++k) {
    Vec3d unit = {0.0, 0.0, 0.0};
    unit[k] = 1.0;
    axes_[n++] = unit;
  }
  for (int i = 0; i < kAxes; ++i) {
    const Vec3d& l = axes_[i];
    const double pa = Dot(l, a), pb = Dot(l, b), pc = Dot(l, c);
    const double r = h[0] * std::abs(l[0]) + h[1] * std::abs(l[1]) + h[2] * std::abs(l[2]);
    lo_[i] = std::min({pa, pb, pc}) - r;
    hi_[i] = std::max({pa, pb, pc}) + r;
  }
}

bool TriangleBoxOverlap(const Vec3d& box_min, const Vec3d& box_max, const Vec3d& a, const Vec3d& b,
                        const Vec3d& c) {
  Vec3d centre, half;
  for (int k = 0; k < 3; ++k) {
    centre[k] = 0.5 * (box_min[k] + box_max[k]);
    half[k] = 0.5 * (box_max[k] - box_min[k]);
  }
  return TriangleBoxTester(a, b, c, half).Overlaps(centre);
}

}  // namespace oic

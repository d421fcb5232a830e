#include "renderer/frame_setup.h"

#include <algorithm>

#include "decoder/bvo.h"

namespace oic::render_internal {

FrameSetup::FrameSetup(const RenderModel& m_, const RenderOptions& o)
    : model(m_), options(o), camera(o.camera), orthographic(o.camera.orthographic) {
  fx = camera.scale_x();
  fy = camera.scale_y();
  half_width = camera.half_width();
  half_height = camera.half_height();
  near_plane = o.camera.near_plane;
  far_plane = o.camera.far_plane;
  const CubeMapping& map = model.mapping;
  voxel_side = map.scale;
  const Vec3 pos = camera.position();
  for (int k = 0; k < 3; ++k) {
    const Vec3& axis = camera.axis(k);
    const double sign = k == 2 ? -1.0 : 1.0;  // depth = -z
    double offset = 0;
    for (int a = 0; a < 3; ++a) {
      m[k][a] = sign * axis[a] * map.scale;
      offset += sign * axis[a] * (map.origin[a] - pos[a]);
    }
    t[k] = offset;
    half_extent[k] = 0.5 * map.scale * (std::abs(axis[0]) + std::abs(axis[1]) + std::abs(axis[2]));
  }
  half_diagonal = 0.5 * std::sqrt(3.0) * map.scale;
  for (int a = 0; a < 3; ++a) eye_voxel[a] = (pos[a] - map.origin[a]) / map.scale;
  to_eye = camera.axis(2);
  const Vec3 forward = camera.forward();
  far_mask_orthographic = FarChildMask(forward[0], forward[1], forward[2]);
  direction_kernel =
      o.direction_kernel.a == 0 ? DefaultDirectionKernel(model.cameras.size()) : o.direction_kernel;
  if (o.mode.view_dependent) {
    direction_table.resize(kDirectionTableSize + 1);
    for (int i = 0; i <= kDirectionTableSize; ++i) {
      const double cosine = std::clamp(2.0 * i / kDirectionTableSize - 1.0, -1.0, 1.0);
      direction_table[i] = static_cast<float>(direction_kernel.Relative(std::acos(cosine)));
    }
  }
  for (const Light& light : o.lights)
    light_vectors.push_back(light.point ? light.vector : Normalized(light.vector));
  if (o.mode.lit && o.material.shininess <= 256) {
    specular_table.resize(kSpecularTableSize + 1);
    for (int i = 0; i <= kSpecularTableSize; ++i) {
      specular_table[i] = std::pow(static_cast<double>(i) / kSpecularTableSize, o.material.shininess);
    }
  }
  for (int c = 0; c < 8; ++c) {
    // A voxel's centre lies half a voxel from its parent's on each axis.
    const Vec3 v{(c & 1) ? 0.5 : -0.5, (c & 2) ? 0.5 : -0.5, (c & 4) ? 0.5 : -0.5};
    for (int k = 0; k < 3; ++k)
      leaf_offsets[k][c] = static_cast<float>(m[k][0] * v[0] + m[k][1] * v[1] + m[k][2] * v[2]);
  }
  half_width_f = static_cast<float>(half_width);
  half_height_f = static_cast<float>(half_height);
  fx_f = static_cast<float>(fx);
  fy_f = static_cast<float>(fy);
  near_plane_f = static_cast<float>(near_plane);
  far_plane_f = static_cast<float>(far_plane);
  leaf_half_x = static_cast<float>(half_extent[0] * fx);
  leaf_half_y = static_cast<float>(half_extent[1] * fy);
  leaf_side = static_cast<float>(voxel_side * std::max(fx, fy));
  leaf_eps = static_cast<float>(o.depth_tolerance * voxel_side);
  leaf_shape_orthographic = FootprintShape(leaf_half_x, leaf_half_y, leaf_side);
  leaf_side_px = voxel_side * std::max(fx, fy);
  lod_widening = o.lod_pixels > 2 ? 0.5 * o.lod_pixels : 0.0;
  for (int k = 0; k < 3; ++k) half_extent_f[k] = static_cast<float>(half_extent[k]);
  leaf_parent_radius_f = static_cast<float>(2 * half_diagonal);
  leaf_parent_ex_f = static_cast<float>(half_extent[0] * 2 * fx);
  leaf_parent_ey_f = static_cast<float>(half_extent[1] * 2 * fy);
  lod_pixels_f = static_cast<float>(std::min(o.lod_pixels, 1e30));
  lod_widening_f = static_cast<float>(std::min(lod_widening, 1e30));
}

}  // namespace oic::render_internal

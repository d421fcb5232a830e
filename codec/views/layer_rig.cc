#include "codec/views/layer_rig.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace oic {
namespace {

constexpr int kFaces = 6;

// Face f's viewing axis and whether its camera stands on the + side (looking towards -axis).
int FaceAxis(int face) { return face / 2; }
bool FaceOnPlusSide(int face) { return face % 2 == 0; }

uint32_t Coordinate(const Voxel& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

// Per face, each voxel's layer j (voxel sides in from the face) and the layer of the voxel in front of it in
// its column plus one (0 for the first): a camera with near plane at layer n shows voxel i exactly when
// front[i] <= n <= layer[i].
struct FaceColumns {
  std::vector<uint16_t> layer, front;
};

FaceColumns ColumnsOf(std::span<const Voxel> voxels, uint32_t resolution, int face) {
  const int axis = FaceAxis(face), u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
  const bool plus = FaceOnPlusSide(face);
  FaceColumns out;
  out.layer.resize(voxels.size());
  out.front.resize(voxels.size());
  std::vector<uint64_t> keys(voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i) {
    const uint32_t t = Coordinate(voxels[i], axis);
    const uint32_t j = plus ? resolution - 1 - t : t;
    out.layer[i] = static_cast<uint16_t>(j);
    const uint64_t column = uint64_t{Coordinate(voxels[i], u_axis)} << 16 | Coordinate(voxels[i], v_axis);
    keys[i] = column << 16 | j;
  }
  std::vector<uint32_t> order(voxels.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  for (size_t k = 0; k < order.size(); ++k) {
    const uint32_t i = order[k];
    const bool same_column = k > 0 && (keys[order[k - 1]] >> 16) == (keys[i] >> 16);
    out.front[i] = same_column ? static_cast<uint16_t>(out.layer[order[k - 1]] + 1) : uint16_t{0};
  }
  return out;
}

}  // namespace

Camera LayerCamera(const CubeMapping& mapping, uint32_t resolution, int face, uint32_t layer) {
  const double side = resolution * mapping.scale;
  std::vector<Camera> box = Box6Rig(mapping.origin, side, resolution);
  Camera c = box[static_cast<size_t>(face)];
  // Box6Rig's camera stands `margin` outside its face; layer n's near plane is n voxel sides further in, on
  // a boundary between layers, half a voxel from every centre.
  const double margin = side / 1024;
  c.near_plane = static_cast<float>(layer == 0 ? 0.0 : margin + layer * mapping.scale);
  return c;
}

std::vector<Camera> LayerRig(std::span<const Voxel> voxels, const CubeMapping& mapping, uint32_t resolution,
                             const LayerRigOptions& options, uint64_t* unseen) {
  if (unseen != nullptr) *unseen = voxels.size();
  if (voxels.empty() || resolution == 0 || resolution > 65536) return {};
  std::array<FaceColumns, kFaces> columns;
  for (int f = 0; f < kFaces; ++f) columns[static_cast<size_t>(f)] = ColumnsOf(voxels, resolution, f);
  // gain[f][n]: how many unseen voxels the camera (f, n) would show, kept as a difference array over n.
  const size_t layers = options.layers ? resolution : 1;
  std::array<std::vector<int64_t>, kFaces> diff;
  for (auto& d : diff) d.assign(layers + 1, 0);
  auto count = [&](size_t i, int64_t sign) {
    for (int f = 0; f < kFaces; ++f) {
      const FaceColumns& c = columns[static_cast<size_t>(f)];
      const size_t lo = c.front[i];
      if (lo >= layers) continue;
      const size_t hi = std::min<size_t>(c.layer[i], layers - 1);
      diff[static_cast<size_t>(f)][lo] += sign;
      diff[static_cast<size_t>(f)][hi + 1] -= sign;
    }
  };
  for (size_t i = 0; i < voxels.size(); ++i) count(i, +1);
  std::vector<uint8_t> seen(voxels.size(), 0);
  uint64_t left = voxels.size();
  const uint64_t min_gain = std::max<uint64_t>(
      1, static_cast<uint64_t>(std::ceil(options.min_gain * static_cast<double>(voxels.size()))));
  std::vector<Camera> cameras;
  std::vector<std::pair<int, size_t>> chosen;
  while (left > 0 && static_cast<int>(cameras.size()) < options.max_cameras) {
    int64_t best = 0;
    int best_face = -1;
    size_t best_layer = 0;
    for (int f = 0; f < kFaces; ++f) {
      int64_t gain = 0;
      for (size_t n = 0; n < layers; ++n) {
        gain += diff[static_cast<size_t>(f)][n];
        const bool better = gain > best || (gain == best && best_face >= 0 && n < best_layer);
        if (better && std::find(chosen.begin(), chosen.end(), std::pair{f, n}) == chosen.end()) {
          best = gain;
          best_face = f;
          best_layer = n;
        }
      }
    }
    if (best_face < 0 || static_cast<uint64_t>(best) < min_gain) break;
    chosen.push_back({best_face, best_layer});
    cameras.push_back(LayerCamera(mapping, resolution, best_face, static_cast<uint32_t>(best_layer)));
    const FaceColumns& c = columns[static_cast<size_t>(best_face)];
    for (size_t i = 0; i < voxels.size(); ++i) {
      if (seen[i] || c.front[i] > best_layer || c.layer[i] < best_layer) continue;
      seen[i] = 1;
      --left;
      count(i, -1);
    }
  }
  if (unseen != nullptr) *unseen = left;
  return cameras;
}

}  // namespace oic

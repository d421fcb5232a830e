#include "codec/views/voxel_view_painter.h"

#include <algorithm>

#include "codec/encoders/octree_image_encoder.h"
#include "decoder/parallel_for.h"
#include "decoder/voxel_views.h"

namespace oic {
namespace {

// The smallest rectangle of pixels holding every owned pixel, or an empty one.
struct PixelBox {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

PixelBox OwnedBox(std::span<const uint8_t> owned, uint32_t width, uint32_t height) {
  PixelBox box{width, height, 0, 0};
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      if (!owned[size_t{y} * width + x]) continue;
      box.x0 = std::min(box.x0, x);
      box.y0 = std::min(box.y0, y);
      box.x1 = std::max(box.x1, x + 1);
      box.y1 = std::max(box.y1, y + 1);
    }
  }
  return box;
}

// An orthographic camera cut down to `box` of its pixels: the view area shrinks by whole pixels and the eye
// moves sideways to its centre, so every remaining pixel keeps its place in the world.
Camera Cropped(const Camera& camera, const PixelBox& box) {
  const CameraModel model(camera);
  const double pixel_x = static_cast<double>(camera.field_of_view[0]) / camera.width;
  const double pixel_y = static_cast<double>(camera.field_of_view[1]) / camera.height;
  const double shift_x = (0.5 * (box.x0 + box.x1) - 0.5 * camera.width) * pixel_x;
  const double shift_y = (0.5 * (box.y0 + box.y1) - 0.5 * camera.height) * pixel_y;  // image y runs down
  Camera c = camera;
  for (int k = 0; k < 3; ++k) {
    c.position[k] =
        static_cast<float>(camera.position[k] + shift_x * model.right()[k] - shift_y * model.up()[k]);
  }
  c.width = box.x1 - box.x0;
  c.height = box.y1 - box.y0;
  c.field_of_view = {static_cast<float>(c.width * pixel_x), static_cast<float>(c.height * pixel_y)};
  return c;
}

// Every unused pixel a copy of the used one before it in its row (a row's leading ones of the first used one
// after them; mid-grey in a row without any): PNG's Sub filter then codes them as zeros. Measured on
// sarah9_vox9's voxel views, 7 % smaller than the push-pull fill and 22 % smaller than a constant.
void RepeatUsedPixels(RgbaImage& image, std::span<const uint8_t> used) {
  for (uint32_t y = 0; y < image.height; ++y) {
    uint8_t* row = &image.rgba[size_t{y} * image.width * 4];
    const uint8_t* seen = used.data() + size_t{y} * image.width;
    const uint8_t* first = std::find(seen, seen + image.width, uint8_t{1});
    std::array<uint8_t, 4> last = {128, 128, 128, 255};
    if (first != seen + image.width) std::copy_n(row + 4 * (first - seen), 4, last.begin());
    for (uint32_t x = 0; x < image.width; ++x) {
      if (seen[x]) {
        std::copy_n(row + 4 * x, 4, last.begin());
      } else {
        std::copy_n(last.begin(), 4, row + 4 * x);
      }
    }
  }
}

// Camera c's image: each pixel won by a voxel c owns in that voxel's colour, the rest filled for `codec`:
// JPEG gets the smooth push-pull fill (no edges to spend coefficients on), PNG repeats (runs of zeros after
// Sub).
ReferenceImage Paint(const Camera& camera, size_t c, std::span<const Voxel> voxels,
                     std::span<const Rgba8> colours, const CubeMapping& mapping,
                     std::span<const int32_t> owner, bool has_alpha, ImageCodec codec) {
  const CameraModel model(camera);
  std::vector<float> depth;
  std::vector<int32_t> winners;
  SplatVoxelCentres(model, voxels, mapping, depth, &winners);
  ReferenceImage image;
  image.has_alpha = has_alpha;
  image.pixels.width = camera.width;
  image.pixels.height = camera.height;
  image.pixels.rgba.assign(winners.size() * 4, 255);
  std::vector<uint8_t> used(winners.size(), 0);
  for (size_t p = 0; p < winners.size(); ++p) {
    const int32_t w = winners[p];
    if (w < 0 || owner[static_cast<size_t>(w)] != static_cast<int32_t>(c)) continue;
    used[p] = 1;
    const Rgba8 colour = colours.empty() ? Rgba8{255, 255, 255, 255} : colours[static_cast<size_t>(w)];
    std::copy(colour.begin(), colour.end(), image.pixels.rgba.begin() + static_cast<ptrdiff_t>(4 * p));
  }
  if (codec != ImageCodec::kPng) {
    FillUnusedPixels(image.pixels, used, has_alpha);
  } else {
    RepeatUsedPixels(image.pixels, used);
  }
  return image;
}

}  // namespace

StatusOr<VoxelViewImages> PaintVoxelViews(std::span<const Voxel> voxels, std::span<const Rgba8> colours,
                                          const CubeMapping& mapping, std::vector<Camera> cameras,
                                          ImageCodec codec, bool frame) {
  if (!colours.empty() && colours.size() != voxels.size()) {
    return InvalidArgument(colours.size(), " colours for ", voxels.size(), " voxels");
  }
  OIC_ASSIGN_OR_RETURN(VoxelViews owners, FindVoxelOwners(voxels, mapping, cameras));
  // Keep the cameras that own something, cropped to what they own.
  std::vector<uint64_t> owned_voxels(cameras.size(), 0);
  for (const int32_t c : owners.best_camera) {
    if (c >= 0) ++owned_voxels[static_cast<size_t>(c)];
  }
  std::vector<Camera> kept;
  for (size_t c = 0; c < cameras.size(); ++c) {
    if (owned_voxels[c] == 0) continue;
    if (frame && cameras[c].orthographic) {
      const std::vector<uint8_t> owned =
          OwnedPixels(CameraModel(cameras[c]), c, voxels, mapping, owners.best_camera);
      const PixelBox box = OwnedBox(owned, cameras[c].width, cameras[c].height);
      if (box.empty()) continue;
      kept.push_back(Cropped(cameras[c], box));
    } else {
      kept.push_back(cameras[c]);
    }
  }
  VoxelViewImages out;
  out.cameras = std::move(kept);
  if (out.cameras.size() != cameras.size() || frame) {
    OIC_ASSIGN_OR_RETURN(owners, FindVoxelOwners(voxels, mapping, out.cameras));
  }
  out.unseen = owners.unseen;
  out.owner = std::move(owners.best_camera);
  const bool has_alpha =
      std::any_of(colours.begin(), colours.end(), [](const Rgba8& c) { return c[3] != 255; });
  out.images.resize(out.cameras.size());
  OIC_RETURN_IF_ERROR(ParallelFor(out.cameras.size(), 2, [&](size_t c, size_t) {
    out.images[c] = Paint(out.cameras[c], c, voxels, colours, mapping, out.owner, has_alpha, codec);
  }));
  return out;
}

std::vector<uint8_t> OwnerImageIndex(const VoxelViewImages& views) {
  std::vector<int32_t> owner = views.owner;
  FillUnseenFromNeighbours(owner);
  std::vector<uint8_t> index(owner.size());
  for (size_t i = 0; i < owner.size(); ++i) index[i] = static_cast<uint8_t>(std::max(owner[i], 0));
  return index;
}

}  // namespace oic

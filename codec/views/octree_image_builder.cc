#include "codec/views/octree_image_builder.h"

#include <algorithm>
#include <cmath>

#include "codec/views/layer_rig.h"
#include "codec/views/voxel_view_painter.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/parallel_for.h"
#include "decoder/tbvo_labels.h"
#include "decoder/tbvo_model.h"
#include "decoder/voxel_views.h"

namespace oic {
namespace {

// Renders every camera's view, two cameras at a time.
StatusOr<std::vector<ReferenceImage>> RenderViews(const Scene& scene, const std::vector<Camera>& cameras,
                                                  double point_size, const Shading& shading) {
  std::vector<ReferenceImage> images(cameras.size());
  OIC_RETURN_IF_ERROR(ParallelFor(cameras.size(), 2, [&](size_t i, size_t) {
    RenderedView view = scene.mesh.triangles.empty() ? RenderPointCloud(scene.cloud, cameras[i], point_size)
                                                     : RenderMesh(scene.mesh, cameras[i], shading);
    images[i].pixels = std::move(view.colour);
    images[i].has_alpha = true;  // the background around the object is transparent
  }));
  return images;
}

// alpha * opacity, rounded, in every view.
void ScaleAlpha(std::vector<ReferenceImage>& images, double opacity) {
  for (ReferenceImage& image : images) {
    for (size_t i = 3; i < image.pixels.rgba.size(); i += 4) {
      image.pixels.rgba[i] = static_cast<uint8_t>(std::lround(image.pixels.rgba[i] * opacity));
    }
  }
}

StatusOr<Bvo> OctreeOf(VoxelSet& voxels) {
  OIC_ASSIGN_OR_RETURN(Bvo bvo, Bvo::FromMortonCodes(voxels.resolution, std::move(voxels.codes)));
  bvo.set_mapping(voxels.mapping);
  return bvo;
}

}  // namespace

uint32_t DefaultImageSize(uint32_t resolution) { return std::clamp<uint32_t>(resolution, 64, 512); }

StatusOr<std::vector<Camera>> RigCameras(const Bvo& bvo, const ViewOptions& options) {
  const double side = bvo.resolution() * bvo.mapping().scale;
  const uint32_t size = options.image_size != 0 ? options.image_size : DefaultImageSize(bvo.resolution());
  switch (options.rig.kind) {
    case RigSpec::Kind::kAuto:
    case RigSpec::Kind::kLayers:
    case RigSpec::Kind::kBox6:
      return Box6Rig(bvo.mapping().origin, side, size);
    case RigSpec::Kind::kSphere:
      return SphereRig(options.rig.count, bvo.mapping().origin, side, size);
    case RigSpec::Kind::kFile:
      if (options.cameras.empty())
        return InvalidArgument("camera file '", options.rig.path, "' has no cameras");
      return options.cameras;
  }
  return InvalidArgument("unknown camera rig");
}

StatusOr<std::vector<uint8_t>> ChooseTbvoIndices(const OctreeImage& image, uint64_t* unseen) {
  if (image.cameras.empty() || image.cameras.size() > kMaxTbvoImages) {
    return InvalidArgument("a TBVO needs 1 to ", kMaxTbvoImages, " reference images, not ",
                           image.cameras.size());
  }
  if (image.bvo.voxel_count() > kMaxViewPairs / image.cameras.size()) {
    return InvalidArgument("choosing the TBVO for ", image.bvo.voxel_count(), " voxels and ",
                           image.cameras.size(), " cameras is over the limit of ", kMaxViewPairs,
                           " (voxel, camera) pairs");
  }
  const std::vector<Voxel> voxels = image.bvo.ToVoxels();
  const CubeMapping& mapping = image.bvo.mapping();
  // First the flattest view of every voxel; then again, preferring the majority choice of the voxel's
  // ancestor kSmoothingLevels up, which keeps nearly-equal views from alternating (and so costs fewer bits).
  constexpr int kSmoothingLevels = 2;
  OIC_ASSIGN_OR_RETURN(VoxelViews first, FindBestViews(voxels, mapping, image.cameras, image.images));
  if (unseen != nullptr) *unseen = first.unseen;
  FillUnseenFromNeighbours(first.best_camera);
  std::vector<uint8_t> indices(voxels.size());
  for (size_t i = 0; i < indices.size(); ++i)
    indices[i] = static_cast<uint8_t>(std::max(first.best_camera[i], 0));
  if (image.bvo.depth() >= kSmoothingLevels) {
    const TbvoLabels labels = LabelTbvoNodes(image.bvo, indices);
    const std::vector<uint8_t>& ancestor =
        labels.index[static_cast<size_t>(image.bvo.depth() - kSmoothingLevels)];
    // Voxel i's ancestor kSmoothingLevels up: Morton order keeps each subtree's voxels contiguous.
    auto same_ancestor = [](const Voxel& a, const Voxel& b) {
      return (a.x >> kSmoothingLevels) == (b.x >> kSmoothingLevels) &&
             (a.y >> kSmoothingLevels) == (b.y >> kSmoothingLevels) &&
             (a.z >> kSmoothingLevels) == (b.z >> kSmoothingLevels);
    };
    std::vector<int32_t> preferred(indices.size());
    size_t node = 0;
    for (size_t i = 0; i < voxels.size(); ++i) {
      if (i > 0 && !same_ancestor(voxels[i], voxels[i - 1])) ++node;
      preferred[i] = ancestor[node];
    }
    VoxelViewOptions options;
    options.preferred = preferred;
    OIC_ASSIGN_OR_RETURN(const VoxelViews second,
                         FindBestViews(voxels, mapping, image.cameras, image.images, options));
    // A voxel no camera sees takes its neighbourhood's image, the cheapest to code.
    for (size_t i = 0; i < indices.size(); ++i) {
      indices[i] = static_cast<uint8_t>(second.best_camera[i] >= 0 ? second.best_camera[i] : preferred[i]);
    }
  }
  return indices;
}

namespace {

// The cameras of voxel views: the layered rig, or box6, at one pixel per voxel side where the images stay
// within kMaxVoxelViewSide; other rigs (and finer grids) as RigCameras makes them.
constexpr uint32_t kMaxVoxelViewSide = 4096;

StatusOr<std::vector<Camera>> VoxelViewCameras(const Bvo& bvo, std::span<const Voxel> voxels,
                                               const ViewOptions& options) {
  const RigSpec::Kind kind = options.rig.kind;
  const bool face_rig =
      kind == RigSpec::Kind::kAuto || kind == RigSpec::Kind::kLayers || kind == RigSpec::Kind::kBox6;
  const bool per_voxel = options.image_size == 0 || options.image_size == bvo.resolution();
  if (!face_rig || !per_voxel || bvo.resolution() > kMaxVoxelViewSide) return RigCameras(bvo, options);
  LayerRigOptions rig;
  rig.layers = kind != RigSpec::Kind::kBox6;
  if (!rig.layers) rig.min_gain = 0;
  // A JPEG image costs about 400 bytes of headers and tables before its first pixel, and a layer's scattered
  // pixels cost JPEG more than PNG: for lossy images fewer layers pay. bench/colour_rd --quick, colour bits
  // per voxel over TMC13's at equal Y-PSNR (35-41 dB): 1/100 sarah9 5.75-8.60x, voxelized bunny 2.02-3.03x;
  // 1/40 5.92-6.88x and 1.71-2.14x; 1/20 6.45-10.08x and 1.84-2.18x.
  if (rig.layers && options.image_codec == ImageCodec::kJpeg) rig.min_gain = 1.0 / 40;
  // AV1 spends less per image and per scattered pixel than JPEG, so the rig follows the quality: at low
  // quality the coding error dwarfs what unseen voxels lose, at high quality they dominate it. Measured on
  // sarah9_vox9 (colour bits per voxel over TMC13's at equal Y-PSNR, speed 4): 1/20 3.03-3.05x at quality
  // 30-40 where 1/40 gives 3.28x; 1/100 2.90-2.97x at 50-70 where 1/40 gives 3.01-3.16x.
  if (rig.layers && options.image_codec == ImageCodec::kAv1) {
    rig.min_gain = options.quality < 50 ? 1.0 / 20 : 1.0 / 100;
  }
  return LayerRig(voxels, bvo.mapping(), bvo.resolution(), rig);
}

// A voxel set's reference views are voxel views (codec/views/voxel_view_painter.h): every voxel a camera
// owns shows in exactly its colour.
Status BuildVoxelViews(const VoxelSet& voxel_set, const ViewOptions& options, OctreeImage& image) {
  const std::vector<Voxel> voxels = image.bvo.ToVoxels();
  OIC_ASSIGN_OR_RETURN(std::vector<Camera> cameras, VoxelViewCameras(image.bvo, voxels, options));
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Status valid = CheckCamera(cameras[i]);
    if (!valid.ok()) return InvalidArgument("camera ", i, ": ", valid.message());
  }
  const Status fits = CheckDecodedMemory(image.bvo.node_count(), image.bvo.voxel_count(), cameras,
                                         options.tbvo, DecodeLimits{});
  if (!fits.ok()) return InvalidArgument("these reference views are too large: ", fits.message());
  std::vector<Rgba8> colours = voxel_set.colours;
  if (options.opacity != 1) {
    if (colours.empty()) colours.assign(voxels.size(), Rgba8{255, 255, 255, 255});
    for (Rgba8& c : colours) c[3] = static_cast<uint8_t>(std::lround(c[3] * options.opacity));
  }
  OIC_ASSIGN_OR_RETURN(VoxelViewImages views, PaintVoxelViews(voxels, colours, image.bvo.mapping(),
                                                              std::move(cameras), options.image_codec));
  if (options.tbvo && !views.cameras.empty()) {
    if (views.cameras.size() > kMaxTbvoImages) {
      return InvalidArgument("a TBVO names at most ", kMaxTbvoImages, " images; these views have ",
                             views.cameras.size());
    }
    image.voxel_image_index = OwnerImageIndex(views);
  }
  image.cameras = std::move(views.cameras);
  image.images = std::move(views.images);
  image.voxel_views = true;
  return Status::Ok();
}

}  // namespace

StatusOr<OctreeImage> BuildOctreeImage(Scene& scene, const ViewOptions& options) {
  if (!(options.opacity > 0 && options.opacity <= 1)) {
    return InvalidArgument("opacity ", options.opacity, " is not in (0, 1]");
  }
  OctreeImage image;
  OIC_ASSIGN_OR_RETURN(image.bvo, OctreeOf(scene.voxels));
  if (!options.images) return image;
  if (scene.mesh.triangles.empty()) {
    OIC_RETURN_IF_ERROR(BuildVoxelViews(scene.voxels, options, image));
    return image;
  }
  OIC_ASSIGN_OR_RETURN(image.cameras, RigCameras(image.bvo, options));
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    const Status valid = CheckCamera(image.cameras[i]);
    if (!valid.ok()) return InvalidArgument("camera ", i, ": ", valid.message());
  }
  // Before rendering: views a decoder with the default limits would refuse are not worth the time and memory.
  const Status fits = CheckDecodedMemory(image.bvo.node_count(), image.bvo.voxel_count(), image.cameras,
                                         options.tbvo, DecodeLimits{});
  if (!fits.ok()) return InvalidArgument("these reference views are too large: ", fits.message());
  OIC_ASSIGN_OR_RETURN(image.images,
                       RenderViews(scene, image.cameras, image.bvo.mapping().scale, options.shading));
  if (options.opacity != 1) ScaleAlpha(image.images, options.opacity);
  if (options.tbvo) {
    OIC_ASSIGN_OR_RETURN(image.voxel_image_index, ChooseTbvoIndices(image));
  }
  return image;
}

StatusOr<OctreeImage> BuildOctreeImageFromDibr(const DibrRig& rig, uint32_t resolution, bool tbvo) {
  OIC_RETURN_IF_ERROR(CheckDibrRig(rig));
  OIC_ASSIGN_OR_RETURN(VoxelSet voxels, VoxelizeDibr(rig, resolution));
  OctreeImage image;
  OIC_ASSIGN_OR_RETURN(image.bvo, OctreeOf(voxels));
  image.cameras = rig.cameras;
  for (const RgbaImage& colour : rig.colours) {
    ReferenceImage r;
    r.pixels = colour;
    r.has_alpha = colour.HasTransparency();
    image.images.push_back(std::move(r));
  }
  if (tbvo) {
    OIC_ASSIGN_OR_RETURN(image.voxel_image_index, ChooseTbvoIndices(image));
  }
  return image;
}

}  // namespace oic

#include "conformance/conformance_streams.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "codec/encoders/afx_bvo_encoder.h"
#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/byte_writer.h"
#include "codec/encoders/cm_bvo_encoder.h"
#include "codec/encoders/container_writer.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/encoders/test_cmyk_jpeg.h"
#include "codec/ingest/ingest.h"
#include "codec/views/layer_rig.h"
#include "codec/views/voxel_view_painter.h"
#include "conformance/sha256.h"
#include "decoder/container.h"
#include "decoder/morton.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"

namespace oic::conformance {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Rgb = std::array<uint8_t, 3>;

// ---- Scenes: voxel sets by integer (or correctly rounded) arithmetic only ----

StatusOr<Bvo> MakeBvo(uint32_t resolution, const std::vector<Voxel>& voxels, const CubeMapping& mapping) {
  OIC_ASSIGN_OR_RETURN(Bvo bvo, Bvo::FromVoxels(resolution, voxels));
  bvo.set_mapping(mapping);
  return bvo;
}

// Voxels whose centre lies within half a voxel of the sphere of `radius` voxels about voxel `c`'s centre:
// (2r - 1)^2 <= 4 |v - c|^2 < (2r + 1)^2, all in integers.
std::vector<Voxel> SphereShell(uint32_t resolution, const std::array<int64_t, 3>& c, int64_t radius) {
  std::vector<Voxel> voxels;
  auto range = [&](int axis, int64_t& lo, int64_t& hi) {
    lo = std::max<int64_t>(0, c[axis] - radius - 1);
    hi = std::min<int64_t>(resolution - 1, c[axis] + radius + 1);
  };
  int64_t x0, x1, y0, y1, z0, z1;
  range(0, x0, x1), range(1, y0, y1), range(2, z0, z1);
  const int64_t inner = (2 * radius - 1) * (2 * radius - 1), outer = (2 * radius + 1) * (2 * radius + 1);
  for (int64_t z = z0; z <= z1; ++z) {
    for (int64_t y = y0; y <= y1; ++y) {
      for (int64_t x = x0; x <= x1; ++x) {
        const int64_t d = 4 * ((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]));
        if (d >= inner && d < outer) {
          voxels.push_back({static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z)});
        }
      }
    }
  }
  return voxels;
}

// A torus about the cube's z axis: voxels whose centre is within `half_thickness` voxels of the surface at
// `minor` voxels from the circle of radius `major` (IEEE sqrt is correctly rounded: the same set everywhere).
std::vector<Voxel> TorusShell(uint32_t resolution, double major, double minor, double half_thickness) {
  std::vector<Voxel> voxels;
  const double mid = resolution / 2.0;
  for (uint32_t z = 0; z < resolution; ++z) {
    for (uint32_t y = 0; y < resolution; ++y) {
      for (uint32_t x = 0; x < resolution; ++x) {
        const double px = x + 0.5 - mid, py = y + 0.5 - mid, pz = z + 0.5 - mid;
        const double ring = std::sqrt(px * px + py * py) - major;
        if (std::abs(std::sqrt(ring * ring + pz * pz) - minor) <= half_thickness) voxels.push_back({x, y, z});
      }
    }
  }
  return voxels;
}

std::vector<Voxel> Block(const std::array<uint32_t, 3>& lo, const std::array<uint32_t, 3>& hi) {
  std::vector<Voxel> voxels;
  for (uint32_t z = lo[2]; z < hi[2]; ++z) {
    for (uint32_t y = lo[1]; y < hi[1]; ++y) {
      for (uint32_t x = lo[0]; x < hi[0]; ++x) voxels.push_back({x, y, z});
    }
  }
  return voxels;
}

// ---- Cameras ----

// An orthographic camera on a face of the box of half side `half` about `centre`, looking at the centre:
// face 0..5 = +X, -X, +Y, -Y, +Z, -Z (+Z up for the Y faces, +Y for the others). The view area is the face,
// widened on one axis to the image's aspect so that pixels stay square.
Camera OrthoFace(int face, const std::array<double, 3>& centre, double half, uint32_t width,
                 uint32_t height) {
  constexpr float kHalfTurn = static_cast<float>(std::numbers::pi);
  constexpr float kQuarterTurn = static_cast<float>(std::numbers::pi / 2);
  constexpr float kRootHalf = static_cast<float>(std::numbers::sqrt2 / 2);
  static constexpr std::array<std::array<float, 4>, 6> kOrientation = {{
      {0, 1, 0, kQuarterTurn},               // +X, looks down -X
      {0, 1, 0, -kQuarterTurn},              // -X, looks down +X
      {0, kRootHalf, kRootHalf, kHalfTurn},  // +Y, looks down -Y, +Z up
      {1, 0, 0, kQuarterTurn},               // -Y, looks down +Y, +Z up
      {0, 0, 1, 0},                          // +Z, looks down -Z
      {0, 1, 0, kHalfTurn},                  // -Z, looks down +Z
  }};
  static constexpr std::array<std::array<int, 3>, 6> kDirection = {
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.position[k] = static_cast<float>(centre[k] + kDirection[face][k] * 1.25 * half);
  }
  c.orientation = kOrientation[face];
  const double aspect = static_cast<double>(width) / height;
  c.field_of_view = {static_cast<float>(2 * half * std::max(1.0, aspect)),
                     static_cast<float>(2 * half * std::max(1.0, 1 / aspect))};
  c.near_plane = 0;
  c.far_plane = static_cast<float>(2.5 * half);
  c.orthographic = true;
  c.width = width;
  c.height = height;
  return c;
}

// A perspective camera turned by (axis, angle) from the default view down -Z, standing `distance` from
// `centre` and looking at it; the vertical field of view is fov_y, the horizontal one follows the image's
// aspect; the near and far planes bracket a sphere of `radius` about the centre.
Camera LookingAt(const std::array<double, 3>& centre, double distance, const std::array<float, 3>& axis,
                 float angle, double fov_y, uint32_t width, uint32_t height, double radius) {
  Camera c;
  c.orientation = {axis[0], axis[1], axis[2], angle};
  c.orthographic = false;
  const Vec3 forward = CameraModel(c).forward();  // the decoder's own rotation of -Z
  for (int k = 0; k < 3; ++k) c.position[k] = static_cast<float>(centre[k] - distance * forward[k]);
  const double aspect = static_cast<double>(width) / height;
  c.field_of_view = {static_cast<float>(2 * std::atan(std::tan(fov_y / 2) * aspect)),
                     static_cast<float>(fov_y)};
  c.near_plane = static_cast<float>(distance - 1.5 * radius);
  c.far_plane = static_cast<float>(distance + 1.5 * radius);
  c.width = width;
  c.height = height;
  return c;
}

// ---- Views and image indices ----

// Colour follows position (red with x, green with y, blue with z) with a one-voxel checker darkening, so the
// images have edges for JPEG to code.
Rgb VoxelColour(const Voxel& v, uint32_t resolution) {
  auto ramp = [resolution](uint32_t i) {
    return static_cast<uint32_t>(resolution <= 1 ? 160 : 255 * uint64_t{i} / (resolution - 1));
  };
  Rgb rgb = {static_cast<uint8_t>(ramp(v.x)), static_cast<uint8_t>(ramp(v.y)),
             static_cast<uint8_t>(ramp(v.z))};
  if (((v.x ^ v.y ^ v.z) & 1) != 0) {
    for (uint8_t& c : rgb) c = static_cast<uint8_t>(c * 7 / 8);
  }
  return rgb;
}

// Splats every voxel centre as a square of the voxel's projected size (at least one pixel), the nearest depth
// winning and the earlier voxel (Morton order) on a tie. Pixels no voxel covers are `background` with alpha 0
// (transparent) or 255.
RgbaImage RenderView(const Bvo& bvo, const Camera& camera, bool transparent, const Rgb& background) {
  const CameraModel model(camera);
  RgbaImage image(camera.width, camera.height);
  std::vector<double> nearest(image.pixel_count(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < image.pixel_count(); ++i) {
    for (int k = 0; k < 3; ++k) image.rgba[4 * i + k] = background[k];
    image.rgba[4 * i + 3] = transparent ? 0 : 255;
  }
  const double w = camera.width, h = camera.height;
  for (const Voxel& v : bvo.ToVoxels()) {
    const auto p = model.Project(bvo.mapping().VoxelCentre(v));
    if (!p || p->depth < camera.near_plane || p->depth > camera.far_plane) continue;
    const double half = std::max(0.5, 0.5 * bvo.mapping().scale / model.PixelSize(p->depth));
    if (p->x + half < 0 || p->x - half > w || p->y + half < 0 || p->y - half > h) continue;
    // Pixel i is covered when its centre i + 0.5 lies within [x - half, x + half].
    const auto x0 = static_cast<int64_t>(std::max(0.0, std::ceil(p->x - half - 0.5)));
    const auto x1 = static_cast<int64_t>(std::min(w - 1, std::floor(p->x + half - 0.5)));
    const auto y0 = static_cast<int64_t>(std::max(0.0, std::ceil(p->y - half - 0.5)));
    const auto y1 = static_cast<int64_t>(std::min(h - 1, std::floor(p->y + half - 0.5)));
    const Rgb colour = VoxelColour(v, bvo.resolution());
    for (int64_t y = y0; y <= y1; ++y) {
      for (int64_t x = x0; x <= x1; ++x) {
        const size_t i = static_cast<size_t>(y) * camera.width + static_cast<size_t>(x);
        if (!(p->depth < nearest[i])) continue;
        nearest[i] = p->depth;
        for (int k = 0; k < 3; ++k) image.rgba[4 * i + k] = colour[k];
        image.rgba[4 * i + 3] = 255;
      }
    }
  }
  return image;
}

// voxelImageIndex by a fixed rule (not the encoder's heuristic, which may improve): the camera whose
// direction from the voxel is closest to the voxel's direction from `object_centre`, the lower index on a
// tie.
std::vector<uint8_t> ChooseImages(const Bvo& bvo, const std::vector<Camera>& cameras,
                                  const std::array<double, 3>& object_centre) {
  std::vector<CameraModel> models(cameras.begin(), cameras.end());
  std::vector<uint8_t> chosen;
  for (const Voxel& v : bvo.ToVoxels()) {
    const Vec3 c = bvo.mapping().VoxelCentre(v);
    const Vec3 out = Sub(c, object_centre);
    size_t best = 0;
    double best_score = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < models.size(); ++k) {
      const double score = Dot(out, models[k].DirectionToCamera(c));
      if (score > best_score) best = k, best_score = score;
    }
    chosen.push_back(static_cast<uint8_t>(best));
  }
  return chosen;
}

struct ViewSpec {
  std::vector<Camera> cameras;
  bool alpha = true;              // transparent background, kept as an alpha plane
  Rgb background = {24, 32, 48};  // opaque background colour when alpha is false
  bool tbvo = false;
  std::array<double, 3> object_centre = {0, 0, 0};
};

OctreeImage WithViews(const Bvo& bvo, const ViewSpec& spec) {
  OctreeImage image;
  image.bvo = bvo;
  image.cameras = spec.cameras;
  for (const Camera& camera : spec.cameras) {
    ReferenceImage r;
    r.pixels = RenderView(bvo, camera, spec.alpha, spec.alpha ? Rgb{0, 0, 0} : spec.background);
    r.has_alpha = spec.alpha;
    image.images.push_back(std::move(r));
  }
  if (spec.tbvo) image.voxel_image_index = ChooseImages(bvo, spec.cameras, spec.object_centre);
  return image;
}

// ---- Chunks, for assembling streams by hand and breaking them (decoder/chunks.h frames them) ----

std::vector<uint8_t> Assemble(const std::vector<Chunk>& chunks) { return AssembleChunks(chunks); }

// Every chunk of a valid stream, OHDR and OEND included, in file order.
StatusOr<std::vector<Chunk>> Split(std::span<const uint8_t> file) { return SplitChunks(file); }

// The ordinal-th chunk of a type. The definitions only ask for chunks their base streams have; anything else
// is a bug in the definitions, not in a stream.
size_t Locate(const std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0) {
  if (const std::optional<size_t> i = FindChunk(chunks, type, ordinal)) return *i;
  std::fprintf(stderr, "conformance definitions: no chunk '%s' #%d in a base stream\n",
               ChunkTypeName(type).c_str(), ordinal);
  std::abort();
}
std::vector<uint8_t>& Payload(std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0) {
  return chunks[Locate(chunks, type, ordinal)].payload;
}
const std::vector<uint8_t>& Payload(const std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0) {
  return chunks[Locate(chunks, type, ordinal)].payload;
}
// Where the ordinal-th chunk of a type starts in the assembled file (its length field).
size_t ChunkOffset(const std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0) {
  return AssembledChunkOffset(chunks, Locate(chunks, type, ordinal));
}
// Where its payload starts.
size_t PayloadOffset(const std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0) {
  return ChunkOffset(chunks, type, ordinal) + kChunkPrefixSize;
}

void PutLe(std::vector<uint8_t>& bytes, size_t offset, uint64_t value, int size) {
  for (int i = 0; i < size; ++i) {
    bytes[offset + static_cast<size_t>(i)] = static_cast<uint8_t>(value >> (8 * i));
  }
}
void PutBe32(std::vector<uint8_t>& bytes, size_t offset, uint32_t value) {
  for (int i = 0; i < 4; ++i)
    bytes[offset + static_cast<size_t>(i)] = static_cast<uint8_t>(value >> (24 - 8 * i));
}
uint64_t GetLe(const std::vector<uint8_t>& bytes, size_t offset, int size) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t{bytes[offset + static_cast<size_t>(i)]} << (8 * i);
  return v;
}

// A field of a record that starts at byte `base` of `bytes`, little endian, as its field list places it.
void Put(std::vector<uint8_t>& bytes, FieldPlace field, uint64_t value, size_t base = 0) {
  PutLe(bytes, base + field.offset, value, static_cast<int>(field.size));
}
uint64_t Get(const std::vector<uint8_t>& bytes, FieldPlace field, size_t base = 0) {
  return GetLe(bytes, base + field.offset, static_cast<int>(field.size));
}

// Fields inside payloads, placed by their field lists (decoder/container.h).
template <class Select>
consteval FieldPlace HeaderField(Select select) {
  return FieldPlaceOf<Header>(VisitHeaderFields, select);
}
template <class Select>
consteval FieldPlace BvoField(Select select) {
  return FieldPlaceOf<BvoChunkHeader>(VisitBvoChunkFields, select);
}
template <class Select>
consteval FieldPlace CameraField(Select select) {
  return FieldPlaceOf<CameraRecord>(VisitCameraFields, select);
}
template <class Select>
consteval FieldPlace ImageField(Select select) {
  return FieldPlaceOf<ImageChunkHeader>(VisitImageChunkFields, select);
}
constexpr FieldPlace kChunkLength = FieldPlaceOf<ChunkPrefix>(
    VisitChunkPrefixFields, [](auto& p) -> auto& { return p.length; });
constexpr FieldPlace kHeaderVersionMajor = HeaderField([](auto& h) -> auto& { return h.version_major; });
constexpr FieldPlace kHeaderResolution = HeaderField([](auto& h) -> auto& { return h.octree_resolution; });
constexpr FieldPlace kHeaderProfile = HeaderField([](auto& h) -> auto& { return h.profile; });
constexpr FieldPlace kHeaderImageCount = HeaderField([](auto& h) -> auto& { return h.image_count; });
constexpr FieldPlace kBvoNodeCount = BvoField([](auto& h) -> auto& { return h.node_count; });
constexpr FieldPlace kBvoVoxelCount = BvoField([](auto& h) -> auto& { return h.voxel_count; });
constexpr size_t kBvoData = kBvoChunkHeaderSize;
constexpr FieldPlace kCamerasCount = FieldPlaceOf<CamerasChunkHeader>(
    VisitCamerasChunkFields, [](auto& h) -> auto& { return h.count; });
constexpr FieldPlace kCameraWidth = CameraField([](auto& r) -> auto& { return r.camera.width; });
constexpr FieldPlace kCameraHeight = CameraField([](auto& r) -> auto& { return r.camera.height; });
constexpr FieldPlace kCameraOrthographic =
    CameraField([](auto& r) -> auto& { return r.camera.orthographic; });
constexpr FieldPlace kCameraPositionX = CameraField([](auto& r) -> auto& { return r.camera.position[0]; });
constexpr size_t kCameraFloats = kCameraOrthographic.offset / sizeof(float);  // the floats come first
constexpr FieldPlace kCameraFovX = CameraField([](auto& r) -> auto& { return r.camera.field_of_view[0]; });
constexpr FieldPlace kCameraAxisY = CameraField([](auto& r) -> auto& { return r.camera.orientation[1]; });
constexpr FieldPlace kImageCameraIndex = ImageField([](auto& h) -> auto& { return h.camera_index; });
constexpr FieldPlace kImageCodec = ImageField([](auto& h) -> auto& { return h.colour_codec; });
constexpr FieldPlace kImageAlphaMode = ImageField([](auto& h) -> auto& { return h.alpha_mode; });
constexpr FieldPlace kImageReserved = ImageField([](auto& h) -> auto& { return h.reserved; });
constexpr FieldPlace kImageColourBytes = ImageField([](auto& h) -> auto& { return h.colour_bytes; });
constexpr size_t kImageColour = kImageChunkHeaderSize;
constexpr FieldPlace kTbvoVoxelCount = FieldPlaceOf<TbvoChunkHeader>(
    VisitTbvoChunkFields, [](auto& h) -> auto& { return h.voxel_count; });
// Where camera record k starts in the CAMS payload.
size_t CameraRecordAt(int k) { return kCamerasChunkHeaderSize + kCameraRecordSize * static_cast<size_t>(k); }

// An IMAG payload's parts.
struct ImageParts {
  std::vector<uint8_t> head, colour, alpha;
};
ImageParts SplitImage(const std::vector<uint8_t>& payload) {
  const size_t colour_bytes = Get(payload, kImageColourBytes);
  ImageParts p;
  p.head.assign(payload.begin(), payload.begin() + kImageColour);
  p.colour.assign(payload.begin() + kImageColour,
                  payload.begin() + static_cast<std::ptrdiff_t>(kImageColour + colour_bytes));
  p.alpha.assign(payload.begin() + static_cast<std::ptrdiff_t>(kImageColour + colour_bytes), payload.end());
  return p;
}
std::vector<uint8_t> JoinImage(ImageParts p) {
  Put(p.head, kImageColourBytes, p.colour.size());
  std::vector<uint8_t> out = p.head;
  out.insert(out.end(), p.colour.begin(), p.colour.end());
  out.insert(out.end(), p.alpha.begin(), p.alpha.end());
  return out;
}
std::vector<uint8_t> ImagePayload(uint32_t camera_index, ImageCodec codec, AlphaMode alpha,
                                  const std::vector<uint8_t>& colour,
                                  const std::vector<uint8_t>& alpha_plane) {
  ByteWriter out;
  FieldWriter writer{out};
  const ImageChunkHeader h{camera_index, static_cast<uint8_t>(codec), static_cast<uint8_t>(alpha), 0,
                           static_cast<uint32_t>(colour.size())};
  VisitImageChunkFields(writer, h);
  out.Bytes(colour);
  out.Bytes(alpha_plane);
  return out.Take();
}

// The offset of a PNG chunk's data (after its length and type) inside a PNG stream, or 0.
size_t PngChunkData(const std::vector<uint8_t>& png, const char (&type)[5]) {
  for (size_t at = 8; at + 8 <= png.size();) {
    const size_t length =
        (size_t{png[at]} << 24) | (size_t{png[at + 1]} << 16) | (size_t{png[at + 2]} << 8) | png[at + 3];
    if (std::memcmp(&png[at + 4], type, 4) == 0) return at + 8;
    at += 12 + length;
  }
  return 0;
}
// The offset of a JPEG marker (the 0xFF byte), or 0.
size_t JpegMarker(const std::vector<uint8_t>& jpeg, uint8_t marker) {
  for (size_t i = 2; i + 1 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == marker) return i;
  }
  return 0;
}

// The PNG stream with a chunk inserted before its first IDAT; its CRC right, or off by one bit.
std::vector<uint8_t> WithPngChunk(const std::vector<uint8_t>& png, const char (&type)[5],
                                  const std::vector<uint8_t>& data, bool bad_crc) {
  std::vector<uint8_t> chunk(12 + data.size());
  PutBe32(chunk, 0, static_cast<uint32_t>(data.size()));
  std::memcpy(&chunk[4], type, 4);
  std::copy(data.begin(), data.end(), chunk.begin() + 8);
  const uint32_t crc = Crc32(std::span<const uint8_t>(chunk).subspan(4, 4 + data.size()));
  PutBe32(chunk, 8 + data.size(), bad_crc ? crc ^ 1u : crc);
  std::vector<uint8_t> out = png;
  const size_t idat = PngChunkData(png, "IDAT") - 8;
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(idat), chunk.begin(), chunk.end());
  return out;
}

// A four-component (CMYK, Adobe marker) JPEG of a fixed pattern.
StatusOr<std::vector<uint8_t>> CmykJpeg(uint32_t width, uint32_t height) {
  std::vector<uint8_t> jpeg = TestCmykJpeg(7, width, height);
  if (jpeg.empty()) return InvalidArgument("TurboJPEG: cannot make a CMYK JPEG");
  return jpeg;
}

std::vector<uint8_t> Grey(const RgbaImage& image) {
  std::vector<uint8_t> grey(image.pixel_count());
  for (size_t i = 0; i < grey.size(); ++i) {
    const uint8_t* p = &image.rgba[4 * i];
    grey[i] = static_cast<uint8_t>((77u * p[0] + 150u * p[1] + 29u * p[2] + 128u) >> 8);
  }
  return grey;
}
std::vector<uint8_t> AlphaPlane(const RgbaImage& image) {
  std::vector<uint8_t> alpha(image.pixel_count());
  for (size_t i = 0; i < alpha.size(); ++i) alpha[i] = image.rgba[4 * i + 3];
  return alpha;
}

// ---- The valid streams ----

// The first suite (format 1.0): geometry only. Its files are frozen; these definitions must keep giving them.
StatusOr<Bvo> FromIngest(const std::string& model, uint32_t resolution) {
  IngestOptions options;
  options.resolution = resolution;
  OIC_ASSIGN_OR_RETURN(Scene scene, LoadProceduralScene(model, options));
  VoxelSet& set = scene.voxels;
  OIC_ASSIGN_OR_RETURN(Bvo bvo, Bvo::FromMortonCodes(set.resolution, std::move(set.codes)));
  bvo.set_mapping(set.mapping);
  return bvo;
}

// The assembled stream: what a reader must accept although the encoder never writes it. Version 1.1 with four
// more header bytes, unknown chunks before, between and after known ones, TBVO and IMAG before BVO and CAMS,
// and the three grey forms of a reference image.
StatusOr<std::vector<uint8_t>> AssembledStream() {
  const std::vector<Voxel> voxels = {{1, 1, 1}, {2, 1, 1}, {3, 1, 1}, {1, 2, 1}, {1, 3, 1}, {1, 1, 2},
                                     {1, 1, 3}, {6, 6, 6}, {5, 6, 6}, {7, 0, 4}, {0, 7, 5}};
  OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(8, voxels, CubeMapping{{-1.0, -1.0, -1.0}, 0.25}));
  const std::vector<Camera> cameras = {OrthoFace(4, {0, 0, 0}, 1.0, 16, 16),
                                       OrthoFace(0, {0, 0, 0}, 1.0, 16, 16),
                                       OrthoFace(3, {0, 0, 0}, 1.0, 20, 12)};
  std::vector<RgbaImage> views;
  for (const Camera& c : cameras) views.push_back(RenderView(bvo, c, true, {0, 0, 0}));

  Header header;
  header.version_minor = 1;
  header.octree_resolution = bvo.resolution();
  header.origin = bvo.mapping().origin;
  header.scale = bvo.mapping().scale;
  header.profile = static_cast<uint8_t>(Profile::kAfx);
  header.image_count = 3;
  std::vector<uint8_t> ohdr = SerializeHeader(header);
  ohdr.insert(ohdr.end(), {uint8_t{1}, uint8_t{0}, uint8_t{0},
                           uint8_t{0}});  // a field of version 1.1 this reader ignores

  // Image 0: grey PNG, opaque. Image 1: grey + alpha PNG. Image 2: grey JPEG with an alpha-plane PNG.
  const RgbaImage& v0 = views[0];
  std::vector<uint8_t> grey0 = Grey(v0);
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> png0, EncodePng(v0.width, v0.height, 1, grey0));
  const RgbaImage& v1 = views[1];
  std::vector<uint8_t> grey_alpha1;
  const std::vector<uint8_t> grey1 = Grey(v1);
  for (size_t i = 0; i < grey1.size(); ++i) {
    grey_alpha1.insert(grey_alpha1.end(), {grey1[i], v1.rgba[4 * i + 3]});
  }
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> png1, EncodePng(v1.width, v1.height, 2, grey_alpha1));
  RgbaImage v2 = views[2];
  const std::vector<uint8_t> alpha2 = AlphaPlane(v2);
  FillBackgroundColour(v2);
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> jpeg2,
                       EncodeJpeg(v2.width, v2.height, 1, Grey(v2), 90, false));
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> alpha_png2, EncodePng(v2.width, v2.height, 1, alpha2));

  OIC_ASSIGN_OR_RETURN(std::vector<uint8_t> tbvo,
                       EncodeTbvoChunk(bvo, ChooseImages(bvo, cameras, {0, 0, 0}), 3));
  const std::string note = "oic conformance: an unknown chunk, skipped by its length";

  std::vector<Chunk> chunks;
  chunks.push_back({kChunkHeader, ohdr});
  chunks.push_back({ChunkType("xtra"), std::vector<uint8_t>(8, 0xA5)});
  chunks.push_back({kChunkTbvo, std::move(tbvo)});
  chunks.push_back({kChunkImage, ImagePayload(0, ImageCodec::kPng, AlphaMode::kOpaque, png0, {})});
  chunks.push_back({kChunkBvo, EncodeBvoChunk(bvo, Profile::kAfx)});
  chunks.push_back({ChunkType("note"), std::vector<uint8_t>(note.begin(), note.end())});
  chunks.push_back({kChunkCameras, EncodeCamerasChunk(cameras)});
  chunks.push_back({kChunkImage, ImagePayload(1, ImageCodec::kPng, AlphaMode::kInColour, png1, {})});
  chunks.push_back({ChunkType("zzzz"), {}});
  chunks.push_back(
      {kChunkImage, ImagePayload(2, ImageCodec::kJpeg, AlphaMode::kSeparatePng, jpeg2, alpha_png2)});
  chunks.push_back({kChunkEnd, {}});
  return Assemble(chunks);
}

void UnsetJpegEnvironment() {
  for (const char* name : {"TJ_OPTIMIZE", "TJ_ARITHMETIC", "TJ_RESTART", "TJ_PROGRESSIVE"}) ::unsetenv(name);
}

// ---- AV1 colour streams (bitstreams/README.md, "AV1 colour streams") ----

constexpr std::string_view kBase64Alphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// RFC 4648 base64 to bytes: how the frozen streams are written down. Only the definitions' own constants
// come here, so a character outside the alphabet is a bug in them.
std::vector<uint8_t> FromBase64(std::string_view text) {
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int held = 0;
  for (const char c : text) {
    if (c == '=') break;
    const size_t value = kBase64Alphabet.find(c);
    if (value == std::string_view::npos) {
      std::fprintf(stderr, "conformance definitions: '%c' in a frozen AV1 stream is not base64\n", c);
      std::abort();
    }
    bits = (bits << 6 | static_cast<uint32_t>(value)) & 0xFFFFFF;
    held += 6;
    if (held >= 8) {
      held -= 8;
      out.push_back(static_cast<uint8_t>(bits >> held));
    }
  }
  return out;
}

// voxel_views_r16_layers_av1.oic's colour streams, one per image in camera order, as kAv1FrozenEncoder wrote
// them through EncodeAv1 (quality 60, speed 4). make_conformance --print-av1 prints them from this build.
constexpr std::string_view kVoxelViewsAv1Frozen[] = {
    "EgAKCRgM4hkgIaAwgDI4FkAAAEAAw9rt7uH0yhdXIBaAcV7GNwuSRqHMKrvt96yK7bkjxvWIx0oZrt9E8CCEPQ8pAof5wPA=",
    "EgAKCRgM6pkgIaAwgDJHFkAAAEBAycanpLMvQB1y+uLLGY22ta5x3yDcr66kb4uVbV5XgN+zvIM6R8D+oOdG4MBjHcksiXO6"
    "KVh5hGj4NUvbtCEHsxA=",
    "EgAKCRgM81kgIaAwgDJjFkAAAEBAzRe59taUk9r2R+hBnZVauGnQ6RvXVy3f6eDhoAh0PsdG4M8IGhQtNDQbh/swALXj8flO"
    "qF8cRq/2EyIh1PM9+Hph0TrzLFpaDS9iM85p3d83iiDc22bBB/kxwfUg",
    "EgAKCRgM81kgIaAwgDJqFkAAAEBAzTnLkA8gw4X6gTuIEEBu+LFgxpKz4zhMTiO+XIV79euMrEGRYQ/NOf3S7dHJaBtma5c8"
    "4xbDezgt+mIswKtJIbuoT4syKVwq1EB/zoAnMWu02KeGZ8gDBKxRi3DJ4iQ4pWbb0A==",
    "EgAKCRgM81kgIaAwgDJQFkAAAEBA+ZNF7ijbljDkC31gG+r0lXqYUeTwzQEgLqpcF3bIo8mlOgwza2GrABgRDyi2wxlc6neZ"
    "G4Ktw/zakwFOb6ukrOz0OOYftWWIEp8=",
    "EgAKCRgM7xkgIaAwgDJKFkAAAEBA+ZNd0n1B3C/tBtd3oQovTdWcCSJnKtCsA3km1kZglC+40PnLMRzZFMHfJefpBCF0R9qq"
    "qXLCR7hwV/D1gRV9+t9sCyA=",
    "EgAKCRgM81kgIaAwgDJbFkABBAAEBMPW6JdBIm4B1mLFNc7TZsfncUG5WSfUnYtN+qiHcAZep8Xa545cUqCDWQDyCs9+pMSy"
    "ylGmxAvlOPDD8NHAug99lTM+xc6NUq8SG1qa3CzH7QvdUA==",
    "EgAKCRgM81kgIaAwgDJTFkAHHAIEAP43fymJwne/1sHSBOt7apvgvwVfPO730jTXY5NlvK42XhBeu0gBxP1TcyXGdFbwkTme"
    "0LoBvZmQ9JcJ2rwiOFobIMQvpW2cCq6o44w=",
    "EgAKCRgM7xkgIaAwgDJXFkAAAEBAzVboIOhUB2b/oc8OtM+NJKFE0vWSy0DXUAc4PS5kMiM8kEzI5QIVK0boVYrQMuqcaokO"
    "OKiXLYe9bXJjKqwNfkhBPyUCroqjgMfofzkdkXTK",
    "EgAKCRgM7xkgIaAwgDJoFkAEEAAEBM5uJJyb+uwk4lgJQrQFVcw1KBGIpgeeeiVCJIPb3IU2aV4XCsF/bHR27w09va29fWxV"
    "9lUfhGEBqWMUdTJ5T737SRmbo6zjBhajiEFProvcTkd6WBJX8RHC1wzfvMeFmAQ=",
    "EgAKCRgM7xkgIaAwgDJTFkAAAEBAw8KogknMBuvbqBlfd+IyL3R7S1Oq32bwOez/FddStpoR+XAwArjVtXVRVZ80Lk43m/UK"
    "T93H0/rJ9T45FfC0DzqmEE5D8Bbmi0xjgNA=",
    "EgAKCRgM6pkgIaAwgDJHFkAAAEBAzVbvYwsV6Ae3zbDVQ24WyvFbLE7oqjgC//XQENv7F2NqZS0nlNHktvK8YyqLtNOLSEfL"
    "qAPQQUhg+NkrLYYLsoA=",
};

}  // namespace

namespace {

// Sphere shells about voxel `centre`, one per radius, in the integer grid of the cube [0, resolution)^3.
StatusOr<Bvo> Shells(uint32_t resolution, const std::array<int64_t, 3>& centre,
                     std::initializer_list<int64_t> radii) {
  std::vector<Voxel> voxels;
  for (const int64_t radius : radii) {
    const std::vector<Voxel> shell = SphereShell(resolution, centre, radius);
    voxels.insert(voxels.end(), shell.begin(), shell.end());
  }
  return MakeBvo(resolution, voxels, CubeMapping::IntegerGrid());
}

// `bvo` with its voxel views as oicenc paints them for `codec` (`colours` per voxel in Morton order) through
// the layered rig; with `tbvo`, a TBVO naming each voxel's owner.
StatusOr<OctreeImage> WithVoxelViews(const Bvo& bvo, std::span<const Rgba8> colours, ImageCodec codec,
                                     bool tbvo) {
  const std::vector<Voxel> ordered = bvo.ToVoxels();
  OIC_ASSIGN_OR_RETURN(VoxelViewImages views,
                       PaintVoxelViews(ordered, colours, bvo.mapping(),
                                       LayerRig(ordered, bvo.mapping(), bvo.resolution()), codec));
  OctreeImage image;
  image.bvo = bvo;
  if (tbvo) image.voxel_image_index = OwnerImageIndex(views);
  image.cameras = std::move(views.cameras);
  image.images = std::move(views.images);
  image.voxel_views = true;
  return image;
}

}  // namespace

// Voxel views (docs/bitstream.md §5): two nested shells, three voxels thick, with a colour per voxel that no
// neighbour predicts, through the layered rig as oicenc makes it: lossless PNG, and JPEG with a TBVO.
Status AddVoxelViewStreams(std::vector<ValidStream>& suite) {
  OIC_ASSIGN_OR_RETURN(const Bvo bvo, Shells(32, {16, 16, 16}, {13, 12, 11, 6, 5}));
  const std::vector<Voxel> ordered = bvo.ToVoxels();
  std::vector<Rgba8> colours;
  for (const Voxel& v : ordered) {
    const uint32_t h = (v.x * 73856093u) ^ (v.y * 19349663u) ^ (v.z * 83492791u);
    colours.push_back(
        {static_cast<uint8_t>(h), static_cast<uint8_t>(h >> 8), static_cast<uint8_t>(h >> 16), 255});
  }
  struct Variant {
    const char* name;
    const char* exercises;
    ImageCodec codec;
    bool tbvo;
  };
  for (const Variant& v :
       {Variant{"voxel_views_r32_layers_png.oic",
                "voxel views (VOXV): nested 3-voxel-thick shells with a colour per voxel, the "
                "layered rig (near planes inside the object), cropped opaque PNG RGB, afx",
                ImageCodec::kPng, false},
        Variant{"voxel_views_r32_layers_jpeg_tbvo.oic",
                "voxel views (VOXV) as above, JPEG 4:2:0 (quality 60) with optimized "
                "Huffman tables, a TBVO naming each voxel's owner, afx",
                ImageCodec::kJpeg, true}}) {
    OIC_ASSIGN_OR_RETURN(const OctreeImage image, WithVoxelViews(bvo, colours, v.codec, v.tbvo));
    EncodeOptions options;
    options.profile = Profile::kAfx;
    options.image_codec = v.codec;
    options.jpeg_quality = 60;
    auto bytes = EncodeOctreeImage(image, options);
    if (!bytes.ok()) return bytes.status().WithContext(StrCat(v.name, ": "));
    suite.push_back({v.name, v.exercises, "encoder", std::move(bytes).value()});
  }
  return Status::Ok();
}

namespace {

// Voxel views in AV1 (oic's colour_codec 3): three shells about a centre off the cube's, so the cube clips
// the outer two and the cropped views come out odd and even, square and not; colour ramps with a checker, for
// edges. The views are coded 4:2:0 at quality 60 by libaom, and those colour streams are frozen (Av1Source).
Status AddAv1VoxelViewStream(std::vector<ValidStream>& suite, Av1Source source) {
  constexpr char kName[] = "voxel_views_r16_layers_av1.oic";
  OIC_ASSIGN_OR_RETURN(const Bvo bvo, Shells(16, {5, 9, 10}, {7, 6, 3}));
  std::vector<Rgba8> colours;
  for (const Voxel& v : bvo.ToVoxels()) {
    const Rgb rgb = VoxelColour(v, bvo.resolution());
    colours.push_back({rgb[0], rgb[1], rgb[2], 255});
  }
  OIC_ASSIGN_OR_RETURN(const OctreeImage image, WithVoxelViews(bvo, colours, ImageCodec::kAv1, false));
  EncodeOptions options;
  options.profile = Profile::kAfx;
  options.image_codec = ImageCodec::kAv1;
  options.jpeg_quality = 60;
  options.av1_speed = 4;
  ValidStream stream{kName,
                     "voxel views (VOXV) in AV1 (oic's colour_codec 3): three shells the cube clips, the "
                     "layered rig, cropped opaque 4:2:0 views in odd and even sizes, quality 60, afx",
                     "encoder",
                     {},
                     source == Av1Source::kFrozen ? kAv1FrozenEncoder : Av1EncoderVersion()};
  if (source == Av1Source::kEncodeNow) {
    auto bytes = EncodeOctreeImage(image, options);
    if (!bytes.ok()) return bytes.status().WithContext(StrCat(kName, ": "));
    stream.bytes = std::move(bytes).value();
  } else {
    // The encoder's stream with the frozen colour streams in its IMAG chunks: what it wrote with libaom
    // kAv1FrozenEncoder. (The PNG coding only lays the chunks out.)
    if (image.images.size() != std::size(kVoxelViewsAv1Frozen)) {
      return InvalidArgument(kName, ": ", image.images.size(), " views for ", std::size(kVoxelViewsAv1Frozen),
                             " frozen AV1 streams");
    }
    options.image_codec = ImageCodec::kPng;
    OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> laid_out, EncodeOctreeImage(image, options));
    OIC_ASSIGN_OR_RETURN(std::vector<Chunk> chunks, Split(laid_out));
    for (uint32_t k = 0; k < image.images.size(); ++k) {
      Payload(chunks, kChunkImage, static_cast<int>(k)) =
          ImagePayload(k, ImageCodec::kAv1, AlphaMode::kOpaque, FromBase64(kVoxelViewsAv1Frozen[k]), {});
    }
    stream.bytes = Assemble(chunks);
  }
  suite.push_back(std::move(stream));
  return Status::Ok();
}

}  // namespace

StatusOr<std::vector<ValidStream>> DefineValidStreams(Av1Source av1) {
  UnsetJpegEnvironment();
  std::vector<ValidStream> suite;
  auto encoded = [&](const std::string& name, const std::string& exercises, const OctreeImage& image,
                     Profile profile, ImageCodec codec = ImageCodec::kPng, int quality = 90) -> Status {
    EncodeOptions options;
    options.profile = profile;
    options.image_codec = codec;
    options.jpeg_quality = quality;
    options.jpeg_optimized_tables = false;  // the frozen streams were written with the standard tables
    auto bytes = EncodeOctreeImage(image, options);
    if (!bytes.ok()) return bytes.status().WithContext(name + ": ");
    suite.push_back({name, exercises, "encoder", std::move(bytes).value()});
    return Status::Ok();
  };
  auto geometry = [&](const std::string& name, const std::string& exercises, const Bvo& bvo,
                      Profile profile) {
    OctreeImage image;
    image.bvo = bvo;
    return encoded(name, exercises, image, profile);
  };

  // Format 1.0's first suite, unchanged.
  OIC_ASSIGN_OR_RETURN(const Bvo torus, FromIngest("torus", 64));
  OIC_RETURN_IF_ERROR(
      geometry("torus_r64_afx.oic", "a voxelized procedural torus, fit mapping, afx", torus, Profile::kAfx));
  OIC_RETURN_IF_ERROR(
      geometry("torus_r64_raw.oic", "the same octree in the raw profile", torus, Profile::kRaw));
  OIC_ASSIGN_OR_RETURN(const Bvo sphere, FromIngest("sphere", 100));
  OIC_RETURN_IF_ERROR(
      geometry("sphere_r100_afx.oic", "R not a power of two (clipped cube), afx", sphere, Profile::kAfx));
  OIC_ASSIGN_OR_RETURN(const Bvo box, FromIngest("box", 33));
  OIC_RETURN_IF_ERROR(
      geometry("box_r33_raw.oic", "R = 2^5 + 1: one voxel past a power of two, raw", box, Profile::kRaw));
  OIC_ASSIGN_OR_RETURN(const Bvo full, MakeBvo(16, Block({0, 0, 0}, {16, 16, 16}), {}));
  OIC_RETURN_IF_ERROR(
      geometry("full_r16_afx.oic", "the full cube: every node byte 0xFF", full, Profile::kAfx));
  {
    std::mt19937 rng(65536);
    std::vector<Voxel> sparse = {
        {0, 0, 0}, {65535, 65535, 65535}, {65535, 0, 0}, {0, 65535, 0}, {0, 0, 65535}};
    for (int i = 0; i < 200; ++i) {
      sparse.push_back({static_cast<uint32_t>(rng() & 0xFFFF), static_cast<uint32_t>(rng() & 0xFFFF),
                        static_cast<uint32_t>(rng() & 0xFFFF)});
    }
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(65536, sparse, CubeMapping::IntegerGrid()));
    OIC_RETURN_IF_ERROR(geometry("sparse_r65536_afx.oic",
                                 "maximum depth 16, corners and random voxels, integer-grid mapping", bvo,
                                 Profile::kAfx));
  }
  OIC_ASSIGN_OR_RETURN(const Bvo empty, MakeBvo(256, {}, {}));
  OIC_RETURN_IF_ERROR(geometry("empty_r256_afx.oic", "an empty octree: no node bytes, 4-byte afx stream",
                               empty, Profile::kAfx));
  OIC_ASSIGN_OR_RETURN(const Bvo one, MakeBvo(1, {{0, 0, 0}}, {}));
  OIC_RETURN_IF_ERROR(
      geometry("one_voxel_r1_raw.oic", "R = 1, depth 0: the voxel count alone", one, Profile::kRaw));
  OIC_RETURN_IF_ERROR(geometry("one_voxel_r1_afx.oic", "R = 1, depth 0, afx", one, Profile::kAfx));
  {
    std::vector<Voxel> line;
    for (uint32_t x = 0; x < 128; ++x) line.push_back({x, 5, 77});
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(128, line, {}));
    OIC_RETURN_IF_ERROR(geometry("line_r128_afx.oic", "one long line along x", bvo, Profile::kAfx));
  }

  // Added with the SHA-256 manifest: small R, reference images, TBVO, and what only a hand-assembled stream
  // has.
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo,
                         MakeBvo(2, {{0, 0, 0}, {1, 1, 0}, {1, 0, 1}}, CubeMapping{{0, 0, 0}, 0.5}));
    OIC_RETURN_IF_ERROR(
        geometry("tiny_r2_raw.oic", "R = 2: depth 1, a single node byte (0x29), raw", bvo, Profile::kRaw));
  }
  {
    const std::vector<Voxel> voxels = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}, {0, 0, 2},
                                       {2, 0, 2}, {0, 2, 2}, {2, 2, 2}, {1, 1, 1}, {2, 1, 0}};
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(3, voxels, CubeMapping{{-1.5, -1.5, -1.5}, 1.0}));
    OIC_RETURN_IF_ERROR(
        geometry("corners_r3_afx.oic",
                 "R = 3 (not a power of two): the 4^3 cube clipped to [0, 3)^3, its corners, afx", bvo,
                 Profile::kAfx));
  }
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo,
                         MakeBvo(32, TorusShell(32, 9.0, 4.0, 0.75), CubeMapping{{-1, -1, -1}, 0.0625}));
    ViewSpec views;
    for (int face = 0; face < 6; ++face) views.cameras.push_back(OrthoFace(face, {0, 0, 0}, 1.0, 24, 24));
    views.tbvo = true;
    OIC_RETURN_IF_ERROR(
        encoded("torus_r32_box6_png_alpha_tbvo.oic",
                "6 orthographic cameras, PNG RGBA images (alpha in the colour stream), TBVO, afx",
                WithViews(bvo, views), Profile::kAfx, ImageCodec::kPng));
  }
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo,
                         MakeBvo(48, SphereShell(48, {24, 24, 24}, 18), CubeMapping::IntegerGrid()));
    ViewSpec views;
    const std::array<double, 3> centre = {24, 24, 24};
    views.cameras = {LookingAt(centre, 60, {0, 1, 0}, 0.0f, 0.75, 32, 32, 19),
                     LookingAt(centre, 60, {0, 1, 0}, 2.0f, 0.75, 32, 32, 19),
                     LookingAt(centre, 60, {1, 0, 0}, -0.9f, 0.75, 32, 32, 19),
                     LookingAt(centre, 60, {1, 1, 0}, 2.6f, 0.75, 32, 32, 19)};
    OIC_RETURN_IF_ERROR(
        encoded("shell_r48_persp4_jpeg_alpha_raw.oic",
                "4 perspective cameras, JPEG 4:2:0 (quality 75) with alpha-plane PNGs, no TBVO, raw",
                WithViews(bvo, views), Profile::kRaw, ImageCodec::kJpeg, 75));
  }
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo,
                         MakeBvo(16, Block({3, 5, 6}, {13, 11, 10}), CubeMapping{{0, 0, 0}, 0.25}));
    ViewSpec views;
    for (int face = 0; face < 6; ++face) views.cameras.push_back(OrthoFace(face, {2, 2, 2}, 2.0, 16, 16));
    views.alpha = false;
    views.tbvo = true;
    views.object_centre = {2, 2, 2};
    OIC_RETURN_IF_ERROR(encoded("block_r16_box6_png_opaque_tbvo_raw.oic",
                                "a solid block, 6 orthographic cameras, opaque PNG RGB images, TBVO, raw",
                                WithViews(bvo, views), Profile::kRaw, ImageCodec::kPng));
  }
  {
    const CubeMapping mapping{{10, 20, 30}, 0.125};
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(256, SphereShell(256, {128, 100, 140}, 12), mapping));
    const std::array<double, 3> centre = bvo.mapping().VoxelCentre({128, 100, 140});
    ViewSpec views;
    views.cameras = {OrthoFace(4, centre, 14 * 0.125, 40, 24), OrthoFace(1, centre, 14 * 0.125, 40, 24),
                     LookingAt(centre, 6.0, {1, 1, 1}, 0.7f, 0.6, 40, 24, 13 * 0.125)};
    views.alpha = false;
    views.background = {200, 190, 180};
    views.tbvo = true;
    views.object_centre = centre;
    OIC_RETURN_IF_ERROR(
        encoded("mixed_r256_jpeg_opaque_tbvo.oic",
                "orthographic and perspective cameras, 40x24 opaque JPEG 4:4:4 (quality 95), TBVO, afx",
                WithViews(bvo, views), Profile::kAfx, ImageCodec::kJpeg, 95));
  }
  {
    std::vector<Voxel> voxels = SphereShell(1024, {600, 400, 300}, 14);
    for (uint32_t k = 0; k < 8; ++k) {
      voxels.push_back({k & 1 ? 1023u : 0u, k & 2 ? 1023u : 0u, k & 4 ? 1023u : 0u});
    }
    const CubeMapping mapping{{-2, -2, -2}, 1.0 / 256};
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(1024, voxels, mapping));
    const std::array<double, 3> centre = bvo.mapping().VoxelCentre({600, 400, 300});
    ViewSpec views;
    views.cameras = {LookingAt(centre, 0.4, {0, 1, 0}, 0.4f, 0.4, 32, 32, 15.0 / 256),
                     LookingAt(centre, 0.4, {1, 0, 0}, 1.9f, 0.4, 32, 32, 15.0 / 256)};
    views.tbvo = true;
    views.object_centre = centre;
    OIC_RETURN_IF_ERROR(
        encoded("sparse_r1024_persp2_png_alpha_tbvo.oic",
                "R = 1024, sparse: a small shell and the cube's corners; 2 perspective cameras, PNG "
                "RGBA, a depth-10 TBVO, afx",
                WithViews(bvo, views), Profile::kAfx, ImageCodec::kPng));
  }
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(1, {{0, 0, 0}}, CubeMapping{{0, 0, 0}, 2.0}));
    ViewSpec views;
    views.cameras = {OrthoFace(4, {1, 1, 1}, 2.0, 16, 16)};
    views.tbvo = true;
    views.object_centre = {1, 1, 1};
    OIC_RETURN_IF_ERROR(
        encoded("voxel_r1_png_alpha_tbvo.oic",
                "R = 1 with one orthographic camera, a PNG RGBA image and a depth-0 TBVO (the root's "
                "index alone), afx",
                WithViews(bvo, views), Profile::kAfx, ImageCodec::kPng));
  }
  {
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(8, {}, CubeMapping{{0, 0, 0}, 0.5}));
    ViewSpec views;
    views.cameras = {OrthoFace(0, {2, 2, 2}, 2.0, 16, 16), OrthoFace(3, {2, 2, 2}, 2.0, 16, 16)};
    views.alpha = false;
    OIC_RETURN_IF_ERROR(
        encoded("empty_r8_png_images.oic",
                "reference images of an empty octree: 2 opaque PNG views of the background, raw",
                WithViews(bvo, views), Profile::kRaw, ImageCodec::kPng));
  }
  OIC_RETURN_IF_ERROR(AddVoxelViewStreams(suite));
  {
    OIC_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, AssembledStream());
    suite.push_back(
        {"assembled_v1_1_grey.oic",
         "assembled by hand: version 1.1 with a longer header, unknown chunks, TBVO and IMAG before BVO "
         "and CAMS, grey PNG, grey+alpha PNG, grey JPEG with an alpha plane; TBVO, afx",
         "assembled", std::move(bytes)});
  }
  OIC_RETURN_IF_ERROR(AddAv1VoxelViewStream(suite, av1));

  // The cm profile (oic's extension, profile 2): the afx geometry streams' octrees again, and the afx stream
  // with images, so that every shape of tree the afx streams exercise is coded by the cm model too.
  OIC_RETURN_IF_ERROR(
      geometry("torus_r64_cm.oic", "torus_r64_afx's octree in the cm profile", torus, Profile::kCm));
  OIC_RETURN_IF_ERROR(
      geometry("sphere_r100_cm.oic", "R not a power of two (clipped cube), cm", sphere, Profile::kCm));
  OIC_RETURN_IF_ERROR(geometry("full_r16_cm.oic", "the full cube in cm: every child bit certain once learnt",
                               full, Profile::kCm));
  OIC_RETURN_IF_ERROR(geometry("empty_r256_cm.oic",
                               "an empty octree in cm: no node bytes, the 4 bytes of a flushed coder", empty,
                               Profile::kCm));
  OIC_RETURN_IF_ERROR(
      geometry("one_voxel_r1_cm.oic", "R = 1, depth 0, cm: no node bytes, 4-byte stream", one, Profile::kCm));
  {
    std::vector<Voxel> line;
    for (uint32_t x = 0; x < 128; ++x) line.push_back({x, 5, 77});
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(128, line, {}));
    OIC_RETURN_IF_ERROR(geometry("line_r128_cm.oic", "one long line along x, cm", bvo, Profile::kCm));
  }
  {
    // sparse_r65536_afx's voxels: depth 16, the deepest the cm traversal goes.
    std::mt19937 rng(65536);
    std::vector<Voxel> sparse = {
        {0, 0, 0}, {65535, 65535, 65535}, {65535, 0, 0}, {0, 65535, 0}, {0, 0, 65535}};
    for (int i = 0; i < 200; ++i) {
      sparse.push_back({static_cast<uint32_t>(rng() & 0xFFFF), static_cast<uint32_t>(rng() & 0xFFFF),
                        static_cast<uint32_t>(rng() & 0xFFFF)});
    }
    OIC_ASSIGN_OR_RETURN(const Bvo bvo, MakeBvo(65536, sparse, CubeMapping::IntegerGrid()));
    OIC_RETURN_IF_ERROR(geometry("sparse_r65536_cm.oic",
                                 "maximum depth 16 in cm, corners and random voxels, integer-grid mapping",
                                 bvo, Profile::kCm));
  }
  {
    // torus_r32_box6_png_alpha_tbvo.oic with its octree in cm.
    OIC_ASSIGN_OR_RETURN(const Bvo bvo,
                         MakeBvo(32, TorusShell(32, 9.0, 4.0, 0.75), CubeMapping{{-1, -1, -1}, 0.0625}));
    ViewSpec views;
    for (int face = 0; face < 6; ++face) views.cameras.push_back(OrthoFace(face, {0, 0, 0}, 1.0, 24, 24));
    views.tbvo = true;
    OIC_RETURN_IF_ERROR(
        encoded("torus_r32_box6_png_alpha_tbvo_cm.oic",
                "6 orthographic cameras, PNG RGBA images (alpha in the colour stream), TBVO, cm",
                WithViews(bvo, views), Profile::kCm, ImageCodec::kPng));
  }
  return suite;
}

StatusOr<Bvo> CmGoldenOctree() {
  // Three sphere shells about a voxel off the cube's centre, the outer one clipped by the cube's faces:
  // integer arithmetic only, so the same octree on every build.
  return Shells(64, {30, 33, 35}, {31, 22, 12});
}

StatusOr<std::vector<uint8_t>> CmGoldenStream() {
  OIC_ASSIGN_OR_RETURN(const Bvo bvo, CmGoldenOctree());
  return EncodeCmBvo(bvo.nodes(), bvo.depth());
}

StatusOr<std::vector<std::vector<uint8_t>>> Av1ColourStreams(std::span<const uint8_t> file) {
  OIC_ASSIGN_OR_RETURN(const std::vector<Chunk> chunks, Split(file));
  std::vector<std::vector<uint8_t>> streams;
  for (const Chunk& c : chunks) {
    if (c.type != kChunkImage || c.payload.size() < kImageColour) continue;
    if (Get(c.payload, kImageCodec) == static_cast<uint8_t>(ImageCodec::kAv1)) {
      streams.push_back(SplitImage(c.payload).colour);
    }
  }
  return streams;
}

std::string Base64(std::span<const uint8_t> bytes) {
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t group = 0;
    for (size_t k = 0; k < 3; ++k) group = group << 8 | (k < n ? bytes[i + k] : 0u);
    for (size_t k = 0; k < 4; ++k) {
      out += k <= n ? kBase64Alphabet[(group >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

// ---- The malformed streams ----

namespace {

constexpr StatusCode kTruncated = StatusCode::kTruncated, kCorrupt = StatusCode::kCorrupt,
                     kLimit = StatusCode::kLimitExceeded, kUnsupported = StatusCode::kUnsupported;

// The valid streams the malformed ones are made from, each also split into its chunks.
struct MalformedBases {
  std::vector<uint8_t> afx, raw;  // torus_r64_afx, torus_r64_raw
  std::vector<uint8_t> png;       // 6 orthographic cameras, PNG with alpha, TBVO, afx
  std::vector<Chunk> afx_chunks, raw_chunks, png_chunks;
  std::vector<Chunk> jpeg_chunks;      // 4 perspective cameras, JPEG with alpha planes, raw
  std::vector<Chunk> clipped_chunks;   // R = 33, raw
  std::vector<Chunk> opaque_chunks;    // 6 orthographic cameras, opaque RGB PNGs, raw
  std::vector<Chunk> empty_chunks;     // an empty octree with 2 opaque PNG views
  std::vector<Chunk> tiny_chunks;      // R = 2, raw, no images
  std::vector<Chunk> av1_chunks;       // AV1 voxel views, 12 opaque images
  std::vector<Chunk> cm_chunks;        // torus_r64_cm
  std::vector<Chunk> full_cm_chunks;   // R = 16, the full cube, cm
  std::vector<Chunk> empty_cm_chunks;  // R = 256, an empty octree, cm
};

StatusOr<MalformedBases> LoadBases(const std::vector<ValidStream>& valid) {
  auto base = [&](const std::string& name) -> const std::vector<uint8_t>* {
    for (const ValidStream& s : valid) {
      if (s.name == name) return &s.bytes;
    }
    return nullptr;
  };
  const std::vector<uint8_t>* afx = base("torus_r64_afx.oic");
  const std::vector<uint8_t>* raw = base("torus_r64_raw.oic");
  const std::vector<uint8_t>* png = base("torus_r32_box6_png_alpha_tbvo.oic");
  const std::vector<uint8_t>* jpeg = base("shell_r48_persp4_jpeg_alpha_raw.oic");
  const std::vector<uint8_t>* clipped = base("box_r33_raw.oic");
  const std::vector<uint8_t>* opaque = base("block_r16_box6_png_opaque_tbvo_raw.oic");
  const std::vector<uint8_t>* empty = base("empty_r8_png_images.oic");
  const std::vector<uint8_t>* tiny = base("tiny_r2_raw.oic");
  const std::vector<uint8_t>* av1 = base("voxel_views_r16_layers_av1.oic");
  const std::vector<uint8_t>* cm = base("torus_r64_cm.oic");
  const std::vector<uint8_t>* full_cm = base("full_r16_cm.oic");
  const std::vector<uint8_t>* empty_cm = base("empty_r256_cm.oic");
  if (!afx || !raw || !png || !jpeg || !clipped || !opaque || !empty || !tiny || !av1 || !cm || !full_cm ||
      !empty_cm) {
    return InvalidArgument("the malformed streams' base streams are missing from the valid suite");
  }
  MalformedBases b;
  b.afx = *afx;
  b.raw = *raw;
  b.png = *png;
  OIC_ASSIGN_OR_RETURN(b.afx_chunks, Split(*afx));
  OIC_ASSIGN_OR_RETURN(b.raw_chunks, Split(*raw));
  OIC_ASSIGN_OR_RETURN(b.png_chunks, Split(*png));
  OIC_ASSIGN_OR_RETURN(b.jpeg_chunks, Split(*jpeg));
  OIC_ASSIGN_OR_RETURN(b.clipped_chunks, Split(*clipped));
  OIC_ASSIGN_OR_RETURN(b.opaque_chunks, Split(*opaque));
  OIC_ASSIGN_OR_RETURN(b.empty_chunks, Split(*empty));
  OIC_ASSIGN_OR_RETURN(b.tiny_chunks, Split(*tiny));
  OIC_ASSIGN_OR_RETURN(b.av1_chunks, Split(*av1));
  OIC_ASSIGN_OR_RETURN(b.cm_chunks, Split(*cm));
  OIC_ASSIGN_OR_RETURN(b.full_cm_chunks, Split(*full_cm));
  OIC_ASSIGN_OR_RETURN(b.empty_cm_chunks, Split(*empty_cm));
  return b;
}

// The malformed streams in the making, in manifest order.
struct MalformedSuite {
  const MalformedBases& bases;
  std::vector<MalformedStream> streams;

  MalformedStream& Add(const std::string& name, const std::string& category, const std::string& breaks,
                       std::vector<uint8_t> bytes, StatusCode code, const std::string& message) {
    streams.push_back({name, category, breaks, code, message, "", StatusCode::kOk, "", std::move(bytes)});
    return streams.back();
  }
};

// A copy of `chunks` changed by `edit`, assembled with every CRC right: the fault reaches the parsers.
std::vector<uint8_t> Edited(std::vector<Chunk> chunks, const std::function<void(std::vector<Chunk>&)>& edit) {
  edit(chunks);
  return Assemble(chunks);
}
// The same for image k's colour stream alone (colour_bytes follows it).
std::vector<uint8_t> ColourEdited(const std::vector<Chunk>& chunks, int k,
                                  const std::function<void(std::vector<uint8_t>&)>& edit) {
  return Edited(chunks, [k, &edit](std::vector<Chunk>& c) {
    ImageParts p = SplitImage(Payload(c, kChunkImage, k));
    edit(p.colour);
    Payload(c, kChunkImage, k) = JoinImage(p);
  });
}
std::vector<uint8_t> Cut(const std::vector<uint8_t>& file, size_t size) {
  return std::vector<uint8_t>(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(size));
}
std::vector<uint8_t> Flipped(std::vector<uint8_t> file, size_t offset, int bit) {
  file[offset] = static_cast<uint8_t>(file[offset] ^ (1u << bit));
  return file;
}
// The file with `size` bytes at `offset` replaced by `value`, little endian.
std::vector<uint8_t> Patched(std::vector<uint8_t> file, size_t offset, uint64_t value, int size = 1) {
  PutLe(file, offset, value, size);
  return file;
}
std::vector<uint8_t> Appended(std::vector<uint8_t> file, std::span<const uint8_t> tail) {
  file.insert(file.end(), tail.begin(), tail.end());
  return file;
}

// Format 1.0's first malformed streams, unchanged (made from torus_r64_afx / _raw).
void AddFirstSuite(MalformedSuite& s) {
  const auto& afx = s.bases.afx;
  const auto& afx_chunks = s.bases.afx_chunks;
  const auto& raw_chunks = s.bases.raw_chunks;
  s.Add("bad_magic.oic", "magic", "not an .oic file: the third magic byte changed", Patched(afx, 2, 'X'),
        kCorrupt, "bad magic");
  s.Add("bad_truncated.oic", "truncation", "the file cut in the middle of the BVO chunk",
        Cut(afx, afx.size() / 2), kTruncated, "declares");
  s.Add("bad_no_end.oic", "truncation", "cut at a chunk boundary: OEND missing",
        Cut(afx, afx.size() - kChunkOverhead), kTruncated, "without the OEND chunk");
  const uint8_t zero[] = {0};
  s.Add("bad_trailing.oic", "trailing", "a byte after OEND", Appended(afx, zero), kCorrupt,
        "follow the OEND chunk");
  s.Add("bad_crc.oic", "bad_crc", "a flipped bit in the BVO chunk, its CRC left as it was",
        Flipped(afx, afx.size() - 40, 2), kCorrupt, "CRC-32 mismatch");
  s.Add("bad_version.oic", "version", "format version 2.0 (its header otherwise the same)",
        Edited(afx_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderVersionMajor, 2); }),
        kUnsupported, "format version 2");
  s.Add("bad_afx_short.oic", "truncation", "the afx stream one byte short inside a valid chunk",
        Edited(afx_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo).pop_back(); }), kTruncated,
        "afx");
  s.Add("bad_afx_long.oic", "trailing", "the afx stream with one byte too many inside a valid chunk",
        Edited(afx_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo).push_back(0x55); }), kCorrupt,
        "trailing");
  s.Add("bad_raw_zero_node.oic", "flipped_bits", "a zero node byte (raw), CRC recomputed",
        Edited(raw_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo)[kBvoData + 5] = 0; }), kCorrupt,
        "is zero");
  s.Add("bad_node_limit.oic", "bomb", "a BVO chunk claiming 2^40 nodes and 2^40 voxels",
        Edited(raw_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkBvo), kBvoNodeCount, uint64_t{1} << 40);
                 Put(Payload(c, kChunkBvo), kBvoVoxelCount, uint64_t{1} << 40);
               }),
        kLimit, "exceed the limit");
}

// Truncations.
void AddTruncations(MalformedSuite& s) {
  const auto& png = s.bases.png;
  const auto& afx_chunks = s.bases.afx_chunks;
  const auto& png_chunks = s.bases.png_chunks;
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  s.Add("truncated_empty_file.oic", "truncation", "an empty file", {}, kTruncated, "shorter than the magic");
  s.Add("truncated_in_magic.oic", "truncation", "the first 5 bytes of a valid stream", Cut(png, 5),
        kTruncated, "shorter than the magic");
  s.Add("truncated_magic_only.oic", "truncation", "the magic and nothing else", Cut(png, kMagic.size()),
        kTruncated, "without the OEND chunk");
  s.Add("truncated_in_file_header.oic", "truncation", "cut 20 bytes into the OHDR payload",
        Cut(png, PayloadOffset(png_chunks, kChunkHeader) + 20), kTruncated,
        "'OHDR' at byte offset 8 declares 48");
  s.Add("truncated_in_chunk_framing.oic", "truncation",
        "cut 6 bytes into the framing of the chunk after OHDR",
        Cut(png, ChunkOffset(png_chunks, kChunkCameras) + 6), kTruncated, "framing needs 12");
  s.Add("truncated_short_header.oic", "truncation",
        "an OHDR of 40 bytes (the image count missing), CRC right",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkHeader).resize(40); }), kTruncated,
        "OHDR ends early");
  s.Add("truncated_bvo_chunk_header.oic", "truncation", "a BVO payload of 10 bytes: its counts cut",
        Edited(afx_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo).resize(10); }), kTruncated,
        "BVO chunk header ends early");
  s.Add("truncated_in_afx_payload.oic", "truncation",
        "cut in the middle of the afx BVO payload of an image stream",
        Cut(png,
            ChunkOffset(png_chunks, kChunkBvo) + kChunkOverhead + Payload(png_chunks, kChunkBvo).size() / 2),
        kTruncated, "'BVO ' at byte offset");
  s.Add("truncated_in_image.oic", "truncation", "cut in the middle of the fourth IMAG chunk",
        Cut(png, ChunkOffset(png_chunks, kChunkImage, 3) + 40), kTruncated, "'IMAG' at byte offset");
  s.Add("truncated_cams_record.oic", "truncation",
        "the CAMS payload one byte short of its 6 records, CRC right",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkCameras).pop_back(); }), kTruncated,
        "CAMS chunk at byte offset");
  s.Add("truncated_png_stream.oic", "truncation", "image 2's PNG cut to half, colour_bytes and CRC matching",
        ColourEdited(png_chunks, 2, [](std::vector<uint8_t>& colour) { colour.resize(colour.size() / 2); }),
        kTruncated, "PNG: the data ends early");
  s.Add("truncated_jpeg_stream.oic", "truncation",
        "image 1's JPEG cut to half (its alpha plane kept), sizes and CRC matching",
        ColourEdited(jpeg_chunks, 1, [](std::vector<uint8_t>& colour) { colour.resize(colour.size() / 2); }),
        kTruncated, "colour: JPEG: ");
  s.Add("truncated_alpha_plane.oic", "truncation", "image 0's alpha-plane PNG 10 bytes short, CRC right",
        Edited(jpeg_chunks,
               [](std::vector<Chunk>& c) {
                 std::vector<uint8_t>& p = Payload(c, kChunkImage, 0);
                 p.resize(p.size() - 10);
               }),
        kTruncated, "alpha plane: PNG");
  s.Add("truncated_tbvo_stream.oic", "truncation", "the TBVO range-coded stream one byte short, CRC right",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkTbvo).pop_back(); }), kTruncated,
        "TBVO: range-coded stream of 98 bytes ended 1 bytes early");
}

// Flipped bits with the CRC left wrong: the framing catches them.
void AddCrcFlips(MalformedSuite& s) {
  const auto& png = s.bases.png;
  const auto& png_chunks = s.bases.png_chunks;
  s.Add("crc_flip_in_header.oic", "bad_crc", "a flipped bit in the OHDR resolution, CRC left as it was",
        Flipped(png, PayloadOffset(png_chunks, kChunkHeader) + kHeaderResolution.offset, 3), kCorrupt,
        "'OHDR' at byte offset 8: CRC-32 mismatch");
  s.Add("crc_flip_in_image.oic", "bad_crc", "a flipped bit inside image 4's PNG, CRC left as it was",
        Flipped(png, PayloadOffset(png_chunks, kChunkImage, 4) + 60, 5), kCorrupt, "'IMAG' at byte offset");
  s.Add("crc_flip_in_crc.oic", "bad_crc", "a flipped bit in the OEND chunk's CRC field",
        Flipped(png, png.size() - 1, 0), kCorrupt, "'OEND' at byte offset");
  s.Add(
      "png_ancillary_crc.oic", "bad_crc",
      "image 0's PNG gains a tEXt chunk whose CRC is wrong (a PNG decoder only warns of it), IMAG CRC right",
      ColourEdited(png_chunks, 0,
                   [](std::vector<uint8_t>& colour) {
                     const std::string text("Comment\0oic", 11);  // keyword, separator, text
                     colour = WithPngChunk(colour, "tEXt", {text.begin(), text.end()}, true);
                   }),
      kCorrupt, "colour: PNG: tEXt: CRC error");
}

// Flipped bits with the CRC recomputed, from here to AddImageAndTbvoFlips: the payload parsers must catch
// them. Three flips in the afx stream, one for each way the decoder notices (every flip tried was noticed).
// Most flips now end at a level boundary (a level larger than the nodes left); byte 64 bit 3 is the first
// from byte 61 on that still leads the range decoder outside its interval first.
void AddAfxFlips(MalformedSuite& s) {
  const auto& afx_chunks = s.bases.afx_chunks;
  auto afx_flip = [&](size_t at, int bit) {
    return Edited(afx_chunks, [at, bit](std::vector<Chunk>& c) {
      std::vector<uint8_t>& p = Payload(c, kChunkBvo);
      p[at] = static_cast<uint8_t>(p[at] ^ (1u << bit));
    });
  };
  s.Add("flip_afx_zero_node.oic", "flipped_bits",
        "a flipped bit in the afx-coded node bytes that decodes to a zero node byte, CRC recomputed",
        afx_flip(241, 0), kCorrupt, "node byte 821 (level 4) is zero");
  s.Add("flip_afx_outside_interval.oic", "flipped_bits",
        "a flipped bit in the afx-coded node bytes that leads the range decoder outside its interval, CRC "
        "recomputed",
        afx_flip(64, 3), kCorrupt, "a code value outside the coding interval");
  s.Add(
      "flip_afx_runs_out.oic", "flipped_bits",
      "a flipped bit in the middle of the afx-coded node bytes: the decoder wants more bytes than the chunk "
      "has "
      "(reported as the early end it is), CRC recomputed",
      afx_flip(kBvoData + (Payload(afx_chunks, kChunkBvo).size() - kBvoData) / 2, 4), kTruncated,
      "range-coded stream of 1772 bytes ended");
}

// R = 33: a last-level node of the clipped cube gains a child at x = 33; the voxel count is raised to match,
// so the clipping check itself must refuse it.
StatusOr<std::vector<uint8_t>> ChildOutsideClippedCube(std::vector<Chunk> c) {
  std::vector<uint8_t>& p = Payload(c, kChunkBvo);
  const uint64_t voxels = Get(p, kBvoVoxelCount);
  const std::span<const uint8_t> node_bytes(p.data() + kBvoData, p.size() - kBvoData);
  OIC_ASSIGN_OR_RETURN(const Bvo bvo, Bvo::FromNodeBytes(33, {node_bytes.begin(), node_bytes.end()}, voxels));
  std::vector<uint64_t> parents;
  for (uint64_t code : bvo.ToMortonCodes()) {
    if (parents.empty() || parents.back() != code >> 3) parents.push_back(code >> 3);
  }
  const size_t last_level = p.size() - parents.size();
  for (size_t j = 0; j < parents.size(); ++j) {
    for (int child = 0; child < 8; ++child) {
      uint32_t x, y, z;
      MortonDecode((parents[j] << 3) | static_cast<uint64_t>(child), x, y, z);
      if ((p[last_level + j] & (1u << child)) == 0 && (x >= 33 || y >= 33 || z >= 33)) {
        p[last_level + j] = static_cast<uint8_t>(p[last_level + j] | (1u << child));
        Put(p, kBvoVoxelCount, voxels + 1);
        return Assemble(c);
      }
    }
  }
  return InvalidArgument("box_r33_raw has no last-level node next to the clipped faces");
}

Status AddRawFlips(MalformedSuite& s) {
  const auto& raw_chunks = s.bases.raw_chunks;
  {
    // The first node byte of the last level with one bit set: flipping it leaves a node with no children.
    std::vector<Chunk> c = raw_chunks;
    std::vector<uint8_t>& p = Payload(c, kChunkBvo);
    size_t at = p.size() - 1;
    while (at > kBvoData && std::popcount(p[at]) != 1) --at;
    p[at] = 0;
    s.Add("flip_raw_node_to_zero.oic", "flipped_bits",
          "a last-level raw node byte with one child flipped to 0x00, CRC recomputed", Assemble(c), kCorrupt,
          "is zero");
  }
  s.Add("flip_raw_extra_child.oic", "flipped_bits",
        "a flipped bit adds a child to the last raw node byte, CRC recomputed",
        Edited(raw_chunks,
               [](std::vector<Chunk>& c) {
                 std::vector<uint8_t>& p = Payload(c, kChunkBvo);
                 size_t at = p.size() - 1;
                 while (p[at] == 0xFF) --at;  // the last level of a torus has bytes with free bits
                 p[at] = static_cast<uint8_t>(p[at] | (1u << std::countr_one(p[at])));
               }),
        kCorrupt, "more than the 10952 voxels the stream declares");
  OIC_ASSIGN_OR_RETURN(std::vector<uint8_t> outside, ChildOutsideClippedCube(s.bases.clipped_chunks));
  s.Add(
      "flip_raw_child_outside_cube.oic", "flipped_bits",
      "R = 33: a raw node byte marks a voxel at coordinate 33, outside [0, 33); voxel count and CRC matching",
      std::move(outside), kCorrupt, "outside the cube of side 33");
  return Status::Ok();
}

// Camera fields flipped, CRC recomputed.
void AddCameraFlips(MalformedSuite& s) {
  const auto& png_chunks = s.bases.png_chunks;
  s.Add("flip_camera_float_nan.oic", "flipped_bits",
        "camera 2's horizontal fieldOfView made a NaN, CRC recomputed",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraFovX, 0x7FC00000u, CameraRecordAt(2));
               }),
        kCorrupt, "camera 2 at byte offset");
  {
    // One flipped exponent bit turns a float of magnitude in [1, 2) into a NaN or an infinity.
    std::vector<Chunk> c = png_chunks;
    std::vector<uint8_t>& p = Payload(c, kChunkCameras);
    size_t field = 0;
    for (size_t f = 0; f < kCameraFloats && field == 0; ++f) {
      const size_t at = CameraRecordAt(0) + sizeof(float) * f;
      const uint32_t bits = static_cast<uint32_t>(GetLe(p, at, sizeof(float)));
      if (((bits >> 23) & 0xFF) == 0x7F) field = at;
    }
    if (field == 0) {
      Put(p, kCameraPositionX, 0x7F800000u, CameraRecordAt(0));  // := +infinity
    } else {
      p[field + 3] = static_cast<uint8_t>(p[field + 3] ^ 0x40);
    }
    s.Add("flip_camera_exponent.oic", "flipped_bits",
          "one exponent bit of a camera-0 float flipped (-> NaN or inf), CRC recomputed", Assemble(c),
          kCorrupt, "not finite");
  }
  s.Add("flip_orthographic_flag.oic", "flipped_bits", "camera 1's orthographic byte 1 -> 3, CRC recomputed",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Payload(c, kChunkCameras)[CameraRecordAt(1) + kCameraOrthographic.offset] = 3;
               }),
        kCorrupt, "orthographic is not 0 or 1");
  s.Add("flip_orthographic_flag_giant_image.oic", "flipped_bits",
        "camera 0's orthographic byte 1 -> 2 and its image 65536 x 65536: the record's bytes are checked "
        "before its values, CRC recomputed",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 std::vector<uint8_t>& p = Payload(c, kChunkCameras);
                 p[CameraRecordAt(0) + kCameraOrthographic.offset] = 2;
                 Put(p, kCameraWidth, 65536, CameraRecordAt(0));
                 Put(p, kCameraHeight, 65536, CameraRecordAt(0));
               }),
        kCorrupt, "camera 0 at byte offset 80: orthographic is not 0 or 1");
  s.Add("flip_camera_zero_axis.oic", "flipped_bits",
        "camera 1's rotation axis (0, 1, 0) made (0, 0, 0), its angle of -pi/2 kept, CRC recomputed",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraAxisY, 0, CameraRecordAt(1));
               }),
        kCorrupt, "about a zero axis");
}

// Image and TBVO streams flipped, CRC recomputed.
void AddImageAndTbvoFlips(MalformedSuite& s) {
  const auto& png_chunks = s.bases.png_chunks;
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  s.Add("flip_png_idat.oic", "flipped_bits",
        "a flipped bit in image 1's PNG IDAT data (the PNG's own CRC wrong), IMAG CRC recomputed",
        ColourEdited(png_chunks, 1,
                     [](std::vector<uint8_t>& colour) { colour[PngChunkData(colour, "IDAT") + 10] ^= 0x08; }),
        kCorrupt, "colour: PNG: IDAT");
  s.Add("flip_jpeg_marker.oic", "flipped_bits",
        "image 2's JPEG start-of-frame marker C0 -> C8 (reserved), IMAG CRC recomputed",
        ColourEdited(jpeg_chunks, 2,
                     [](std::vector<uint8_t>& colour) { colour[JpegMarker(colour, 0xC0) + 1] ^= 0x08; }),
        kCorrupt, "colour: JPEG: Unsupported JPEG process");
  s.Add("flip_tbvo_stream.oic", "flipped_bits",
        "a flipped bit in the TBVO range-coded stream, CRC recomputed",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 std::vector<uint8_t>& p = Payload(c, kChunkTbvo);
                 p[kTbvoChunkHeaderSize + 1] ^= 0x80;
               }),
        kCorrupt, "TBVO: range-coded stream: 94 trailing bytes");
}

// Counts that lie.
void AddLyingCounts(MalformedSuite& s) {
  const auto& png = s.bases.png;
  const auto& raw_chunks = s.bases.raw_chunks;
  const auto& png_chunks = s.bases.png_chunks;
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  s.Add("lie_raw_node_count.oic", "lying_count", "the raw BVO claims one node byte more than it has",
        Edited(raw_chunks,
               [](std::vector<Chunk>& c) {
                 auto& p = Payload(c, kChunkBvo);
                 Put(p, kBvoNodeCount, Get(p, kBvoNodeCount) + 1);
               }),
        kTruncated, "node bytes, header says");
  s.Add("lie_voxel_count.oic", "lying_count", "the afx BVO claims one voxel fewer than its node bytes mark",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 auto& p = Payload(c, kChunkBvo);
                 Put(p, kBvoVoxelCount, Get(p, kBvoVoxelCount) - 1);
               }),
        kCorrupt, "voxels the stream declares");
  s.Add(
      "lie_image_count_more.oic", "lying_count", "the header says 7 images, the file has 6",
      Edited(png_chunks, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderImageCount, 7); }),
      kCorrupt, "6 'IMAG' chunks, the header says 7");
  s.Add(
      "lie_image_count_fewer.oic", "lying_count", "the header says 5 images, the file has 6",
      Edited(png_chunks, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderImageCount, 5); }),
      kCorrupt, "one more than the header's 5 images");
  s.Add("lie_camera_count.oic", "lying_count", "the CAMS chunk counts 5 cameras for 6 images",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkCameras), kCamerasCount, 5); }),
        kCorrupt, "5 cameras, the header says 6");
  s.Add("lie_camera_count_more.oic", "lying_count",
        "the CAMS chunk counts 7 cameras for 6 images and holds 6: the count is checked before the length",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkCameras), kCamerasCount, 7); }),
        kCorrupt, "7 cameras, the header says 6");
  s.Add("lie_chunk_length.oic", "lying_count", "the BVO chunk's length runs 16 MiB past the end of the file",
        Patched(png, ChunkOffset(png_chunks, kChunkBvo) + kChunkLength.offset, 0x01000000, kChunkLength.size),
        kTruncated, "declares 16777216 payload bytes");
  s.Add("lie_image_width.oic", "lying_count", "camera 3 says 25 pixels wide, its PNG is 24",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraWidth, 25, CameraRecordAt(3));
               }),
        kCorrupt, "is 24x24, its camera 25x24");
  s.Add("lie_image_height.oic", "lying_count", "camera 1 says 33 pixels high, its JPEG is 32",
        Edited(jpeg_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraHeight, 33, CameraRecordAt(1));
               }),
        kCorrupt, "is 32x32, its camera 32x33");
  s.Add("lie_image_smaller_camera.oic", "lying_count",
        "camera 2 says 31 pixels high: its JPEG claims more pixels than that",
        Edited(jpeg_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraHeight, 31, CameraRecordAt(2));
               }),
        kCorrupt, "larger than its camera's 32x31");
  s.Add(
      "lie_colour_bytes.oic", "lying_count", "image 0's colour_bytes claims 2^31 bytes",
      Edited(png_chunks,
             [](std::vector<Chunk>& c) { Put(Payload(c, kChunkImage, 0), kImageColourBytes, 0x80000000u); }),
      kTruncated, "colour stream of 2147483648 bytes");
  s.Add("lie_camera_index.oic", "lying_count", "IMAG chunk 2 names camera 3",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkImage, 2), kImageCameraIndex, 3); }),
        kCorrupt, "camera index 3, expected 2");
  s.Add("lie_tbvo_voxel_count.oic", "lying_count", "the TBVO chunk counts one voxel more than the BVO",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 auto& p = Payload(c, kChunkTbvo);
                 Put(p, kTbvoVoxelCount, Get(p, kTbvoVoxelCount) + 1);
               }),
        kCorrupt, "voxels, the BVO has");
}

// Giant sizes.
void AddGiantSizes(MalformedSuite& s) {
  const auto& afx_chunks = s.bases.afx_chunks;
  const auto& png_chunks = s.bases.png_chunks;
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  s.Add("giant_resolution.oic", "giant", "octreeResolution 65537 (depth 17)",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderResolution, 65537); }),
        kCorrupt, "octreeResolution 65537 is outside [1, 65536]");
  s.Add("giant_resolution_max.oic", "giant", "octreeResolution 2^32 - 1",
        Edited(afx_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderResolution, 0xFFFFFFFFu); }),
        kCorrupt, "octreeResolution 4294967295");
  s.Add(
      "zero_resolution.oic", "giant", "octreeResolution 0",
      Edited(afx_chunks, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderResolution, 0); }),
      kCorrupt, "octreeResolution 0 is outside");
  s.Add("giant_image_count.oic", "giant", "the header claims 1,000,000 reference images",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderImageCount, 1000000); }),
        kLimit, "1000000 reference images exceed the limit of 4096");
  s.Add("giant_camera_image.oic", "giant", "camera 0 claims a 65536 x 65536 image (2^32 pixels)",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkCameras), kCameraWidth, 65536, CameraRecordAt(0));
                 Put(Payload(c, kChunkCameras), kCameraHeight, 65536, CameraRecordAt(0));
               }),
        kLimit, "exceeds the limit of 67108864 pixels");
  {
    // 16 cameras of 8192 x 8192, each within the pixel limit, together 4 GiB of RGBA: refused before any
    // image is decoded (the 16 IMAG chunks are 12-byte stubs).
    std::vector<Chunk> c = {{kChunkHeader, Payload(afx_chunks, kChunkHeader)}};
    Put(c[0].payload, kHeaderImageCount, 16);
    std::vector<Camera> cameras(16, OrthoFace(4, {0, 0, 0}, 1.0, 8192, 8192));
    c.push_back({kChunkCameras, EncodeCamerasChunk(cameras)});
    c.push_back({kChunkBvo, Payload(afx_chunks, kChunkBvo)});
    for (uint32_t i = 0; i < 16; ++i) {
      c.push_back({kChunkImage, ImagePayload(i, ImageCodec::kPng, AlphaMode::kOpaque, {}, {})});
    }
    c.push_back({kChunkEnd, {}});
    s.Add("giant_images_memory.oic", "giant",
          "16 images of 8192 x 8192: 4 GiB of pixels, over the memory limit", Assemble(c), kLimit,
          "exceed the memory limit of 4294967296 bytes");
  }
  s.Add("giant_png_dimensions.oic", "giant",
        "image 0's PNG header claims 8192 x 8192 for a 24 x 24 camera (PNG CRC fixed)",
        ColourEdited(png_chunks, 0,
                     [](std::vector<uint8_t>& colour) {
                       const size_t ihdr = PngChunkData(colour, "IHDR");
                       PutBe32(colour, ihdr, 8192);      // width
                       PutBe32(colour, ihdr + 4, 8192);  // height
                       const uint32_t crc = Crc32(std::span<const uint8_t>(colour).subspan(ihdr - 4, 17));
                       PutBe32(colour, ihdr + 13, crc);
                     }),
        kCorrupt, "larger than its camera's 24x24");
  s.Add("giant_jpeg_dimensions.oic", "giant",
        "image 3's JPEG frame header claims 60000 x 60000 for a 32 x 32 camera",
        ColourEdited(jpeg_chunks, 3,
                     [](std::vector<uint8_t>& colour) {
                       const size_t sof = JpegMarker(colour, 0xC0);
                       for (size_t k : {sof + 5, sof + 7}) {  // height, width: 60000, big endian
                         colour[k] = 0xEA;
                         colour[k + 1] = 0x60;
                       }
                     }),
        kCorrupt, "larger than its camera's 32x32");
}

// Versions and profiles.
void AddVersions(MalformedSuite& s) {
  const auto& afx_chunks = s.bases.afx_chunks;
  const auto& png_chunks = s.bases.png_chunks;
  s.Add("version_major_0.oic", "version", "format version 0.0",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkHeader), kHeaderVersionMajor, 0); }),
        kUnsupported, "format version 0.0");
  s.Add("version_major_2_short_header.oic", "version",
        "format version 2.0 with a 6-byte header: the version is judged first",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 auto& p = Payload(c, kChunkHeader);
                 Put(p, kHeaderVersionMajor, 2);
                 p.resize(6);
               }),
        kUnsupported, "format version 2");
  s.Add(
      "unknown_profile.oic", "version", "coding profile 3 (the first one no version defines)",
      Edited(afx_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkHeader)[kHeaderProfile.offset] = 3; }),
      kUnsupported, "unknown coding profile 3");
  s.Add("unknown_image_codec.oic", "version", "image 1's colour codec 7",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkImage, 1)[kImageCodec.offset] = 7; }),
        kUnsupported, "unknown image codec 7");
  s.Add("unknown_alpha_mode.oic", "version", "image 1's alpha mode 9",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Payload(c, kChunkImage, 1)[kImageAlphaMode.offset] = 9; }),
        kUnsupported, "unknown alpha mode 9");
  s.Add("imag_reserved_nonzero.oic", "version", "image 1's reserved field 1",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) { Payload(c, kChunkImage, 1)[kImageReserved.offset] = 1; }),
        kUnsupported, "reserved field 1, not 0");
  s.Add("header_longer_same_minor.oic", "version", "a 52-byte OHDR in a version 1.0 stream",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 for (int i = 0; i < 4; ++i) Payload(c, kChunkHeader).push_back(0);
               }),
        kCorrupt, "OHDR has 4 trailing bytes");
}

// Trailing bytes.
void AddTrailingBytes(MalformedSuite& s) {
  const auto& png_chunks = s.bases.png_chunks;
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  const auto& empty_chunks = s.bases.empty_chunks;
  s.Add("trailing_oend_payload.oic", "trailing", "an OEND chunk with a one-byte payload",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkEnd).push_back(0); }), kCorrupt,
        "'OEND' at byte offset");
  s.Add("trailing_cams_bytes.oic", "trailing", "a byte after the 6 camera records",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkCameras).push_back(0); }), kCorrupt,
        "bytes for 6 cameras");
  s.Add("trailing_after_colour_stream.oic", "trailing",
        "3 bytes after image 5's PNG, outside colour_bytes (alpha mode 1)",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 for (int i = 0; i < 3; ++i) Payload(c, kChunkImage, 5).push_back(7);
               }),
        kCorrupt, "3 bytes after the colour stream");
  s.Add("trailing_after_png_iend.oic", "trailing", "3 bytes after image 5's PNG IEND, inside colour_bytes",
        ColourEdited(png_chunks, 5,
                     [](std::vector<uint8_t>& colour) {
                       colour.insert(colour.end(), {1, 2, 3});
                     }),
        kCorrupt, "PNG: 3 bytes after the IEND chunk");
  s.Add("trailing_after_jpeg_eoi.oic", "trailing", "2 bytes after image 0's JPEG EOI, inside colour_bytes",
        ColourEdited(jpeg_chunks, 0,
                     [](std::vector<uint8_t>& colour) {
                       colour.insert(colour.end(), {0x12, 0x34});
                     }),
        kCorrupt, "JPEG: 2 bytes follow the EOI marker");
  s.Add("trailing_after_jpeg_eoi_ending_in_eoi.oic", "trailing",
        "3 bytes after image 1's JPEG EOI, inside colour_bytes, the last two another EOI (FF D9)",
        ColourEdited(jpeg_chunks, 1,
                     [](std::vector<uint8_t>& colour) {
                       colour.insert(colour.end(), {0x00, 0xFF, 0xD9});
                     }),
        kCorrupt, "JPEG: 3 bytes follow the EOI marker");
  s.Add("trailing_tbvo_byte.oic", "trailing", "a byte after the TBVO range-coded stream",
        Edited(png_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkTbvo).push_back(0x5A); }), kCorrupt,
        "TBVO: range-coded stream: 1 trailing bytes");
  s.Add("trailing_tbvo_empty_octree.oic", "trailing",
        "an empty octree's TBVO with the 4 bytes of a flushed range coder (its stream is empty)",
        Edited(empty_chunks,
               [](std::vector<Chunk>& c) {
                 c.insert(c.begin() + static_cast<std::ptrdiff_t>(Locate(c, kChunkEnd)),
                          Chunk{kChunkTbvo, std::vector<uint8_t>(kTbvoChunkHeaderSize + 4, 0)});
               }),
        kCorrupt, "TBVO: 4 bytes for an empty octree");
}

// Colour streams outside the forms docs/bitstream.md §5 allows.
Status AddImageForms(MalformedSuite& s) {
  const auto& jpeg_chunks = s.bases.jpeg_chunks;
  const auto& opaque_chunks = s.bases.opaque_chunks;
  {
    OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> cmyk, CmykJpeg(32, 32));
    s.Add("jpeg_cmyk.oic", "image_forms",
          "image 0's colour stream a 32 x 32 CMYK JPEG (its alpha plane kept)",
          ColourEdited(jpeg_chunks, 0, [&cmyk](std::vector<uint8_t>& colour) { colour = cmyk; }), kCorrupt,
          "colour: JPEG: a CMYK or YCCK image");
  }
  s.Add(
      "png_trns_in_opaque_image.oic", "image_forms",
      "image 0's RGB PNG (alpha mode 0) gains a tRNS chunk: it decodes to RGBA, which mode 0 does not allow",
      ColourEdited(opaque_chunks, 0,
                   [](std::vector<uint8_t>& colour) {
                     colour = WithPngChunk(colour, "tRNS", {0, 24, 0, 32, 0, 48}, false);
                   }),
      kCorrupt, "the colour stream has 4 channels, alpha mode 0");
  return Status::Ok();
}

// Missing and duplicate chunks.
void AddChunkOrder(MalformedSuite& s) {
  const auto& png = s.bases.png;
  const auto& afx_chunks = s.bases.afx_chunks;
  const auto& png_chunks = s.bases.png_chunks;
  auto drop = [](uint32_t type, int ordinal = 0) {
    return [type, ordinal](std::vector<Chunk>& c) {
      c.erase(c.begin() + static_cast<std::ptrdiff_t>(Locate(c, type, ordinal)));
    };
  };
  auto twice = [](uint32_t type) {
    return [type](std::vector<Chunk>& c) {
      const size_t i = Locate(c, type);
      c.insert(c.begin() + static_cast<std::ptrdiff_t>(i) + 1, c[i]);
    };
  };
  s.Add("missing_ohdr.oic", "chunks", "no OHDR chunk: BVO first", Edited(afx_chunks, drop(kChunkHeader)),
        kCorrupt, "the first chunk must be OHDR");
  s.Add("duplicate_ohdr.oic", "chunks", "OHDR twice", Edited(afx_chunks, twice(kChunkHeader)), kCorrupt,
        "OHDR appears twice");
  s.Add("missing_bvo.oic", "chunks", "no BVO chunk", Edited(png_chunks, drop(kChunkBvo)), kCorrupt,
        "no 'BVO ' chunk");
  s.Add("duplicate_bvo.oic", "chunks", "BVO twice", Edited(afx_chunks, twice(kChunkBvo)), kCorrupt,
        "appears twice");
  s.Add("missing_cams.oic", "chunks", "6 images without a CAMS chunk",
        Edited(png_chunks, drop(kChunkCameras)), kCorrupt, "no 'CAMS' chunk");
  s.Add("duplicate_cams.oic", "chunks", "CAMS twice", Edited(png_chunks, twice(kChunkCameras)), kCorrupt,
        "appears twice");
  s.Add("duplicate_tbvo.oic", "chunks", "TBVO twice", Edited(png_chunks, twice(kChunkTbvo)), kCorrupt,
        "appears twice");
  s.Add("missing_image.oic", "chunks", "the last of 6 IMAG chunks missing",
        Edited(png_chunks, drop(kChunkImage, 5)), kCorrupt, "5 'IMAG' chunks, the header says 6");
  const uint8_t junk[] = {0, 0, 0, 0, 'j', 'u', 'n', 'k', 1, 2, 3, 4};
  s.Add("missing_oend_then_garbage.oic", "chunks",
        "OEND replaced by 12 bytes of a chunk of unknown type whose CRC is wrong",
        Appended(Cut(png, png.size() - kChunkOverhead), junk), kCorrupt, "'junk' at byte offset");
  s.Add("tbvo_without_images.oic", "chunks", "a TBVO chunk in a geometry-only stream",
        Edited(afx_chunks,
               [&](std::vector<Chunk>& c) {
                 c.insert(c.begin() + static_cast<std::ptrdiff_t>(Locate(c, kChunkEnd)),
                          Chunk{kChunkTbvo, Payload(png_chunks, kChunkTbvo)});
               }),
        kCorrupt, "a 'TBVO' chunk in a file without reference images");
  // Voxel views (VOXV): at most once, only with images, exactly its one byte.
  auto with_voxel_views = [](std::vector<uint8_t> payload, int copies) {
    return [payload, copies](std::vector<Chunk>& c) {
      for (int k = 0; k < copies; ++k)
        c.insert(c.begin() + static_cast<std::ptrdiff_t>(Locate(c, kChunkBvo)),
                 Chunk{kChunkVoxelViews, payload});
    };
  };
  s.Add("duplicate_voxv.oic", "chunks", "VOXV twice", Edited(png_chunks, with_voxel_views({1}, 2)), kCorrupt,
        "'VOXV' at byte offset");
  s.Add("voxv_without_images.oic", "chunks", "a VOXV chunk in a geometry-only stream",
        Edited(afx_chunks, with_voxel_views({1}, 1)), kCorrupt,
        "a 'VOXV' chunk in a file without reference images");
  s.Add("voxv_long.oic", "chunks", "a VOXV chunk of 2 bytes (its rule is 1 byte)",
        Edited(png_chunks, with_voxel_views({1, 0}, 1)), kCorrupt, "VOXV chunk");
  s.Add("voxv_empty.oic", "chunks", "an empty VOXV chunk", Edited(png_chunks, with_voxel_views({}, 1)),
        kTruncated, "VOXV chunk");
  s.Add("cams_without_images.oic", "chunks", "the header says 0 images; CAMS and the rest are there",
        Edited(png_chunks,
               [](std::vector<Chunk>& c) {
                 Put(Payload(c, kChunkHeader), kHeaderImageCount, 0);
                 c.erase(std::remove_if(
                             c.begin(), c.end(),
                             [](const Chunk& k) { return k.type == kChunkImage || k.type == kChunkTbvo; }),
                         c.end());
               }),
        kCorrupt, "a 'CAMS' chunk in a file of 0 reference images");
}

// Bombs: small files that claim (or would expand to) enormous octrees. Each must fail fast, in bounded
// memory. Their header is torus_r64_afx's with R = 65536 and the profile given.
std::vector<uint8_t> DeepHeader(const MalformedSuite& s, Profile profile) {
  std::vector<uint8_t> h = Payload(s.bases.afx_chunks, kChunkHeader);
  Put(h, kHeaderResolution, 65536);
  h[kHeaderProfile.offset] = static_cast<uint8_t>(profile);
  return h;
}

// Bombs by their counts alone: a byte or four of node data under counts beyond the limits.
void AddClaimBombs(MalformedSuite& s) {
  const uint64_t full_depth16_nodes = [] {
    uint64_t n = 0;
    for (int k = 0; k < 16; ++k) n += uint64_t{1} << (3 * k);
    return n;
  }();
  const std::vector<uint8_t> one_ff = {0xFF};
  s.Add("bomb_full_depth16_claim.oic", "bomb",
        "R = 65536 raw: the counts of a full depth-16 octree (4.1e13 nodes, 2^48 voxels), one node byte",
        Assemble({{kChunkHeader, DeepHeader(s, Profile::kRaw)},
                  {kChunkBvo, AssembleBvoChunk(full_depth16_nodes, uint64_t{1} << 48, one_ff)},
                  {kChunkEnd, {}}}),
        kLimit, "nodes exceed the limit of 268435456");
  s.Add("bomb_billions_of_voxels.oic", "bomb",
        "R = 65536 afx: 2^20 nodes said to hold 2^33 voxels, a 4-byte stream",
        Assemble(
            {{kChunkHeader, DeepHeader(s, Profile::kAfx)},
             {kChunkBvo, AssembleBvoChunk(uint64_t{1} << 20, uint64_t{1} << 33, std::vector<uint8_t>(4, 0))},
             {kChunkEnd, {}}}),
        kLimit, "voxels exceed the limit of 1073741824");
  s.Add("bomb_memory_budget.oic", "bomb",
        "R = 65536 raw: 2^28 nodes and 2^28 voxels, 4.5 GiB to expand, 1 byte given",
        Assemble({{kChunkHeader, DeepHeader(s, Profile::kRaw)},
                  {kChunkBvo, AssembleBvoChunk(uint64_t{1} << 28, uint64_t{1} << 28, one_ff)},
                  {kChunkEnd, {}}}),
        kLimit, "exceed the memory limit");
  s.Add("bomb_afx_tiny_payload.oic", "bomb", "R = 65536 afx: 2^27 nodes in a 4-byte range-coded stream",
        Assemble(
            {{kChunkHeader, DeepHeader(s, Profile::kAfx)},
             {kChunkBvo, AssembleBvoChunk(uint64_t{1} << 27, uint64_t{1} << 24, std::vector<uint8_t>(4, 0))},
             {kChunkEnd, {}}}),
        kTruncated, "cannot be coded in 4 bytes");
}

// Bombs of real node data whose levels outgrow the voxel count declared.
void AddOutgrowingBombs(MalformedSuite& s) {
  {
    // A real afx stream of 2^22 0xFF node bytes (a full octree through level 7 and into level 8), which the
    // counts call a whole depth-16 octree of 2^22 nodes and 2^18 voxels: at the boundary of level 7, whose
    // 2^21 nodes outgrow the 2^18 voxels, the decoder stops, after the 299,593 symbols of levels 0 to 6.
    const std::vector<uint8_t> ff(uint64_t{1} << 22, 0xFF);
    const std::vector<uint8_t> stream = EncodeAfxBvo(ff, 16);
    s.Add("bomb_afx_full_tree.oic", "bomb",
          "R = 65536 afx: a range-coded full octree of 2^22 0xFF node bytes claimed to be all the nodes of a "
          "depth-16 tree",
          Assemble({{kChunkHeader, DeepHeader(s, Profile::kAfx)},
                    {kChunkBvo, AssembleBvoChunk(ff.size(), uint64_t{1} << 18, stream)},
                    {kChunkEnd, {}}}),
          kCorrupt, "afx BVO: level 7 has 2097152 nodes, more than the 262144 voxels the stream declares");
  }
  {
    // A raw full octree through level 4 (4681 node bytes of 0xFF, 4096 nodes at level 5) claiming only 586
    // voxels: the level that outgrows the voxel count is refused before the next is looked at.
    const std::vector<uint8_t> ff(1 + 8 + 64 + 512 + 4096, 0xFF);
    s.Add("bomb_raw_levels_outgrow_voxels.oic", "bomb",
          "R = 65536 raw: 4681 node bytes of 0xFF whose levels outgrow the 586 voxels declared",
          Assemble({{kChunkHeader, DeepHeader(s, Profile::kRaw)},
                    {kChunkBvo, AssembleBvoChunk(ff.size(), 586, ff)},
                    {kChunkEnd, {}}}),
          kCorrupt, "more than the 586 voxels the stream declares");
  }
  {
    // R = 16 afx: a real stream of 73 0xFF node bytes (full through level 2) under the counts of a full
    // depth-4 tree with 147 voxels. Level 3's 512 nodes outgrow them at its boundary: corrupt, before the
    // decoder would run out of bytes in level 3 (which a check at the end reports as truncated).
    std::vector<uint8_t> header = Payload(s.bases.afx_chunks, kChunkHeader);
    Put(header, kHeaderResolution, 16);
    const std::vector<uint8_t> ff(1 + 8 + 64, 0xFF);
    s.Add("lie_afx_levels_outgrow_voxels.oic", "lying_count",
          "R = 16 afx: 73 coded node bytes of 0xFF under the counts of a full depth-4 tree (585 nodes) with "
          "147 voxels",
          Assemble({{kChunkHeader, header},
                    {kChunkBvo, AssembleBvoChunk(1 + 8 + 64 + 512, 147, EncodeAfxBvo(ff, 3))},
                    {kChunkEnd, {}}}),
          kCorrupt, "afx BVO: level 3 has 512 nodes, more than the 147 voxels the stream declares");
  }
}

// ---- AV1 colour streams (oic's colour_codec 3) ----

// Where the first OBU of `type` starts in an AV1 colour stream (AV1 5.3: a header byte, an extension byte
// when its flag is set, then the payload size as leb128); the definitions only ask for OBUs their streams
// have.
size_t Av1ObuAt(const std::vector<uint8_t>& stream, int type) {
  for (size_t at = 0; at < stream.size();) {
    const uint8_t header = stream[at];
    if (((header >> 3) & 15) == type) return at;
    size_t p = at + 1 + ((header >> 2) & 1);
    uint64_t size = 0;
    for (int shift = 0; p < stream.size(); shift += 7) {
      size |= uint64_t{stream[p] & 0x7Fu} << shift;
      if ((stream[p++] & 0x80) == 0) break;
    }
    at = p + size;
  }
  std::fprintf(stderr, "conformance definitions: no OBU of type %d in an AV1 stream\n", type);
  std::abort();
}
constexpr int kObuSequenceHeader = 1, kObuFrame = 6;

// The AV1 faults' base, a few hundred bytes: tiny_r2_raw's octree with one image, the first view of
// voxel_views_r16_layers_av1 (its 9 x 9 camera and its 71-byte AV1 colour stream).
std::vector<Chunk> OneAv1View(const MalformedBases& b) {
  const std::vector<uint8_t>& cameras = Payload(b.av1_chunks, kChunkCameras);
  std::vector<uint8_t> one(cameras.begin(), cameras.begin() + static_cast<std::ptrdiff_t>(CameraRecordAt(1)));
  Put(one, kCamerasCount, 1);
  std::vector<Chunk> c = {{kChunkHeader, Payload(b.tiny_chunks, kChunkHeader)},
                          {kChunkCameras, std::move(one)},
                          {kChunkBvo, Payload(b.tiny_chunks, kChunkBvo)},
                          {kChunkImage, Payload(b.av1_chunks, kChunkImage, 0)},
                          {kChunkEnd, {}}};
  Put(c[0].payload, kHeaderImageCount, 1);
  return c;
}

void AddAv1Faults(MalformedSuite& s) {
  const std::vector<Chunk> view = OneAv1View(s.bases);
  auto colour = [&view](const std::function<void(std::vector<uint8_t>&)>& edit) {
    return ColourEdited(view, 0, edit);
  };
  auto camera = [&view](FieldPlace field, uint64_t value) {
    return Edited(view, [field, value](std::vector<Chunk>& c) {
      Put(Payload(c, kChunkCameras), field, value, CameraRecordAt(0));
    });
  };
  s.Add("truncated_av1_empty_stream.oic", "truncation", "an AV1 image whose colour stream is empty",
        colour([](std::vector<uint8_t>& c) { c.clear(); }), kTruncated, "colour: AV1: empty stream");
  s.Add("truncated_av1_sequence_header_only.oic", "truncation",
        "an AV1 colour stream cut after its sequence header OBU: no frame",
        colour([](std::vector<uint8_t>& c) { c.resize(Av1ObuAt(c, kObuFrame)); }), kTruncated,
        "colour: AV1: the stream ends before a whole frame");
  // The OBU framing check finds the frame OBU running past the end (docs/bitstream.md §5, AV1).
  s.Add("truncated_av1_in_frame.oic", "truncation",
        "an AV1 colour stream cut in the middle of its frame OBU (colour_bytes follows the cut)",
        colour([](std::vector<uint8_t>& c) { c.resize((Av1ObuAt(c, kObuFrame) + c.size()) / 2); }),
        kTruncated, "colour: AV1: OBU at byte 13 (type 6) holds 56 bytes, 27 are left");
  s.Add("av1_garbage.oic", "image_forms", "an AV1 image whose colour stream is 24 bytes of garbage",
        colour([](std::vector<uint8_t>& c) {
          c.resize(24);
          for (size_t i = 0; i < c.size(); ++i) c[i] = static_cast<uint8_t>(i * 37 + 0x8B);
        }),
        kCorrupt, "colour: AV1: OBU at byte 0: forbidden bit set");
  s.Add("av1_no_sequence_header.oic", "image_forms",
        "an AV1 colour stream without its sequence header OBU: a temporal delimiter and a frame",
        colour([](std::vector<uint8_t>& c) {
          const auto at = c.begin() + static_cast<std::ptrdiff_t>(Av1ObuAt(c, kObuSequenceHeader));
          c.erase(at, c.begin() + static_cast<std::ptrdiff_t>(Av1ObuAt(c, kObuFrame)));
        }),
        kCorrupt, "colour: AV1: no sequence header");
  s.Add("av1_two_frames.oic", "image_forms", "an AV1 colour stream of two temporal units, each a whole frame",
        colour([](std::vector<uint8_t>& c) {
          const std::vector<uint8_t> once = c;
          c.insert(c.end(), once.begin(), once.end());
        }),
        kCorrupt, "colour: AV1: a second temporal unit at byte 71");
  s.Add("av1_two_frames_one_unit.oic", "image_forms",
        "an AV1 colour stream of one temporal unit holding two whole frames (the second without its temporal "
        "delimiter)",
        colour([](std::vector<uint8_t>& c) {
          const std::vector<uint8_t> once = c;
          c.insert(c.end(), once.begin() + static_cast<std::ptrdiff_t>(Av1ObuAt(once, kObuSequenceHeader)),
                   once.end());
        }),
        kCorrupt, "colour: AV1: more than one frame");
  s.Add("av1_alpha_in_colour.oic", "image_forms",
        "an AV1 image with alpha mode 1 (alpha in the colour stream)",
        Edited(view, [](std::vector<Chunk>& c) { Put(Payload(c, kChunkImage), kImageAlphaMode, 1); }),
        kCorrupt, "alpha inside an AV1 colour stream");
  s.Add("lie_av1_camera_wider.oic", "lying_count", "the camera says 10 pixels wide, its AV1 frame is 9",
        camera(kCameraWidth, 10), kCorrupt, "colour is 9x9, its camera 10x9");
  s.Add("lie_av1_camera_lower.oic", "lying_count",
        "the camera says 8 pixels high: the AV1 sequence header allows more than that",
        camera(kCameraHeight, 8), kCorrupt, "larger than its camera's 9x8");
}

// Not an .oic file at all (added after the bombs).
void AddTextFile(MalformedSuite& s) {
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  s.Add("short_not_magic.oic", "magic", "a 5-byte text file: not an .oic file, and no prefix of one", text,
        kCorrupt, "bad magic");
}

// The first file from `candidates` (an edit of `chunks` per index, the CRCs right) that this decoder refuses
// with `code` and a message holding `fragment`. How the cm decoder notices a given flip or garbage depends
// on its model, so the definitions look for one that shows the fault they mean, and a change of the model
// only moves them (make_conformance --out writes them again). None found is a bug in the definitions.
std::vector<uint8_t> FirstRefused(const std::vector<Chunk>& chunks, size_t candidates,
                                  const std::function<void(size_t, std::vector<Chunk>&)>& edit,
                                  StatusCode code, const std::string& fragment) {
  for (size_t i = 0; i < candidates; ++i) {
    std::vector<uint8_t> file = Edited(chunks, [&](std::vector<Chunk>& c) { edit(i, c); });
    const auto decoded = DecodeOctreeImage(file);
    if (!decoded.ok() && decoded.status().code() == code &&
        decoded.status().message().find(fragment) != std::string::npos) {
      return file;
    }
  }
  std::fprintf(stderr, "conformance definitions: no candidate is refused as %s with '%s'\n", ExpectName(code),
               fragment.c_str());
  std::abort();
}

// The cm profile (added with it): its payload cut, lengthened, flipped, replaced and lied about, CRC right,
// so that the cm decoder itself (decoder/cm_bvo_decoder.h) must notice. Made from torus_r64_cm, full_r16_cm
// and empty_r256_cm. The messages hold nothing the model decides (no coded sizes), so the entries stay right
// when the model changes and only the files are written again.
void AddCmFaults(MalformedSuite& s) {
  const auto& cm_chunks = s.bases.cm_chunks;
  auto cm_payload = [&cm_chunks](const std::function<void(std::vector<uint8_t>&)>& edit) {
    return Edited(cm_chunks, [&edit](std::vector<Chunk>& c) { edit(Payload(c, kChunkBvo)); });
  };
  const size_t cm_bytes = Payload(cm_chunks, kChunkBvo).size() - kBvoData;
  const std::string in_cm = "BVO chunk (cm) at byte offset 92: ";
  s.Add("bad_cm_short.oic", "truncation", "the cm stream one byte short inside a valid chunk",
        cm_payload([](std::vector<uint8_t>& p) { p.pop_back(); }), kTruncated,
        in_cm + "arithmetic-coded stream of");
  s.Add("truncated_in_cm_payload.oic", "truncation",
        "the cm stream cut to half its bytes inside a valid chunk: the decoder runs out mid-octree",
        cm_payload([cm_bytes](std::vector<uint8_t>& p) { p.resize(kBvoData + cm_bytes / 2); }), kTruncated,
        in_cm + "arithmetic-coded stream of");
  s.Add("truncated_cm_no_payload.oic", "truncation",
        "torus_r64_cm's counts with no coded bytes at all: more nodes than 0 bytes can code",
        cm_payload([](std::vector<uint8_t>& p) { p.resize(kBvoData); }), kTruncated,
        in_cm + "cm BVO: 3585 nodes cannot be coded in 0 bytes");
  s.Add("truncated_cm_empty_octree.oic", "truncation",
        "an empty octree's cm stream of 3 bytes, one short of a flushed coder's 4",
        Edited(s.bases.empty_cm_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo).pop_back(); }),
        kTruncated, in_cm + "arithmetic-coded stream of 3 bytes ended 1 bytes early");
  s.Add("bad_cm_long.oic", "trailing", "the cm stream with one byte too many inside a valid chunk",
        cm_payload([](std::vector<uint8_t>& p) { p.push_back(0x55); }), kCorrupt,
        in_cm + "arithmetic-coded stream: 1 trailing bytes after the");
  s.Add("trailing_cm_empty_octree.oic", "trailing",
        "an empty octree's cm stream of 5 bytes, one more than a flushed coder's 4",
        Edited(s.bases.empty_cm_chunks, [](std::vector<Chunk>& c) { Payload(c, kChunkBvo).push_back(0); }),
        kCorrupt, in_cm + "arithmetic-coded stream: 1 trailing bytes after the 4 bytes coded");
  // Flips: bit k of byte k / 8 counted from the middle of the stream (wrapping round), the first that does
  // what the entry says.
  auto cm_flip = [cm_bytes](size_t from) {
    return [cm_bytes, from](size_t k, std::vector<Chunk>& c) {
      uint8_t& byte = Payload(c, kChunkBvo)[kBvoData + (from + k / 8) % cm_bytes];
      byte = static_cast<uint8_t>(byte ^ (1u << (k % 8)));
    };
  };
  s.Add("flip_cm_runs_out.oic", "flipped_bits",
        "a flipped bit in the second half of the cm-coded node bytes: the decoder wants more bytes than the "
        "chunk has (reported as the early end it is), CRC recomputed",
        FirstRefused(cm_chunks, 8 * cm_bytes, cm_flip(cm_bytes / 2), kTruncated,
                     in_cm + "arithmetic-coded stream of"),
        kTruncated, in_cm + "arithmetic-coded stream of");
  s.Add("flip_cm_level_outgrows_nodes.oic", "flipped_bits",
        "a flipped bit in the cm-coded node bytes after which a level has more nodes than the node count "
        "leaves, CRC recomputed",
        FirstRefused(cm_chunks, 8 * cm_bytes, cm_flip(0), kCorrupt, "left of the 3585 the stream holds"),
        kCorrupt, "left of the 3585 the stream holds");
  s.Add("cm_garbage.oic", "flipped_bits",
        "torus_r64_cm's counts over as many bytes of garbage (xorshift32) as its cm stream has, CRC "
        "recomputed: a node structure the counts refuse",
        FirstRefused(
            cm_chunks, 64,
            [](size_t seed, std::vector<Chunk>& c) {
              std::vector<uint8_t>& p = Payload(c, kChunkBvo);
              uint32_t x = 0x2545F491u + static_cast<uint32_t>(seed);
              for (size_t i = kBvoData; i < p.size(); ++i) {
                x ^= x << 13, x ^= x >> 17, x ^= x << 5;
                p[i] = static_cast<uint8_t>(x >> 24);
              }
            },
            kCorrupt, in_cm + "cm BVO: "),
        kCorrupt, in_cm + "cm BVO: ");
  s.Add("lie_cm_node_count.oic", "lying_count", "the cm BVO claims one node more than it codes",
        cm_payload([](std::vector<uint8_t>& p) { Put(p, kBvoNodeCount, Get(p, kBvoNodeCount) + 1); }),
        kCorrupt, in_cm + "cm BVO: the levels hold 3585 nodes, the stream says 3586");
  s.Add("lie_cm_voxel_count.oic", "lying_count", "the cm BVO claims one voxel fewer than its node bytes mark",
        cm_payload([](std::vector<uint8_t>& p) { Put(p, kBvoVoxelCount, Get(p, kBvoVoxelCount) - 1); }),
        kCorrupt, "more than the 10951 voxels the stream declares");
  s.Add("lie_cm_levels_outgrow_voxels.oic", "lying_count",
        "R = 16 cm: the full cube's 585 nodes said to hold 147 voxels (the fewest the container allows): "
        "level 3's 512 nodes outgrow them at its boundary",
        Edited(s.bases.full_cm_chunks,
               [](std::vector<Chunk>& c) { Put(Payload(c, kChunkBvo), kBvoVoxelCount, 147); }),
        kCorrupt, in_cm + "cm BVO: level 3 has 512 nodes, more than the 147 voxels the stream declares");
  {
    // R = 2 (depth 1) holds at most the root: two nodes are more than the tree can have.
    std::vector<uint8_t> header = Payload(cm_chunks, kChunkHeader);
    Put(header, kHeaderResolution, 2);
    s.Add("lie_cm_more_nodes_than_depth.oic", "lying_count",
          "R = 2 cm: 2 nodes (a depth-1 octree has 1) and 8 voxels over a 4-byte stream",
          Assemble({{kChunkHeader, header},
                    {kChunkBvo, AssembleBvoChunk(2, 8, std::vector<uint8_t>(4, 0))},
                    {kChunkEnd, {}}}),
          kCorrupt, in_cm + "cm BVO: 2 nodes is more than an octree of depth 1 can have");
  }
  const uint64_t max_nodes = DecodeLimits{}.max_nodes;
  s.Add("bomb_cm_node_limit.oic", "bomb",
        "R = 65536 cm: one node more than the default node limit (2^28 + 1) and 2^28 voxels, a 4-byte stream",
        Assemble({{kChunkHeader, DeepHeader(s, Profile::kCm)},
                  {kChunkBvo, AssembleBvoChunk(max_nodes + 1, max_nodes, std::vector<uint8_t>(4, 0))},
                  {kChunkEnd, {}}}),
        kLimit, "268435457 nodes exceed the limit of 268435456");
  s.Add("bomb_cm_tiny_payload.oic", "bomb",
        "R = 65536 cm: 2^27 nodes and 2^24 voxels in a 4-byte stream: refused by the nodes-per-byte bound",
        Assemble(
            {{kChunkHeader, DeepHeader(s, Profile::kCm)},
             {kChunkBvo, AssembleBvoChunk(uint64_t{1} << 27, uint64_t{1} << 24, std::vector<uint8_t>(4, 0))},
             {kChunkEnd, {}}}),
        kTruncated, in_cm + "cm BVO: 134217728 nodes cannot be coded in 4 bytes");
}

}  // namespace

StatusOr<std::vector<MalformedStream>> DefineMalformedStreams(const std::vector<ValidStream>& valid) {
  OIC_ASSIGN_OR_RETURN(const MalformedBases bases, LoadBases(valid));
  MalformedSuite suite{bases, {}};
  AddFirstSuite(suite);
  AddTruncations(suite);
  AddCrcFlips(suite);
  AddAfxFlips(suite);
  OIC_RETURN_IF_ERROR(AddRawFlips(suite));
  AddCameraFlips(suite);
  AddImageAndTbvoFlips(suite);
  AddLyingCounts(suite);
  AddGiantSizes(suite);
  AddVersions(suite);
  AddTrailingBytes(suite);
  OIC_RETURN_IF_ERROR(AddImageForms(suite));
  AddChunkOrder(suite);
  AddClaimBombs(suite);
  AddOutgrowingBombs(suite);
  AddTextFile(suite);
  AddAv1Faults(suite);
  AddCmFaults(suite);
  return std::move(suite.streams);
}

// ---- Canonical forms ----

std::vector<uint8_t> CanonicalVoxels(std::span<const Voxel> voxels) {
  std::vector<uint8_t> out;
  out.reserve(12 * voxels.size());
  for (const Voxel& v : voxels) {
    for (uint32_t c : {v.x, v.y, v.z}) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(c >> (8 * i)));
    }
  }
  return out;
}

std::vector<uint8_t> CanonicalVoxelsFromXyz(std::span<const uint32_t> xyz) {
  std::vector<uint8_t> out;
  out.reserve(4 * xyz.size());
  for (uint32_t c : xyz) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(c >> (8 * i)));
  }
  return out;
}

std::string CanonicalFloat(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(value));
  return text;
}

std::string CanonicalCamerasJson(std::span<const Camera> cameras) {
  // Appends only: GCC 12 warns (-Wrestrict, wrongly) on const char* + std::string.
  std::string out = "[";
  auto number = [&out](const char* key, float value) {
    out += key;
    out += CanonicalFloat(value);
  };
  auto floats = [&out](const char* key, std::span<const float> values) {
    out += key;
    out += '[';
    for (size_t i = 0; i < values.size(); ++i) {
      if (i > 0) out += ',';
      out += CanonicalFloat(values[i]);
    }
    out += ']';
  };
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera& c = cameras[i];
    if (i > 0) out += ',';
    number("{\"farPlane\":", c.far_plane);
    floats(",\"fieldOfView\":", c.field_of_view);
    out += ",\"height\":";
    out += std::to_string(c.height);
    number(",\"nearPlane\":", c.near_plane);
    floats(",\"orientation\":", c.orientation);
    out += ",\"orthographic\":";
    out += c.orthographic ? "true" : "false";
    floats(",\"position\":", c.position);
    out += ",\"width\":";
    out += std::to_string(c.width);
    out += '}';
  }
  out += ']';
  return out;
}

const char* ExpectName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kTruncated:
      return "truncated";
    case StatusCode::kCorrupt:
      return "corrupt";
    case StatusCode::kLimitExceeded:
      return "limit_exceeded";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kIoError:
      return "io_error";
    case StatusCode::kOutOfMemory:
      return "out_of_memory";
    case StatusCode::kInternal:
      return "internal";
  }
  return "?";
}

std::string CodecName(ImageCodec codec) {
  std::string name = ImageCodecName(codec);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

const char* CStatusName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "OIC_OK";
    case StatusCode::kInvalidArgument:
      return "OIC_ERROR_INVALID_ARGUMENT";
    case StatusCode::kTruncated:
      return "OIC_ERROR_TRUNCATED";
    case StatusCode::kCorrupt:
      return "OIC_ERROR_CORRUPT";
    case StatusCode::kLimitExceeded:
      return "OIC_ERROR_LIMIT_EXCEEDED";
    case StatusCode::kUnsupported:
      return "OIC_ERROR_UNSUPPORTED";
    case StatusCode::kIoError:
      return "OIC_ERROR_IO";
    case StatusCode::kOutOfMemory:
      return "OIC_ERROR_OUT_OF_MEMORY";
    case StatusCode::kInternal:
      return "OIC_ERROR_INTERNAL";
  }
  return "?";
}

// ---- Manifests ----

namespace {

const char* AlphaModeName(uint8_t mode) {
  switch (static_cast<AlphaMode>(mode)) {
    case AlphaMode::kOpaque:
      return "opaque";
    case AlphaMode::kInColour:
      return "in_colour";
    case AlphaMode::kSeparatePng:
      return "separate_png";
  }
  return "?";
}

}  // namespace

StatusOr<std::vector<uint8_t>> DecodedVoxelColours(const OctreeImage& image) {
  const std::vector<Voxel> voxels = image.bvo.ToVoxels();
  OIC_ASSIGN_OR_RETURN(const std::vector<int32_t> chosen,
                       ChooseVoxelImages(image, image.bvo.depth(), voxels, image.bvo.mapping()));
  return ColourVoxels(image, image.bvo.depth(), voxels, image.bvo.mapping(), chosen);
}

StatusOr<json> DescribeValidStream(const ValidStream& stream) {
  auto decoded = DecodeOctreeImage(stream.bytes);
  if (!decoded.ok()) return decoded.status().WithContext(stream.name + ": ");
  OIC_ASSIGN_OR_RETURN(const Container container, ParseContainer(stream.bytes, {}));
  const OctreeImage& image = *decoded;
  const Bvo& bvo = image.bvo;
  json entry;
  entry["file"] = std::string(kValidDir) + "/" + stream.name;
  entry["exercises"] = stream.exercises;
  entry["producer"] = stream.producer;
  entry["bytes"] = stream.bytes.size();
  entry["file_sha256"] = Sha256Hex(stream.bytes);
  entry["version"] = StrCat(image.header.version_major, ".", image.header.version_minor);
  entry["profile"] = ProfileName(image.profile);
  entry["resolution"] = bvo.resolution();
  entry["depth"] = bvo.depth();
  entry["origin"] = bvo.mapping().origin;
  entry["scale"] = bvo.mapping().scale;
  entry["nodes"] = bvo.node_count();
  entry["voxels"] = bvo.voxel_count();
  entry["node_bytes_sha256"] = Sha256Hex(bvo.nodes());
  entry["voxels_sha256"] = Sha256Hex(CanonicalVoxels(bvo.ToVoxels()));
  int orthographic = 0;
  for (const Camera& c : image.cameras) orthographic += c.orthographic ? 1 : 0;
  entry["cameras"] = {{"count", image.cameras.size()},
                      {"orthographic", orthographic},
                      {"perspective", static_cast<int>(image.cameras.size()) - orthographic},
                      {"sha256", Sha256Hex(CanonicalCamerasJson(image.cameras))}};
  entry["images"] = json::array();
  const std::vector<const ChunkView*> chunks = container.FindAll(kChunkImage);
  for (size_t i = 0; i < image.images.size(); ++i) {
    const ReferenceImage& r = image.images[i];
    entry["images"].push_back({{"codec", CodecName(r.codec)},
                               {"alpha", AlphaModeName(chunks[i]->payload[kImageAlphaMode.offset])},
                               {"width", r.pixels.width},
                               {"height", r.pixels.height},
                               {"rgba_sha256", Sha256Hex(r.pixels.rgba)}});
  }
  entry["tbvo"] = !image.voxel_image_index.empty();
  if (!image.voxel_image_index.empty()) {
    entry["voxel_image_index_sha256"] = Sha256Hex(image.voxel_image_index);
  }
  if (image.voxel_views) {
    entry["voxel_views"] = true;
    OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> rgba, DecodedVoxelColours(image));
    entry["voxel_colours_sha256"] = Sha256Hex(rgba);
  }
  if (!stream.av1_encoder.empty()) entry["av1_encoder"] = stream.av1_encoder;
  return entry;
}

StatusOr<json> ValidManifest(const std::vector<ValidStream>& streams) {
  json manifest;
  manifest["description"] =
      "The valid conformance streams and what decoding each must give; canonical forms in "
      "docs/bitstream.md section 8";
  manifest["hash"] = "SHA-256, lower-case hex";
  manifest["streams"] = json::array();
  for (const ValidStream& s : streams) {
    OIC_ASSIGN_OR_RETURN(json entry, DescribeValidStream(s));
    manifest["streams"].push_back(std::move(entry));
  }
  return manifest;
}

json MalformedManifest(const std::vector<MalformedStream>& streams) {
  json manifest;
  manifest["description"] =
      "Malformed streams: each must be rejected, quickly and in bounded memory under the default limits, "
      "with the "
      "error code given; 'message' is a fragment of this decoder's message";
  manifest["streams"] = json::array();
  for (const MalformedStream& s : streams) {
    json entry = {{"file", s.name},
                  {"category", s.category},
                  {"breaks", s.breaks},
                  {"expect", ExpectName(s.expect)},
                  {"c_status", CStatusName(s.expect)},
                  {"message", s.message},
                  {"bytes", s.bytes.size()},
                  {"file_sha256", Sha256Hex(s.bytes)}};
    if (!s.known_issue.empty()) {
      entry["known_issue"] = s.known_issue;
      entry["currently"] = ExpectName(s.current);
      entry["currently_message"] = s.current_message;
    }
    manifest["streams"].push_back(std::move(entry));
  }
  return manifest;
}

std::string ManifestText(const json& manifest) { return manifest.dump(2) + "\n"; }

StatusOr<std::vector<SuiteFile>> BuildSuite(bool manifests) {
  OIC_ASSIGN_OR_RETURN(const std::vector<ValidStream> valid, DefineValidStreams());
  OIC_ASSIGN_OR_RETURN(const std::vector<MalformedStream> malformed, DefineMalformedStreams(valid));
  std::vector<SuiteFile> files;
  for (const ValidStream& s : valid) files.push_back({std::string(kValidDir) + "/" + s.name, s.bytes});
  for (const MalformedStream& s : malformed) {
    files.push_back({std::string(kMalformedDir) + "/" + s.name, s.bytes});
  }
  OIC_ASSIGN_OR_RETURN(std::vector<uint8_t> golden, CmGoldenStream());
  files.push_back({kCmGoldenFile, std::move(golden)});
  if (!manifests) return files;
  OIC_ASSIGN_OR_RETURN(const json valid_manifest, ValidManifest(valid));
  const std::string valid_text = ManifestText(valid_manifest);
  const std::string malformed_text = ManifestText(MalformedManifest(malformed));
  files.push_back({kValidManifest, {valid_text.begin(), valid_text.end()}});
  files.push_back({kMalformedManifest, {malformed_text.begin(), malformed_text.end()}});
  return files;
}

namespace {

StatusOr<std::vector<uint8_t>> ReadExisting(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError("cannot read ", path.string());
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

Status WriteAtomically(const fs::path& path, std::span<const uint8_t> bytes) {
  // Appended piece by piece: GCC 12 -O3 warns (-Wrestrict, a false positive) on the chain of operator+.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  const fs::path temp = path.parent_path() / name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      return IoError("cannot write ", temp.string());
    }
  }
  std::error_code error;
  fs::rename(temp, path, error);
  if (error) {
    fs::remove(temp, error);
    return IoError("cannot rename ", temp.string(), " to ", path.string());
  }
  return Status::Ok();
}

}  // namespace

Status WriteSuite(const fs::path& bitstreams_dir, bool allow_changed_valid, std::string* log) {
  OIC_ASSIGN_OR_RETURN(const std::vector<SuiteFile> files, BuildSuite());
  // Refuse before writing anything, so a refused run changes nothing. The golden stream is frozen as the
  // valid streams are.
  for (const SuiteFile& f : files) {
    const fs::path path = bitstreams_dir / f.path;
    const bool frozen = f.path.rfind(std::string(kValidDir) + "/", 0) == 0 ||
                        f.path.rfind(std::string(kGoldenDir) + "/", 0) == 0;
    if (!frozen || !fs::exists(path) || allow_changed_valid) continue;
    OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> old, ReadExisting(path));
    if (old != f.bytes) {
      return InvalidArgument(
          path.string(),
          " exists with other bytes: valid streams and golden streams are frozen (they must keep "
          "decoding in every later version); pass --allow-changed-valid only for a deliberate "
          "format change");
    }
  }
  for (const SuiteFile& f : files) {
    const fs::path path = bitstreams_dir / f.path;
    std::error_code error;
    fs::create_directories(path.parent_path(), error);
    if (error) return IoError("cannot create ", path.parent_path().string());
    bool same = false;
    if (fs::exists(path)) {
      auto old = ReadExisting(path);
      same = old.ok() && *old == f.bytes;
    }
    if (!same) OIC_RETURN_IF_ERROR(WriteAtomically(path, f.bytes));
    if (log) *log += StrCat(same ? "unchanged " : "wrote     ", f.path, " (", f.bytes.size(), " bytes)\n");
  }
  // Streams the definitions no longer make: malformed ones go; a valid one goes only with
  // allow_changed_valid.
  std::set<fs::path> written;
  for (const SuiteFile& f : files) written.insert((bitstreams_dir / f.path).lexically_normal());
  for (const char* sub : {kValidDir, kMalformedDir}) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(bitstreams_dir / sub, error)) {
      const fs::path path = entry.path().lexically_normal();
      if (path.extension() != ".oic" || written.count(path)) continue;
      if (std::string(sub) == kValidDir && !allow_changed_valid) {
        return InvalidArgument(path.string(),
                               " is a valid stream the definitions no longer make: valid streams are "
                               "frozen; pass --allow-changed-valid only for a deliberate format change");
      }
      fs::remove(path, error);
      if (error) return IoError("cannot remove ", path.string());
      if (log) *log += StrCat("removed   ", sub, "/", path.filename().string(), "\n");
    }
  }
  return Status::Ok();
}

}  // namespace oic::conformance

#include "renderer/frame_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>

#include "decoder/parallel_for.h"
#include "renderer/band_renderer.h"
#include "renderer/frame_setup.h"
#include "renderer/lanes.h"

namespace oic {

using namespace render_internal;

namespace {

Status CheckOptions(const RenderOptions& o) {
  if (const Status camera = CheckCamera(o.camera); !camera.ok()) {
    return InvalidArgument("viewing camera: ", camera.message());
  }
  if (o.direction_kernel.a != 0 && !o.direction_kernel.valid()) {
    return InvalidArgument("direction kernel: a, b and c must be finite and > 0");
  }
  const Material& mat = o.material;
  for (double v : {mat.ambient, mat.diffuse, mat.specular, mat.shininess}) {
    if (!std::isfinite(v) || v < 0)
      return InvalidArgument("material: ambient, diffuse, specular and shininess must be finite and >= 0");
  }
  for (const Light& light : o.lights) {
    for (double v : light.vector) {
      if (!std::isfinite(v)) return InvalidArgument("light: the vector must be finite");
    }
    for (double v : light.colour) {
      if (!std::isfinite(v) || v < 0) return InvalidArgument("light: the colour must be finite and >= 0");
    }
    if (!light.point && Dot(light.vector, light.vector) == 0)
      return InvalidArgument("light: a directional light needs a non-zero direction");
  }
  for (double v : o.background) {
    if (!std::isfinite(v) || v < 0 || v > 1)
      return InvalidArgument("background: components must lie in [0, 1]");
  }
  if (!std::isfinite(o.lod_pixels) || o.lod_pixels < 0)
    return InvalidArgument("lod_pixels must be finite and >= 0");
  if (!std::isfinite(o.depth_tolerance) || o.depth_tolerance < 0)
    return InvalidArgument("depth_tolerance must be finite and >= 0");
  return Status::Ok();
}

}  // namespace

Kernel DefaultDirectionKernel(size_t camera_count) {
  // The cameras' typical angular spacing; the kernel halves (c = 2, a = 2: (b / (x^2 + b))^2 = 1/2) at about
  // a quarter of it, so the nearest camera dominates and its neighbours blend in between.
  const double n = static_cast<double>(std::max<size_t>(camera_count, 1));
  const double spacing = std::sqrt(4 * std::numbers::pi / n);
  const double half_width = 0.25 * spacing;
  return Kernel{2.0, half_width * half_width / (std::sqrt(2.0) - 1.0), 2.0};
}

namespace {

// Transparent: each pixel's composite over the background. Returns how many pixels the object covered.
uint64_t ResolveLayerBand(const FrameSetup& setup, const Band& band, std::span<LayerPixel> layers,
                          Frame& frame) {
  const auto& bg = setup.options.background;
  const size_t width = frame.width;
  uint64_t covered = 0;
  for (size_t p = band.y0 * width; p < band.y1 * width; ++p) {
    float* out = &frame.rgba[p * 4];
    LayerPixel& px = layers[p];
    frame.depth[p] = kInfinity;
    if (px.w > 0 || px.ca > 0) {
      ++covered;
      frame.depth[p] = px.z;
    }
    FlushLayer(px);
    // The composite (premultiplied) over the background (straight alpha).
    const double keep = 1.0 - px.ca;
    const double a = px.ca + bg[3] * keep;
    out[3] = static_cast<float>(a);
    if (a > 0) {
      out[0] = static_cast<float>((px.cr + bg[0] * bg[3] * keep) / a);
      out[1] = static_cast<float>((px.cg + bg[1] * bg[3] * keep) / a);
      out[2] = static_cast<float>((px.cb + bg[2] * bg[3] * keep) / a);
    } else {
      out[0] = out[1] = out[2] = 0;
    }
  }
  return covered;
}

// Unlit opaque pixels [first, last] of a row, four at a time while four remain: what ResolveSurfaceBand does
// pixel by pixel, to the same bits, in fewer instructions. `rgba` and `depth` are the frame
// row's. Returns the first pixel left.
int ResolveUnlitLanes(const SurfacePlanes& surface, size_t plane_row, int first, int last,
                      const std::array<float, 4>& bg, float* rgba, float* depth, uint64_t& covered) {
  const Lanes bg_r = Lanes{} + bg[0], bg_g = Lanes{} + bg[1], bg_b = Lanes{} + bg[2], bg_a = Lanes{} + bg[3];
  const Lanes one = Lanes{} + 1.0f, infinity = Lanes{} + kInfinity;
  int x = first;
  Mask drawn_lanes{};  // pixels drawn, by lane
  for (; x + kLanes - 1 <= last; x += kLanes) {
    const size_t q = plane_row + x;
    const Lanes w = LoadLanes(surface.w + q);
    const Mask drawn = (LoadLanes(surface.core + q) != 0) & (w > 0.0f);
    const Lanes z = LoadLanes(surface.z + q);
    StoreLanes(surface.z + q, infinity);
    StoreLanes(surface.core + q, Mask{});
    const Lanes inv = one / w;
    const Lanes r = Select(drawn, LoadLanes(surface.r + q) * inv, bg_r);
    const Lanes g = Select(drawn, LoadLanes(surface.g + q) * inv, bg_g);
    const Lanes b = Select(drawn, LoadLanes(surface.b + q) * inv, bg_b);
    const Lanes a = Select(drawn, one, bg_a);
    // Planes to RGBA pixels (a 4 x 4 transpose).
    const Lanes rg_low = __builtin_shufflevector(r, g, 0, 4, 1, 5),
                ba_low = __builtin_shufflevector(b, a, 0, 4, 1, 5);
    const Lanes rg_high = __builtin_shufflevector(r, g, 2, 6, 3, 7),
                ba_high = __builtin_shufflevector(b, a, 2, 6, 3, 7);
    float* out = rgba + static_cast<size_t>(x) * 4;
    StoreLanes(out, __builtin_shufflevector(rg_low, ba_low, 0, 1, 4, 5));
    StoreLanes(out + 4, __builtin_shufflevector(rg_low, ba_low, 2, 3, 6, 7));
    StoreLanes(out + 8, __builtin_shufflevector(rg_high, ba_high, 0, 1, 4, 5));
    StoreLanes(out + 12, __builtin_shufflevector(rg_high, ba_high, 2, 3, 6, 7));
    StoreLanes(depth + x, Select(drawn, z, infinity));
    drawn_lanes -= drawn;  // (true is -1)
  }
  for (int k = 0; k < kLanes; ++k) covered += static_cast<uint64_t>(drawn_lanes[k]);
  return x;
}

// Opaque: the pixels splats wrote resolve to their surface (Phong-shaded when lit) and are cleaned for the
// next frame; the rest of the band is background. Returns how many pixels the object covered.
uint64_t ResolveSurfaceBand(const FrameSetup& setup, const Band& band, const SurfacePlanes& surface,
                            const WrittenBox& written, Frame& frame) {
  const bool lit = setup.options.mode.lit;
  const std::array<float, 4> bg{
      static_cast<float>(setup.options.background[0]), static_cast<float>(setup.options.background[1]),
      static_cast<float>(setup.options.background[2]), static_cast<float>(setup.options.background[3])};
  const Lanes bg_lanes = {bg[0], bg[1], bg[2], bg[3]};
  const int width = static_cast<int>(frame.width);
  uint64_t covered = 0;
  for (int y = band.y0; y < band.y1; ++y) {
    const size_t row = static_cast<size_t>(y) * width, plane_row = static_cast<size_t>(y) * surface.stride;
    const auto background = [&](int x0, int x1) {
      float* const out = frame.rgba.data() + row * 4;
      for (int x = x0; x < x1; ++x) StoreLanes(out + static_cast<size_t>(x) * 4, bg_lanes);
      std::fill(frame.depth.begin() + static_cast<ptrdiff_t>(row + x0),
                frame.depth.begin() + static_cast<ptrdiff_t>(row + x1), kInfinity);
    };
    const bool row_written = y >= written.y0 && y <= written.y1;
    const int first = row_written ? written.x0 : width, last = row_written ? written.x1 : width - 1;
    background(0, first);
    int x = first;
    if (!lit)
      x = ResolveUnlitLanes(surface, plane_row, first, last, bg, &frame.rgba[row * 4], &frame.depth[row],
                            covered);
    for (; x <= last; ++x) {
      const size_t p = row + x, q = plane_row + x;
      float* out = &frame.rgba[p * 4];
      const float w = surface.w[q], z = surface.z[q];
      const bool core = surface.core[q] != 0;
      const Colour sum{surface.r[q], surface.g[q], surface.b[q], 1.0f};
      // Clean for the next frame: a clean pixel's sums are never read (the first splat replaces them).
      surface.z[q] = kInfinity;
      surface.core[q] = 0;
      if (!core || !(w > 0)) {
        background(x, x + 1);
        continue;
      }
      ++covered;
      frame.depth[p] = z;
      const float inv = 1.0f / w;
      Colour colour{sum.r * inv, sum.g * inv, sum.b * inv, 1.0f};
      if (lit) {
        const Vec3 position = setup.camera.Unproject({x + 0.5, y + 0.5, z});
        const Vec3 v = setup.camera.DirectionToCamera(position);
        Vec3 n = Normalized({surface.nx[q], surface.ny[q], surface.nz[q]});
        if (Dot(n, n) == 0) n = v;
        colour = setup.Shade(colour, n, position, v);
      }
      out[0] = colour.r;
      out[1] = colour.g;
      out[2] = colour.b;
      out[3] = 1.0f;
    }
    background(last + 1, width);
  }
  return covered;
}

}  // namespace

// Between frames the surface buffer is clean (each band cleans what it wrote as it resolves it), so an opaque
// frame needs no clearing pass.
struct FrameRenderer::Buffers {
  size_t stride = 0;
  std::vector<float> r, g, b, w, z, nx, ny, nz;
  std::vector<int32_t> core;
  std::vector<LayerPixel> layers;

  // Keeps what is there (clean) when the rows keep their stride; a new stride starts from clean planes.
  SurfacePlanes Surface(size_t width, size_t height, bool lit) {
    const size_t new_stride = width + kLanes - 1, size = new_stride * height;
    if (new_stride != stride) {
      for (auto* plane : {&r, &g, &b, &w, &nx, &ny, &nz}) plane->clear();
      z.clear();
      core.clear();
      stride = new_stride;
    }
    for (auto* plane : {&r, &g, &b, &w}) plane->resize(size);
    z.resize(size, kInfinity);
    core.resize(size);
    for (auto* plane : {&nx, &ny, &nz}) plane->resize(lit ? size : 0);
    return {stride,
            r.data(),
            g.data(),
            b.data(),
            w.data(),
            z.data(),
            core.data(),
            lit ? nx.data() : nullptr,
            lit ? ny.data() : nullptr,
            lit ? nz.data() : nullptr};
  }
};

FrameRenderer::FrameRenderer() : buffers_(std::make_unique<Buffers>()) {}
FrameRenderer::~FrameRenderer() = default;
FrameRenderer::FrameRenderer(FrameRenderer&&) noexcept = default;
FrameRenderer& FrameRenderer::operator=(FrameRenderer&&) noexcept = default;

// The array sizes render_model.h promises (PreprocessOctreeImage always meets them); a hand-made model that
// does not is refused rather than read out of bounds. Indices inside the arrays are trusted.
Status CheckModel(const RenderModel& m) {
  if (m.depth < 0 || m.depth > 16 || m.level_begin.size() != static_cast<size_t>(m.depth) + 2) {
    return InvalidArgument("render model: level_begin must have depth + 2 entries (depth 0 to 16)");
  }
  const uint64_t nodes = m.shade.size();
  if (m.level_begin.back() != nodes || m.sample_begin.size() != nodes + 1 ||
      (nodes > 0 &&
       (m.child_mask.size() != m.level_begin[m.depth] || m.first_child.size() != m.level_begin[m.depth] ||
        m.level_begin[1] != 1 || m.sample_begin.back() != m.samples.size()))) {
    return InvalidArgument("render model: inconsistent array sizes (see renderer/render_model.h)");
  }
  return Status::Ok();
}

Status FrameRenderer::Render(const RenderModel& model, const RenderOptions& options, Frame& frame,
                             RenderStats* stats) {
  OIC_RETURN_IF_ERROR(CheckOptions(options));
  OIC_RETURN_IF_ERROR(CheckModel(model));
  const FrameSetup setup(model, options);
  const int width = static_cast<int>(options.camera.width), height = static_cast<int>(options.camera.height);
  const size_t pixels = static_cast<size_t>(width) * height;
  const bool transparent = options.mode.transparent, lit = options.mode.lit && !transparent;
  // The buffers keep their memory from frame to frame; each band clears its own rows.
  Buffers& b = *buffers_;
  const SurfacePlanes surface = transparent ? SurfacePlanes{} : b.Surface(width, height, lit);
  b.layers.resize(transparent ? pixels : 0);
  frame.width = options.camera.width;
  frame.height = options.camera.height;
  frame.rgba.resize(pixels * 4);
  frame.depth.resize(pixels);

  // Bands of rows, handed out in order. Each band traverses the octree on its own, culling what falls outside
  // it, so the nodes across a band's edge are visited twice: as few bands as keep the threads busy, two per
  // thread (docs/performance.md, Why the code is as it is).
  const unsigned threads = ResolveThreads(options.threads);
  const int band_count = std::min(height, threads == 1 ? 1 : static_cast<int>(threads) * 2);
  const DrawBandFunction draw_band = DrawBandIn(options.mode);
  std::vector<RenderStats> band_stats(static_cast<size_t>(band_count));
  OIC_RETURN_IF_ERROR(ParallelFor(band_stats.size(), threads, [&](size_t i, size_t) {
    const Band band{0, static_cast<int>(int64_t{height} * static_cast<int64_t>(i) / band_count), width,
                    static_cast<int>(int64_t{height} * static_cast<int64_t>(i + 1) / band_count)};
    const size_t first = static_cast<size_t>(band.y0) * width, last = static_cast<size_t>(band.y1) * width;
    if (transparent) std::fill(b.layers.begin() + first, b.layers.begin() + last, LayerPixel{});
    DrawnBand drawn = draw_band(setup, band, surface, b.layers.data());
    drawn.stats.covered_pixels = transparent ? ResolveLayerBand(setup, band, b.layers, frame)
                                             : ResolveSurfaceBand(setup, band, surface, drawn.written, frame);
    band_stats[i] = drawn.stats;
  }));
  if (stats) {
    *stats = {};
    for (const RenderStats& s : band_stats) {
      stats->nodes_visited += s.nodes_visited;
      stats->splats += s.splats;
      stats->occluded += s.occluded;
      stats->covered_pixels += s.covered_pixels;
    }
  }
  return Status::Ok();
}

StatusOr<Frame> RenderFrame(const RenderModel& model, const RenderOptions& options, RenderStats* stats) {
  Frame frame;
  FrameRenderer renderer;
  OIC_RETURN_IF_ERROR(renderer.Render(model, options, frame, stats));
  return frame;
}

RgbaImage FrameToRgba8(const Frame& frame) {
  RgbaImage image(frame.width, frame.height);
  for (size_t i = 0; i < frame.rgba.size(); ++i) {
    image.rgba[i] = static_cast<uint8_t>(std::lround(std::clamp(frame.rgba[i], 0.0f, 1.0f) * 255.0f));
  }
  return image;
}

}  // namespace oic

// libFuzzer target: whole .oic files mutated behind valid framing (fuzz/chunk_mutator.h: one chunk payload
// mutated, or chunks dropped, duplicated or swapped, then every length and CRC rewritten), so the decoder's
// OHDR, CAMS, IMAG (PNG and JPEG through decoder/image_decoder), TBVO and BVO parsing is reached instead of
// stopping at a CRC mismatch. Limits: oic::fuzz::Limits().
// Checks: a file that decodes passes oic::fuzz::CheckOctreeImage (canonical node bytes and level-of-detail
// cuts, every image its camera's size, TBVO indices below the image count, everything within the limits).
// Then its voxels are coloured as oicdec -o does (decoder/voxel_views.h: the TBVO's image per voxel, or the
// best view chosen from the hostile cameras), which must give a camera in range or none, and 4 bytes a voxel.
// Input: a whole .oic file. Seeds: every bitstreams/**/*.oic and the streams fuzz/make_seeds writes.
// Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/chunk_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "fuzz/chunk_mutator.h"
#include "fuzz/fuzz_common.h"

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  return oic::fuzz::MutateChunks(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const oic::DecodeLimits limits = oic::fuzz::Limits();
  const std::span<const uint8_t> file(data, size);
  auto image = oic::DecodeOctreeImage(file, limits);
  if (!image.ok()) return 0;
  oic::fuzz::CheckOctreeImage(*image, limits);

  // Voxel colours, bounded like oicdec's kMaxViewPairs but far lower, so that runs stay fast.
  const size_t cameras = image->cameras.size();
  if (cameras == 0 || image->bvo.voxel_count() * cameras > (uint64_t{1} << 16)) return 0;
  const std::vector<oic::Voxel> voxels = image->bvo.ToVoxels();
  std::vector<int32_t> chosen(image->voxel_image_index.begin(), image->voxel_image_index.end());
  if (chosen.empty()) {
    oic::VoxelViewOptions options;
    options.threads = 1;
    const oic::VoxelViews views =
        oic::FindBestViews(voxels, image->bvo.mapping(), image->cameras, image->images, options).value();
    OIC_FUZZ_CHECK(views.best_camera.size() == voxels.size());
    OIC_FUZZ_CHECK(views.unseen ==
                   static_cast<uint64_t>(std::count(views.best_camera.begin(), views.best_camera.end(), -1)));
    chosen = views.best_camera;
    oic::FillUnseenFromNeighbours(chosen);
    OIC_FUZZ_CHECK(views.unseen == voxels.size() || std::ranges::count(chosen, -1) == 0);
  }
  for (int32_t c : chosen) OIC_FUZZ_CHECK(c >= -1 && c < static_cast<int32_t>(cameras));
  const std::vector<uint8_t> rgba =
      oic::ColourVoxelsFromImages(voxels, image->bvo.mapping(), image->cameras, image->images, chosen);
  OIC_FUZZ_CHECK(rgba.size() == 4 * voxels.size());
  // What a decoder gives (voxel views' owners and colours when the stream has VOXV), at the octree and at the
  // root's cut.
  for (const int level : {image->bvo.depth(), 0}) {
    const oic::Bvo cut = level == image->bvo.depth() ? image->bvo : image->bvo.CutToLevel(level);
    const std::vector<oic::Voxel> cells = cut.ToVoxels();
    const auto decided = oic::ChooseVoxelImages(*image, level, cells, cut.mapping());
    OIC_FUZZ_CHECK(decided.ok());
    for (int32_t c : *decided) OIC_FUZZ_CHECK(c >= -1 && c < static_cast<int32_t>(cameras));
    const std::vector<uint8_t> colours = oic::ColourVoxels(*image, level, cells, cut.mapping(), *decided);
    OIC_FUZZ_CHECK(colours.size() == 4 * cells.size());
  }
  return 0;
}

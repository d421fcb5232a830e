// libFuzzer target: decode -> encode -> decode. The input is decoded as a whole stream (limits:
// oic::fuzz::Limits()); when it decodes, the codec in codec/ re-encodes it and the second decode must equal
// the first. Mutations go through fuzz/chunk_mutator.h (lengths and CRCs kept valid), so most inputs decode.
// What "equal" means, per part:
//   - octree: node bytes, resolution and cube mapping exactly (Bvo ==), in the stream's profile and in the
//     others (raw <-> afx, cm -> both; into cm: cm_roundtrip_fuzzer, fuzz/fuzz_common.h ConversionProfiles);
//     cameras exactly (they are float32 fields both ways); TBVO indices exactly.
//   - images re-encoded as PNG (lossless): every pixel, alpha included, and has_alpha exactly, whatever codec
//     the input used; the decoded pixels of a JPEG image are reproduced exactly too.
//   - the re-encoded stream is a fixed point: encoding its decode gives the same bytes again (the encoder is
//     deterministic and the lossless path loses nothing).
//   - images re-encoded as JPEG or AV1 (when the input has an image in that codec): their colour is lossy and
//     the stream does not record the quality it was coded at, so neither its bytes nor its colour can be
//     reproduced; what must still be exact is everything above except the colour: octree, cameras, TBVO,
//     image sizes, has_alpha and the alpha plane (always coded as lossless PNG). AV1 at libaom's fastest
//     speed, which changes nothing of that.
// Input: a whole .oic file. Seeds: every bitstreams/**/*.oic and the streams fuzz/make_seeds writes.
// Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/roundtrip_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/octree_image_encoder.h"
#include "fuzz/chunk_mutator.h"
#include "fuzz/fuzz_common.h"

namespace {

// Everything but the images' colour.
void CheckSameExceptColour(const oic::OctreeImage& a, const oic::OctreeImage& b) {
  OIC_FUZZ_CHECK(a.bvo == b.bvo);
  OIC_FUZZ_CHECK(a.cameras == b.cameras);
  OIC_FUZZ_CHECK(a.voxel_image_index == b.voxel_image_index);
  OIC_FUZZ_CHECK(a.images.size() == b.images.size());
  for (size_t i = 0; i < a.images.size(); ++i) {
    const oic::RgbaImage& p = a.images[i].pixels;
    const oic::RgbaImage& q = b.images[i].pixels;
    OIC_FUZZ_CHECK(p.width == q.width && p.height == q.height && p.rgba.size() == q.rgba.size());
    OIC_FUZZ_CHECK(a.images[i].has_alpha == b.images[i].has_alpha);
    for (size_t k = 3; k < p.rgba.size(); k += 4) OIC_FUZZ_CHECK(p.rgba[k] == q.rgba[k]);
  }
}

std::vector<uint8_t> Encode(const oic::OctreeImage& image, oic::Profile profile, oic::ImageCodec codec) {
  oic::EncodeOptions options;
  options.profile = profile;
  options.image_codec = codec;
  options.av1_speed = 9;
  auto file = oic::EncodeOctreeImage(image, options);
  // A stream that decoded within limits tighter than the defaults is always encodable.
  OIC_FUZZ_CHECK(file.ok());
  return std::move(file).value();
}

oic::OctreeImage Decode(std::span<const uint8_t> file, const oic::DecodeLimits& limits) {
  auto image = oic::DecodeOctreeImage(file, limits);
  OIC_FUZZ_CHECK(image.ok());
  oic::fuzz::CheckOctreeImage(*image, limits);
  return std::move(image).value();
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  return oic::fuzz::MutateChunks(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const oic::DecodeLimits limits = oic::fuzz::Limits();
  auto first = oic::DecodeOctreeImage(std::span<const uint8_t>(data, size), limits);
  if (!first.ok()) return 0;
  oic::fuzz::CheckOctreeImage(*first, limits);

  // Lossless: the stream's profile, PNG images.
  const std::vector<uint8_t> lossless = Encode(*first, first->profile, oic::ImageCodec::kPng);
  const oic::OctreeImage second = Decode(lossless, limits);
  OIC_FUZZ_CHECK(second.profile == first->profile);
  CheckSameExceptColour(*first, second);
  bool any_jpeg = false, any_av1 = false;
  for (size_t i = 0; i < second.images.size(); ++i) {
    OIC_FUZZ_CHECK(second.images[i].codec == oic::ImageCodec::kPng);
    OIC_FUZZ_CHECK(second.images[i].pixels == first->images[i].pixels);
    any_jpeg = any_jpeg || first->images[i].codec == oic::ImageCodec::kJpeg;
    any_av1 = any_av1 || first->images[i].codec == oic::ImageCodec::kAv1;
  }
  OIC_FUZZ_CHECK(Encode(second, second.profile, oic::ImageCodec::kPng) == lossless);

  // The other profiles code the same octree.
  oic::OctreeImage geometry;
  geometry.bvo = first->bvo;
  for (const oic::Profile other : oic::fuzz::ConversionProfiles(first->profile)) {
    const oic::OctreeImage converted = Decode(Encode(geometry, other, oic::ImageCodec::kPng), limits);
    OIC_FUZZ_CHECK(converted.profile == other && converted.bvo == first->bvo);
  }

  // Lossy: JPEG and AV1 images keep everything but their colour. (The JPEG encoder takes sides up to 65500; a
  // PNG image of the stream may be wider. AV1 takes 65536, the most a camera within the limits can have.)
  bool jpeg_sized = true;
  for (const oic::Camera& camera : first->cameras)
    jpeg_sized = jpeg_sized && camera.width <= 65500 && camera.height <= 65500;
  for (const oic::ImageCodec lossy : {oic::ImageCodec::kJpeg, oic::ImageCodec::kAv1}) {
    if (lossy == oic::ImageCodec::kJpeg ? !(any_jpeg && jpeg_sized) : !any_av1) continue;
    const oic::OctreeImage third = Decode(Encode(*first, first->profile, lossy), limits);
    CheckSameExceptColour(*first, third);
    for (const oic::ReferenceImage& image : third.images) OIC_FUZZ_CHECK(image.codec == lossy);
  }
  return 0;
}

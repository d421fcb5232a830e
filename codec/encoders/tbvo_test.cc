#include <gtest/gtest.h>

#include "codec/encoders/tbvo_encoder.h"
#include "decoder/morton.h"
#include "decoder/tbvo_decoder.h"
#include "decoder/test_rng.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

// A spherical shell in a cube of side r, with each voxel's index from the direction of its centre: the
// octant-like patches a camera rig produces.
// A spherical shell in a cube of side r: between r / 2 - 2 and r / 2 - 0.5 from the centre.
Bvo Shell(uint32_t r) { return SphereShell(r, r / 2.0 - 1.25, 0.75); }

// Each voxel's index from the direction of its centre: the octant-like patches a camera rig produces.
std::vector<uint8_t> DirectionalIndices(const Bvo& bvo) {
  std::vector<uint8_t> out;
  for (const Voxel& v : bvo.ToVoxels())
    out.push_back(static_cast<uint8_t>(DominantFace(v, bvo.resolution())));
  return out;
}

TEST(TbvoTest, RoundTripsCoherentRandomAndConstantIndices) {
  const Bvo bvo = Shell(64);
  ASSERT_GT(bvo.voxel_count(), 10000u);
  TestRng rng(3);
  std::vector<uint8_t> noise(bvo.voxel_count());
  for (uint8_t& i : noise) i = static_cast<uint8_t>(rng() % 24);
  const std::vector<uint8_t> coherent = DirectionalIndices(bvo);
  const std::vector<uint8_t> constant(bvo.voxel_count(), 5);
  size_t sizes[3];
  int k = 0;
  for (const auto& [indices, count] :
       {std::pair{coherent, 6u}, std::pair{noise, 24u}, std::pair{constant, 6u}}) {
    const auto stream = EncodeTbvo(bvo, indices, count);
    ASSERT_TRUE(stream.ok()) << stream.status().message();
    const auto decoded = DecodeTbvo(*stream, bvo, count);
    ASSERT_TRUE(decoded.ok()) << decoded.status().message();
    EXPECT_EQ(*decoded, indices);
    sizes[k++] = stream->size();
  }
  // Patches cost far less than noise, and one index for all costs a few bytes. Noise costs more than its
  // entropy (log2(24) = 4.58 bits a voxel): every internal node's majority index is coded too.
  const double coherent_bits = 8.0 * static_cast<double>(sizes[0]) / static_cast<double>(bvo.voxel_count());
  const double noise_bits = 8.0 * static_cast<double>(sizes[1]) / static_cast<double>(bvo.voxel_count());
  EXPECT_LT(coherent_bits, 0.25);
  EXPECT_GT(noise_bits, 4.4);
  EXPECT_LT(noise_bits, 6.0);
  EXPECT_LE(sizes[2], 8u);
  RecordProperty("coherent_bits_per_voxel", std::to_string(coherent_bits));
  RecordProperty("noise_bits_per_voxel", std::to_string(noise_bits));
}

TEST(TbvoTest, SingleVoxelAndEmptyOctrees) {
  const Bvo one = Bvo::FromVoxels(1, std::vector<Voxel>{{0, 0, 0}}).value();
  const auto stream = EncodeTbvo(one, std::vector<uint8_t>{7}, 8);
  ASSERT_TRUE(stream.ok());
  EXPECT_EQ(DecodeTbvo(*stream, one, 8).value(), (std::vector<uint8_t>{7}));
  const Bvo empty;
  EXPECT_TRUE(EncodeTbvo(empty, {}, 1).value().empty());
  EXPECT_TRUE(DecodeTbvo({}, empty, 1).value().empty());
  EXPECT_EQ(DecodeTbvo(std::vector<uint8_t>{1}, empty, 1).status().code(), StatusCode::kCorrupt);
}

TEST(TbvoTest, RejectsBadArgumentsAndBadStreams) {
  const Bvo bvo = Shell(16);
  const std::vector<uint8_t> indices = DirectionalIndices(bvo);
  EXPECT_EQ(EncodeTbvo(bvo, indices, 5).status().code(), StatusCode::kInvalidArgument);  // index 5 of 5
  EXPECT_EQ(EncodeTbvo(bvo, std::span(indices).first(3), 6).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeTbvo(bvo, indices, 0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeTbvo(bvo, indices, 257).status().code(), StatusCode::kInvalidArgument);
  const std::vector<uint8_t> stream = EncodeTbvo(bvo, indices, 6).value();
  // Fewer images at decode time: an index out of range is found.
  EXPECT_EQ(DecodeTbvo(stream, bvo, 4).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(DecodeTbvo(stream, bvo, 0).status().code(), StatusCode::kCorrupt);
  for (size_t cut = 0; cut < stream.size(); ++cut) {
    const auto decoded = DecodeTbvo(std::span(stream).first(cut), bvo, 6);
    EXPECT_FALSE(decoded.ok()) << cut;
  }
  std::vector<uint8_t> longer = stream;
  longer.push_back(0);
  EXPECT_EQ(DecodeTbvo(longer, bvo, 6).status().code(), StatusCode::kCorrupt);
  TestRng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> garbage(1 + rng() % 64);
    for (uint8_t& b : garbage) b = static_cast<uint8_t>(rng());
    const auto decoded = DecodeTbvo(garbage, bvo, 1 + rng() % 256);
    if (decoded.ok()) {
      EXPECT_EQ(decoded->size(), bvo.voxel_count());
    }
  }
}

}  // namespace
}  // namespace oic

// The one chunk splitter and assembler: framing by hand-worked bytes, round trips, and the splitter's errors.
#include "decoder/chunks.h"

#include <gtest/gtest.h>

namespace oic {
namespace {

TEST(Chunks, AppendFramesLengthTypePayloadCrc) {
  std::vector<uint8_t> file;
  const std::vector<uint8_t> payload = {1, 2, 3};
  AppendChunk(file, ChunkType("abcd"), payload);
  ASSERT_EQ(file.size(), kChunkOverhead + payload.size());
  const std::vector<uint8_t> head = {3, 0, 0, 0, 'a', 'b', 'c', 'd', 1, 2, 3};
  EXPECT_TRUE(std::equal(head.begin(), head.end(), file.begin()));
  const uint32_t crc = Crc32(std::span<const uint8_t>(file).subspan(4, 4 + payload.size()));
  const std::vector<uint8_t> tail = {uint8_t(crc), uint8_t(crc >> 8), uint8_t(crc >> 16), uint8_t(crc >> 24)};
  EXPECT_TRUE(std::equal(tail.begin(), tail.end(), file.end() - 4));
}

TEST(Chunks, SplitInvertsAssemble) {
  const std::vector<Chunk> chunks = {
      {ChunkType("OHDR"), {9, 8}}, {ChunkType("xtra"), {}}, {ChunkType("OEND"), {}}};
  const std::vector<uint8_t> file = AssembleChunks(chunks);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), file.begin()));
  auto split = SplitChunks(file);
  ASSERT_TRUE(split.ok()) << split.status().ToString();
  ASSERT_EQ(split->size(), chunks.size());
  for (size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ((*split)[i].type, chunks[i].type);
    EXPECT_EQ((*split)[i].payload, chunks[i].payload);
  }
  EXPECT_EQ(AssembledChunkOffset(chunks, 0), kMagic.size());
  EXPECT_EQ(AssembledChunkOffset(chunks, 2), kMagic.size() + 2 * kChunkOverhead + 2);
  EXPECT_EQ(FindChunk(chunks, ChunkType("OEND")), 2u);
  EXPECT_FALSE(FindChunk(chunks, ChunkType("OEND"), 1).has_value());
}

TEST(Chunks, SplitterChecksFramingOnly) {
  std::vector<uint8_t> file = AssembleChunks(std::vector<Chunk>{{ChunkType("BVO "), {1, 2, 3, 4}}});
  file[kMagic.size() + kChunkPrefixSize] ^= 1;  // a payload byte: the CRC no longer matches
  auto strict = SplitChunks(file);
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(strict.status().message().find("'BVO ' at byte offset 8: CRC-32 mismatch"), std::string::npos);
  EXPECT_TRUE(SplitChunks(file, /*check_crc=*/false).ok());

  ChunkSplitter splitter(std::span<const uint8_t>(file).first(file.size() - 1));
  auto cut = splitter.Next();
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.status().code(), StatusCode::kTruncated);
  EXPECT_NE(cut.status().message().find("declares 4 payload bytes, 3 are left"), std::string::npos);

  ChunkSplitter short_framing(std::span<const uint8_t>(file).first(kMagic.size() + 5));
  auto framing = short_framing.Next();
  ASSERT_FALSE(framing.ok());
  EXPECT_NE(framing.status().message().find("5 bytes left, framing needs 12"), std::string::npos);
}

TEST(Chunks, MagicPrefixIsTruncatedAnythingElseCorrupt) {
  EXPECT_EQ(CheckMagic({}).code(), StatusCode::kTruncated);
  EXPECT_EQ(CheckMagic(std::span<const uint8_t>(kMagic).first(5)).code(), StatusCode::kTruncated);
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_EQ(CheckMagic(text).code(), StatusCode::kCorrupt);
  EXPECT_TRUE(CheckMagic(kMagic).ok());
}

}  // namespace
}  // namespace oic

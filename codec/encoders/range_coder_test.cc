// Round trips of the range coder pair (codec/encoders/range_encoder.h, decoder/range_decoder.h) on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "codec/encoders/range_encoder.h"
#include "decoder/adaptive_frequency_model.h"
#include "decoder/range_decoder.h"
#include "decoder/test_rng.h"

namespace oic {
namespace {

// A static table: cumulative frequencies of `freqs`.
struct StaticTable {
  explicit StaticTable(std::vector<uint32_t> f) : freqs(std::move(f)), cum(freqs.size() + 1, 0) {
    for (size_t i = 0; i < freqs.size(); ++i) cum[i + 1] = cum[i] + freqs[i];
  }
  uint32_t total() const { return cum.back(); }
  int Find(uint32_t target) const {
    int s = 0;
    while (cum[s + 1] <= target) ++s;
    return s;
  }
  std::vector<uint32_t> freqs, cum;
};

std::vector<int> Sample(const StaticTable& table, size_t n, uint32_t seed) {
  TestRng rng(seed);
  std::vector<int> out(n);
  for (int& s : out) s = table.Find(rng() % table.total());
  return out;
}

std::vector<uint8_t> EncodeStatic(const StaticTable& table, const std::vector<int>& symbols) {
  RangeEncoder enc;
  for (int s : symbols) enc.Encode(table.cum[s], table.freqs[s], table.total());
  return enc.Finish();
}

// Decodes `n` symbols from an exact-size heap copy of `stream`; returns the close status.
Status DecodeStatic(const StaticTable& table, const std::vector<uint8_t>& stream, size_t n,
                    std::vector<int>* out) {
  std::unique_ptr<uint8_t[]> copy(new uint8_t[stream.size() + 1]);
  if (!stream.empty()) std::memcpy(copy.get(), stream.data(), stream.size());
  RangeDecoder dec(std::span<const uint8_t>(copy.get(), stream.size()));
  out->clear();
  for (size_t i = 0; i < n; ++i) {
    const uint32_t target = dec.DecodeTarget(table.total());
    const int s = table.Find(target);
    dec.Consume(table.cum[s], table.freqs[s]);
    out->push_back(s);
  }
  return dec.Close();
}

void ExpectRoundTrip(const StaticTable& table, size_t n, uint32_t seed) {
  const std::vector<int> symbols = Sample(table, n, seed);
  const std::vector<uint8_t> stream = EncodeStatic(table, symbols);
  std::vector<int> decoded;
  const Status status = DecodeStatic(table, stream, n, &decoded);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(decoded, symbols);
}

TEST(RangeCoderTest, EmptyStreamIsFourZeroBytes) {
  RangeEncoder enc;
  const std::vector<uint8_t> stream = enc.Finish();
  EXPECT_EQ(stream, std::vector<uint8_t>(4, 0));
  RangeDecoder dec(stream);
  EXPECT_TRUE(dec.Close().ok());
  RangeDecoder short_dec(std::span<const uint8_t>(stream.data(), 3));
  EXPECT_EQ(short_dec.Close().code(), StatusCode::kTruncated);
}

TEST(RangeCoderTest, UniformRoundTrips) {
  for (uint32_t alphabet : {2u, 3u, 17u, 256u, 1000u}) {
    ExpectRoundTrip(StaticTable(std::vector<uint32_t>(alphabet, 1)), 50000, alphabet);
  }
  // The largest total the coder accepts.
  ExpectRoundTrip(StaticTable(std::vector<uint32_t>(256, 256)), 50000, 99);
}

TEST(RangeCoderTest, SkewedRoundTrips) {
  // Geometric frequencies and one dominant symbol: long runs of tiny range reductions and 0xFF carries.
  std::vector<uint32_t> geometric;
  for (int i = 0; i < 16; ++i) geometric.push_back(1u << (15 - i));
  ExpectRoundTrip(StaticTable(geometric), 200000, 1);
  ExpectRoundTrip(StaticTable({65535, 1}), 200000, 2);
  ExpectRoundTrip(StaticTable({1, 65535}), 200000, 3);
  ExpectRoundTrip(StaticTable({1, 1, 65000, 1, 1}), 200000, 4);
}

TEST(RangeCoderTest, SizeIsNearTheEntropy) {
  const StaticTable table({60000, 4000, 1000, 536});
  const std::vector<int> symbols = Sample(table, 400000, 11);
  double bits = 0;
  for (int s : symbols) bits -= std::log2(static_cast<double>(table.freqs[s]) / table.total());
  const std::vector<uint8_t> stream = EncodeStatic(table, symbols);
  EXPECT_LT(8.0 * static_cast<double>(stream.size()), bits * 1.001 + 64);
  EXPECT_GT(8.0 * static_cast<double>(stream.size()), bits * 0.999);
}

TEST(RangeCoderTest, AdaptiveModelRoundTrip) {
  const FrequencyModelParams params{1, 64, 1u << 14};
  TestRng rng(7);
  std::vector<int> symbols(300000);
  for (int& s : symbols) s = (rng() % 8 == 0) ? static_cast<int>(rng() % 256) : static_cast<int>(rng() % 4);
  AdaptiveFrequencyModel enc_model(params);
  RangeEncoder enc;
  for (int s : symbols) {
    enc.EncodeSymbol(enc_model, s);
    enc_model.Update(s);
  }
  const std::vector<uint8_t> stream = enc.Finish();
  AdaptiveFrequencyModel dec_model(params);
  RangeDecoder dec(stream);
  for (int s : symbols) {
    const int d = dec.DecodeSymbol(dec_model);
    dec_model.Update(d);
    ASSERT_EQ(d, s);
  }
  EXPECT_TRUE(dec.Close().ok());
  EXPECT_EQ(dec.consumed(), stream.size());
}

TEST(RangeCoderTest, ExactLengthPrefixesAndTrailingBytes) {
  const StaticTable table({5, 1, 30, 2, 200, 7});
  for (size_t n : {size_t{1}, size_t{10}, size_t{300}}) {
    const std::vector<int> symbols = Sample(table, n, static_cast<uint32_t>(n));
    const std::vector<uint8_t> stream = EncodeStatic(table, symbols);
    std::vector<int> decoded;
    ASSERT_TRUE(DecodeStatic(table, stream, n, &decoded).ok());
    for (size_t len = 0; len < stream.size(); ++len) {
      const std::vector<uint8_t> prefix(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(len));
      EXPECT_EQ(DecodeStatic(table, prefix, n, &decoded).code(), StatusCode::kTruncated) << "prefix " << len;
    }
    for (uint8_t extra : {uint8_t{0}, uint8_t{0x80}, uint8_t{0xFF}}) {
      std::vector<uint8_t> longer = stream;
      longer.push_back(extra);
      EXPECT_EQ(DecodeStatic(table, longer, n, &decoded).code(), StatusCode::kCorrupt);
    }
  }
}

TEST(RangeCoderTest, GarbageNeverReadsPastTheEndUnnoticed) {
  TestRng rng(3);
  const StaticTable table(std::vector<uint32_t>(256, 1));  // 8 bits a symbol
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> garbage(rng() % 64);
    for (uint8_t& b : garbage) b = static_cast<uint8_t>(rng());
    std::vector<int> decoded;
    const Status status = DecodeStatic(table, garbage, 2000, &decoded);
    EXPECT_EQ(status.code(), StatusCode::kTruncated);  // 2000 bytes of symbols cannot fit in < 64
  }
}

}  // namespace
}  // namespace oic

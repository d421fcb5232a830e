// libFuzzer target: the PCD reader (codec/ingest/pcd_reader.h) on whole files, in any of its encodings.
// Input: a PCD file. Seeds: fuzz/make_seeds writes PCL's point types (PointXYZ, PointXYZRGB, PointXYZRGBA,
// PointXYZRGBNormal, and one with a 33-float fpfh, a label and a 64-bit timestamp) in ascii, binary with and
// without "_" padding and binary_compressed, organized clouds with NaN holes, rgb as F and as U.
// Limits: at most 2^16 points and 16 MiB of decompressed data (PcdLimits), so runs stay small.
// Checks: a file that reads has a header that parses; its points are the header's POINTS less the NaN points
// it counts; every position is finite; colours are one per point or none, alpha only with colours; a
// max_points one below POINTS is refused with LimitExceeded; binary and binary_compressed data cut one byte
// short are refused as Truncated; a binary file's records written again the ways PCL writes them
// (codec/ingest/pcd_test_writer.h: ascii with exact digits, binary packed and with "_" padding,
// binary_compressed) read as the same cloud.
// Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/pcd_reader_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "codec/ingest/pcd_reader.h"
#include "codec/ingest/pcd_test_writer.h"
#include "fuzz/fuzz_common.h"

namespace {

oic::PcdLimits Limits() {
  oic::PcdLimits limits;
  limits.max_points = uint64_t{1} << 16;
  limits.max_decompressed_bytes = uint64_t{16} << 20;
  return limits;
}

void CheckCloud(const oic::PointCloud& cloud, const oic::PcdHeader& header) {
  OIC_FUZZ_CHECK(cloud.positions.size() + cloud.nan_points_skipped == header.points);
  OIC_FUZZ_CHECK(cloud.colours.empty() || cloud.colours.size() == cloud.positions.size());
  if (cloud.has_alpha) OIC_FUZZ_CHECK(header.FindField("rgba") >= 0);
  for (const auto& p : cloud.positions) {
    OIC_FUZZ_CHECK(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
  }
}

bool SameCloud(const oic::PointCloud& a, const oic::PointCloud& b) {
  return a.positions == b.positions && a.colours == b.colours && a.has_alpha == b.has_alpha &&
         a.nan_points_skipped == b.nan_points_skipped;
}

// Where the data ends: past it, anything may follow.
size_t DataEnd(std::span<const uint8_t> bytes, const oic::PcdHeader& header) {
  if (header.data == oic::PcdData::kBinary) return header.data_offset + header.points * header.RecordSize();
  uint32_t compressed = 0;
  std::memcpy(&compressed, bytes.data() + header.data_offset, 4);
  return header.data_offset + 8 + compressed;
}

// A binary file's records, as the writer takes them.
oic::PcdRecords RecordsOf(std::span<const uint8_t> bytes, const oic::PcdHeader& header) {
  oic::PcdRecords records;
  for (const oic::PcdField& f : header.fields) {
    if (!f.IsPadding()) {
      records.fields.push_back({f.name, f.type, f.size, f.count, static_cast<uint32_t>(f.offset)});
    }
  }
  records.point_step = static_cast<uint32_t>(header.RecordSize());
  records.width = header.width;
  records.height = header.height;
  const auto* data = bytes.data() + header.data_offset;
  records.data.assign(data, data + header.points * header.RecordSize());
  return records;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  const oic::PcdLimits limits = Limits();
  const oic::StatusOr<oic::PointCloud> cloud = oic::ReadPcdPointCloud(bytes, limits);
  if (!cloud.ok()) return 0;
  const oic::StatusOr<oic::PcdHeader> header = oic::ParsePcdHeader(bytes);
  OIC_FUZZ_CHECK(header.ok());
  CheckCloud(*cloud, *header);

  if (header->points > 0) {
    oic::PcdLimits tighter = limits;
    tighter.max_points = header->points - 1;
    const auto refused = oic::ReadPcdPointCloud(bytes, tighter);
    OIC_FUZZ_CHECK(!refused.ok() && refused.status().code() == oic::StatusCode::kLimitExceeded);
  }
  if (header->data == oic::PcdData::kAscii) return 0;

  // The data one byte short, in an allocation of its own so that ASan sees a read past it.
  const size_t end = DataEnd(bytes, *header);
  OIC_FUZZ_CHECK(end <= size);
  if (end > header->data_offset) {
    const std::vector<uint8_t> cut(data, data + end - 1);
    const auto refused = oic::ReadPcdPointCloud(cut, limits);
    OIC_FUZZ_CHECK(!refused.ok() && refused.status().code() == oic::StatusCode::kTruncated);
  }
  if (header->data != oic::PcdData::kBinary) return 0;

  const oic::PcdRecords records = RecordsOf(bytes, *header);
  oic::PcdWriteOptions exact;
  exact.precision = 0;
  oic::PcdWriteOptions packed;
  packed.padding_fields = false;
  const std::pair<oic::PcdData, oic::PcdWriteOptions> rewrites[] = {{oic::PcdData::kAscii, exact},
                                                                    {oic::PcdData::kBinary, {}},
                                                                    {oic::PcdData::kBinary, packed},
                                                                    {oic::PcdData::kBinaryCompressed, {}}};
  for (const auto& [encoding, options] : rewrites) {
    const auto again = oic::ReadPcdPointCloud(oic::WritePcd(records, encoding, options), limits);
    if (!again.ok()) {
      std::fprintf(stderr, "%s: %s\n", oic::PcdDataName(encoding), again.status().ToString().c_str());
    }
    OIC_FUZZ_CHECK(again.ok() && SameCloud(*again, *cloud));
  }
  return 0;
}

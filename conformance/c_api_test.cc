// The C API (oic/oic.h): decode, read out, the status codes and messages, limits.
#include <gtest/gtest.h>

#include <random>

#include "codec/octree_image_encoder.h"
#include "oic/oic.h"

extern "C" long long oic_c_sum_of_coordinates(const uint8_t* data, size_t size);

namespace oic {
namespace {

Bvo Sample() {
  std::mt19937 rng(9);
  std::vector<Voxel> voxels(400);
  for (Voxel& v : voxels) v = {static_cast<uint32_t>(rng() % 77), static_cast<uint32_t>(rng() % 77), static_cast<uint32_t>(rng() % 77)};
  Bvo bvo = Bvo::FromVoxels(77, voxels).value();
  bvo.set_mapping(CubeMapping{{1, 2, 3}, 0.5});
  return bvo;
}

TEST(CApi, DecodesAndReadsOut) {
  const Bvo bvo = Sample();
  for (Profile profile : {Profile::kRaw, Profile::kAfx}) {
    const std::vector<uint8_t> file = EncodeOctreeImage(bvo, EncodeOptions{profile}).value();
    oic_object* object = nullptr;
    char error[256] = "unset";
    ASSERT_EQ(oic_decode(file.data(), file.size(), nullptr, &object, error, sizeof error), OIC_OK) << error;
    EXPECT_EQ(oic_resolution(object), 77u);
    EXPECT_EQ(oic_depth(object), 7u);
    EXPECT_EQ(oic_voxel_count(object), bvo.voxel_count());
    ASSERT_EQ(oic_node_count(object), bvo.node_count());
    EXPECT_TRUE(std::equal(bvo.nodes().begin(), bvo.nodes().end(), oic_node_bytes(object)));
    double origin[3], scale = 0;
    oic_cube_mapping(object, origin, &scale);
    EXPECT_EQ(origin[2], 3.0);
    EXPECT_EQ(scale, 0.5);
    std::vector<uint32_t> xyz(3 * bvo.voxel_count());
    EXPECT_EQ(oic_voxels(object, xyz.data(), xyz.size() - 1), OIC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(oic_voxels(object, xyz.data(), xyz.size()), OIC_OK);
    const std::vector<Voxel> voxels = bvo.ToVoxels();
    long long sum = 0;
    for (size_t i = 0; i < voxels.size(); ++i) {
      EXPECT_EQ(xyz[3 * i], voxels[i].x);
      EXPECT_EQ(xyz[3 * i + 1], voxels[i].y);
      EXPECT_EQ(xyz[3 * i + 2], voxels[i].z);
      sum += voxels[i].x + voxels[i].y + voxels[i].z;
    }
    oic_object_destroy(object);
    EXPECT_EQ(oic_c_sum_of_coordinates(file.data(), file.size()), sum);
  }
}

TEST(CApi, ReportsErrorsWithCodesAndMessages) {
  const std::vector<uint8_t> file = EncodeOctreeImage(Sample(), EncodeOptions{Profile::kRaw}).value();
  oic_object* object = reinterpret_cast<oic_object*>(0x1);
  char error[256];
  EXPECT_EQ(oic_decode(file.data(), file.size() - 1, nullptr, &object, error, sizeof error), OIC_ERROR_TRUNCATED);
  EXPECT_EQ(object, nullptr);
  EXPECT_NE(std::string(error).find("truncated"), std::string::npos) << error;
  std::vector<uint8_t> bad = file;
  bad[0] = 0;
  EXPECT_EQ(oic_decode(bad.data(), bad.size(), nullptr, &object, error, sizeof error), OIC_ERROR_CORRUPT);
  EXPECT_STREQ(error, "corrupt: not an .oic file (bad magic)");
  char tiny[8];
  EXPECT_EQ(oic_decode(bad.data(), bad.size(), nullptr, &object, tiny, sizeof tiny), OIC_ERROR_CORRUPT);
  EXPECT_STREQ(tiny, "corrupt");  // cut to fit, always terminated
  EXPECT_EQ(oic_decode(file.data(), file.size(), nullptr, nullptr, nullptr, 0), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_c_sum_of_coordinates(bad.data(), bad.size()), -1 - OIC_ERROR_CORRUPT);

  oic_limits limits;
  oic_default_limits(&limits);
  EXPECT_GT(limits.max_nodes, 0u);
  limits.max_voxels = 10;
  EXPECT_EQ(oic_decode(file.data(), file.size(), &limits, &object, error, sizeof error), OIC_ERROR_LIMIT_EXCEEDED);
  EXPECT_STREQ(oic_status_string(OIC_ERROR_LIMIT_EXCEEDED), "limit exceeded");
  EXPECT_STRNE(oic_version_string(), "");
}

}  // namespace
}  // namespace oic

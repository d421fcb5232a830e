// DIBR input end to end: render depth + colour views of a procedural scene, back-project them, and compare
// the voxels with direct voxelization of the same scene at the same R and cube.
#include <gtest/gtest.h>

#include <algorithm>

#include "codec/ingest/dibr_ingest.h"
#include "codec/ingest/ingest.h"
#include "codec/ingest/point_quantizer.h"
#include "codec/views/camera_rig.h"
#include "codec/views/octree_image_builder.h"
#include "codec/views/rasterizer.h"

namespace oic {
namespace {

struct Agreement {
  double precision = 0;  // of the DIBR voxels, the share direct voxelization also has
  double recall = 0;     // of the direct voxels, the share DIBR found
};

Agreement Compare(const std::vector<uint64_t>& dibr, const std::vector<uint64_t>& direct) {
  std::vector<uint64_t> common;
  std::set_intersection(dibr.begin(), dibr.end(), direct.begin(), direct.end(), std::back_inserter(common));
  return {static_cast<double>(common.size()) / static_cast<double>(dibr.size()),
          static_cast<double>(common.size()) / static_cast<double>(direct.size())};
}

// The scene's views from a rig around its cube, as a DIBR rig.
DibrRig RenderRig(const Scene& scene, const std::vector<Camera>& cameras) {
  DibrRig rig;
  for (const Camera& camera : cameras) {
    RenderedView view = RenderMesh(scene.mesh, camera);
    rig.cameras.push_back(camera);
    rig.colours.push_back(std::move(view.colour));
    rig.depths.push_back(std::move(view.depth));
  }
  return rig;
}

class DibrRoundTrip : public testing::TestWithParam<const char*> {};

TEST_P(DibrRoundTrip, VoxelsAgreeWithDirectVoxelization) {
  constexpr uint32_t kResolution = 64;
  IngestOptions ingest;
  ingest.resolution = kResolution;
  const Scene scene = LoadProceduralScene(GetParam(), ingest).value();
  const CubeMapping& mapping = scene.voxels.mapping;
  const double side = kResolution * mapping.scale;
  // Views of 8 pixels per voxel: a voxel the surface only clips at a corner is hit by a pixel ray only when
  // the rays are dense (2 pixels per voxel found 86 % of the sphere's voxels at R = 128; 8 find 97 % at R =
  // 64).
  std::vector<Camera> cameras = Box6Rig(mapping.origin, side, 8 * kResolution);
  const std::vector<Camera> sphere = SphereRig(24, mapping.origin, side, 8 * kResolution);
  cameras.insert(cameras.end(), sphere.begin(), sphere.end());

  // In memory: the 16-bit PNG depth files of a rig are tested in codec/ingest/dibr_ingest_test.cc and,
  // through oicenc --dibr, in tools_test.cc; here the question is only how well back-projection recovers the
  // voxels.
  const DibrRig rig = RenderRig(scene, cameras);
  const VoxelSet dibr =
      QuantizePointCloud(BackProjectDibr(rig), kResolution, mapping, Placement::kFit).value();
  const Agreement a = Compare(dibr.codes, scene.voxels.codes);
  RecordProperty("precision", std::to_string(a.precision));
  RecordProperty("recall", std::to_string(a.recall));
  std::printf("%s: %zu DIBR voxels, %zu direct; precision %.4f, recall %.4f\n", GetParam(), dibr.codes.size(),
              scene.voxels.codes.size(), a.precision, a.recall);
  // Measured: precision 1.000 for all three; recall 0.967 (sphere), 0.968 (torus), 1.000 (box).
  EXPECT_GE(a.precision, 0.95);
  EXPECT_GE(a.recall, 0.95);

  // The encoder's own path (its cube fitted to the back-projected points) finds about as many voxels.
  const OctreeImage image = BuildOctreeImageFromDibr(rig, kResolution, true).value();
  const double ratio = static_cast<double>(image.bvo.voxel_count()) / static_cast<double>(dibr.codes.size());
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.1);
  EXPECT_EQ(image.cameras.size(), cameras.size());
  EXPECT_EQ(image.voxel_image_index.size(), image.bvo.voxel_count());
}

INSTANTIATE_TEST_SUITE_P(Procedural, DibrRoundTrip, testing::Values("sphere", "torus", "box"));

}  // namespace
}  // namespace oic

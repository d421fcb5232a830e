# The encoder side, one folder per job (docs/architecture.md):
#   encoders/  range, afx and TBVO coding, images, container, OctreeImage  -> oic::encoders (no assimp, OIIO, JSON)
#   ingest/    real assets -> voxels: PLY, meshes, DIBR rigs, camera JSON    -> oic::ingest, oic::ingest_base
#   views/     reference views: rasterizer, camera rigs, OctreeImage builder -> oic::views
add_subdirectory(encoders)
add_subdirectory(ingest)
add_subdirectory(views)

# Everything above, for benchmarks and tests that use the whole encoder.
add_library(oic_codec INTERFACE)
add_library(oic::codec ALIAS oic_codec)
target_link_libraries(oic_codec INTERFACE oic::encoders oic::ingest oic::views)

# oic::test_support: fixtures several tests need (temporary folders, voxel shapes, chunk editing). Only tests
# link it; a top-level folder of its own, beside the layers rather than in one, as every layer's tests use it.
add_library(oic_test_support STATIC test_folder.cc test_shapes.cc test_chunks.cc)
add_library(oic::test_support ALIAS oic_test_support)
oic_target_defaults(oic_test_support)
target_link_libraries(oic_test_support PUBLIC oic::decoder GTest::gtest)

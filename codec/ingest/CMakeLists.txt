# Real assets -> voxels. oic::ingest_base (whole-file reading, camera JSON) depends on nothing heavy, so oicdec
# links it; oic::ingest (PLY, PCD, meshes through assimp, DIBR rigs, voxelizer) is the only library that links
# assimp, and liblzf (PCD's binary_compressed).
oic_sources(ingest_sources ingest_tests ${CMAKE_CURRENT_SOURCE_DIR})
set(ingest_base_sources ${CMAKE_CURRENT_SOURCE_DIR}/file_io.cc ${CMAKE_CURRENT_SOURCE_DIR}/camera_json.cc)
list(REMOVE_ITEM ingest_sources ${ingest_base_sources})

add_library(oic_ingest_base ${ingest_base_sources})
add_library(oic::ingest_base ALIAS oic_ingest_base)
oic_target_defaults(oic_ingest_base)
target_link_libraries(oic_ingest_base PUBLIC oic::decoder PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(oic_ingest_base PROPERTIES OUTPUT_NAME oicingestbase)

add_library(oic_ingest ${ingest_sources})
add_library(oic::ingest ALIAS oic_ingest)
oic_target_defaults(oic_ingest)
target_link_libraries(oic_ingest PUBLIC oic::ingest_base oic::encoders oic::decoder
                                 PRIVATE glm::glm assimp::assimp PkgConfig::OIIO PNG::PNG PkgConfig::TURBOJPEG
                                         ZLIB::ZLIB Threads::Threads liblzf::liblzf)
set_target_properties(oic_ingest PROPERTIES OUTPUT_NAME oicingest)

if(OIC_BUILD_TESTS)
  # The PLY reader's tests write their files with the tools' PLY writer; the PCD reader's compress theirs.
  oic_add_test_binary(ingest_tests SOURCES ${ingest_tests} LIBS oic::ingest oic_ply_writer PkgConfig::OIIO
                      glm::glm ZLIB::ZLIB liblzf::liblzf)
endif()

# Real assets -> voxels. oic::ingest_base (whole-file reading, camera JSON, the PLY point-cloud reader) depends on
# nothing heavy, so oicdec links it (camera files, --compare's reference); oic::ingest (PCD, OBJ, other meshes
# through assimp, DIBR rigs, image files, voxelizer) is the only library that links assimp, and liblzf (PCD's
# binary_compressed). OpenImageIO is linked by none: only by oic_oiio.so, which image_reader.cc loads at run time.
oic_sources(ingest_sources ingest_tests ${CMAKE_CURRENT_SOURCE_DIR})
set(ingest_base_sources ${CMAKE_CURRENT_SOURCE_DIR}/file_io.cc ${CMAKE_CURRENT_SOURCE_DIR}/camera_json.cc
                        ${CMAKE_CURRENT_SOURCE_DIR}/ply_reader.cc)
list(REMOVE_ITEM ingest_sources ${ingest_base_sources})

# The PLY reader's PointCloud holds codec/encoders' Rgba8.
oic_add_library(ingest_base SOURCES ${ingest_base_sources} PUBLIC oic::encoders oic::decoder
                PRIVATE nlohmann_json::nlohmann_json)
oic_add_library(ingest SOURCES ${ingest_sources} PUBLIC oic::ingest_base oic::encoders oic::decoder
                PRIVATE glm::glm assimp::assimp OpenEXR::OpenEXRCore ZLIB::ZLIB Threads::Threads liblzf::liblzf
                        ${CMAKE_DL_LIBS})
set_target_properties(oic_ingest PROPERTIES OUTPUT_NAME oicingest)
# Where an installed program finds oic_oiio.so: relative to its own folder, so an install can move.
file(RELATIVE_PATH oic_oiio_module_relative_dir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/oic)
set_property(SOURCE image_reader.cc APPEND PROPERTY COMPILE_DEFINITIONS
             OIC_OIIO_MODULE_RELATIVE_DIR="${oic_oiio_module_relative_dir}")

# oic_oiio.so: every image format image_reader does not read itself, through OpenImageIO (oiio_module.h).
add_library(oic_oiio MODULE oiio_module/oic_oiio.cc)
oic_target_defaults(oic_oiio)
target_link_libraries(oic_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(oic_oiio PROPERTIES PREFIX "" SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${OIC_OIIO_MODULE_BUILD_DIR}
                                          CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(OIC_BUILD_TESTS)
  # The PLY reader's tests write their files with the tools' PLY writer; the PCD reader's compress theirs.
  oic_add_test_binary(ingest_tests SOURCES ${ingest_tests} LIBS oic::ingest oic_ply_writer oic::test_support PkgConfig::OIIO
                      PkgConfig::TURBOJPEG glm::glm ZLIB::ZLIB liblzf::liblzf)
  add_dependencies(ingest_tests oic_oiio)  # formats beyond PNG, JPEG and OpenEXR
endif()

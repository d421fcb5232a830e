# The tools' libraries are built whatever OIC_BUILD_TOOLS says: tests link them too.
add_library(oic_ply_writer STATIC ply_writer.cc)
oic_target_defaults(oic_ply_writer)
target_link_libraries(oic_ply_writer PUBLIC oic::encoders oic::decoder)

add_library(oic_tool_support STATIC tool_support.cc output_files.cc)
oic_target_defaults(oic_tool_support)
target_link_libraries(oic_tool_support PUBLIC oic::decoder PRIVATE oic::ingest_base)

# A decoded stream's voxels, coloured as the decoder colours them, as PLY: oicdec -o and --compare, oicenc
# --reconstructed (byte for byte oicdec's, comment and version included).
add_library(oic_voxel_ply STATIC voxel_ply.cc)
oic_target_defaults(oic_voxel_ply)
target_link_libraries(oic_voxel_ply PUBLIC oic_tool_support oic::decoder oic::encoders PRIVATE oic_ply_writer)
target_compile_definitions(oic_voxel_ply PRIVATE OIC_VERSION="${PROJECT_VERSION}")

# pc_error-style quality metrics of a decoded cloud against its reference (oicdec --compare,
# bench/cloud_compare; docs/quality-metrics.md).
add_library(oic_cloud_metrics STATIC cloud_metrics.cc)
oic_target_defaults(oic_cloud_metrics)
target_link_libraries(oic_cloud_metrics PUBLIC oic::decoder oic::encoders)

# oicdec --render: the option specs and the frame files (PNG, EXR through OpenEXRCore).
add_library(oic_render_tool STATIC render_options.cc frame_output.cc)
oic_target_defaults(oic_render_tool)
target_link_libraries(oic_render_tool PUBLIC oic::renderer oic::decoder
                                      PRIVATE oic_tool_support oic::encoders OpenEXR::OpenEXRCore)

if(OIC_BUILD_TESTS)
  # Frames are read back with OpenImageIO, an independent reader, and with ingest's own OpenEXRCore reader.
  oic_add_test_binary(tools_tests SOURCES render_options_test.cc tool_support_test.cc cloud_metrics_test.cc
                      LIBS oic_render_tool oic::test_support oic_tool_support oic_cloud_metrics oic::encoders
                           oic::ingest PkgConfig::OIIO)
endif()

if(NOT OIC_BUILD_TOOLS)
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)

add_executable(oicenc oicenc.cc)
oic_target_defaults(oicenc)
target_link_libraries(oicenc PRIVATE oic::views oic::ingest oic::encoders oic_tool_support oic_voxel_ply
                                     CLI11::CLI11)
target_compile_definitions(oicenc PRIVATE OIC_VERSION="${PROJECT_VERSION}")
add_dependencies(oicenc oic_oiio)  # textures beyond PNG, JPEG and OpenEXR, loaded beside oicenc

# No ingest library here: oicdec starts without assimp (docs/performance.md, start-up); ingest_base brings the
# camera files and --compare's PLY reader.
add_executable(oicdec oicdec.cc)
oic_target_defaults(oicdec)
target_link_libraries(oicdec PRIVATE oic::decoder oic::encoders oic::ingest_base oic::renderer oic_render_tool
                                     oic_voxel_ply oic_cloud_metrics oic_tool_support CLI11::CLI11)
target_compile_definitions(oicdec PRIVATE OIC_VERSION="${PROJECT_VERSION}")
# Only the shared libraries oicdec uses become start-up dependencies: oic::encoders brings libaom to the link
# line, and oicdec encodes no AV1 (Debian's GCC links --as-needed by default, clang does not).
target_link_options(oicdec PRIVATE "LINKER:--as-needed")
# libstdc++ linked in, and only the parts used (its archive has a section per function): the shared library
# costs oicdec about 1 MiB of start-up memory and a fifth of its start-up time (docs/performance.md). Safe
# because oicdec loads no C++ shared library (OpenEXRCore, libpng, libjpeg-turbo and zlib are C), so one C++
# runtime is in the process; ctest tools_dependencies checks that. Not with sanitizers, whose runtimes expect
# the shared one.
set(OIC_OICDEC_STATIC_LIBSTDCXX OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT OIC_SANITIZE AND NOT OIC_ENABLE_FUZZERS)
  set(OIC_OICDEC_STATIC_LIBSTDCXX ON)
  target_link_options(oicdec PRIVATE -static-libstdc++ -static-libgcc "LINKER:--gc-sections")
endif()

install(TARGETS oicenc oicdec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(OIC_BUILD_TESTS)
  # ctest tools_dependencies: what the tools and the format libraries need at start-up (DT_NEEDED): neither tool
  # OpenImageIO or OpenEXR's C++ libraries, oicdec no assimp either (nor, with libstdc++ linked in, any library
  # that brings the shared libstdc++), and the probe, which links oic::encoders (and so oic::decoder) alone, none
  # of them.
  add_executable(link_probe ${PROJECT_SOURCE_DIR}/conformance/link_probe.cc)
  oic_target_defaults(link_probe)
  target_link_libraries(link_probe PRIVATE oic::encoders oic::decoder)
  target_link_options(link_probe PRIVATE "LINKER:--no-as-needed")
  add_test(NAME tools_dependencies
           COMMAND ${CMAKE_COMMAND} -DREADELF=${CMAKE_READELF} -DOICDEC=$<TARGET_FILE:oicdec>
                   -DOICENC=$<TARGET_FILE:oicenc> -DPROBE=$<TARGET_FILE:link_probe>
                   -DOICDEC_STATIC_LIBSTDCXX=${OIC_OICDEC_STATIC_LIBSTDCXX}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_dependencies.cmake)
endif()

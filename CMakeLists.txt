cmake_minimum_required(VERSION 3.25)
project(oic VERSION 0.1.0 DESCRIPTION "MPEG-4 AFX OctreeImage codec, decoder and renderer" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OIC_BUILD_TESTS "Build the unit and conformance tests" ON)
option(OIC_BUILD_TOOLS "Build the oicenc and oicdec tools" ON)
option(OIC_BUILD_BENCH "Build the Google Benchmark benchmarks" ON)
option(OIC_ENABLE_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(OIC_WERROR "Treat compiler warnings as errors" OFF)
set(OIC_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

include(cmake/oic_target_defaults.cmake)
include(GNUInstallDirs)
# oic_oiio.so: beside oicenc and oicdec in the build tree (where the tools look first, then tests through the
# OIC_OIIO_MODULE environment variable), in LIBDIR/oic when installed.
set(OIC_OIIO_MODULE_BUILD_DIR ${PROJECT_BINARY_DIR}/tools)
set(OIC_OIIO_MODULE_PATH ${OIC_OIIO_MODULE_BUILD_DIR}/oic_oiio.so)
set(OIC_OIIO_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/oic)
if(OIC_ENABLE_FUZZERS)
  # Coverage instrumentation for the libraries the fuzzers drive.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
# The encoder writes JPEG through libjpeg itself: TurboJPEG 2.1 cannot ask for optimized Huffman tables.
pkg_check_modules(LIBJPEG REQUIRED IMPORTED_TARGET libjpeg)
# AV1 reference images, oic's extension (docs/bitstream.md §5): dav1d decodes, libaom encodes. OFF builds a
# decoder and encoder that report AV1 as unsupported.
option(OIC_WITH_AV1 "AV1 reference images (dav1d to decode, libaom to encode)" ON)
if(OIC_WITH_AV1)
  pkg_check_modules(DAV1D REQUIRED IMPORTED_TARGET dav1d)
  pkg_check_modules(AOM REQUIRED IMPORTED_TARGET aom)
  # The decoder loads dav1d when it meets an AV1 stream (decoder/av1_decoder.cc), by the soname it was built
  # against.
  find_library(OIC_DAV1D_LIBRARY NAMES dav1d HINTS ${DAV1D_LIBRARY_DIRS} REQUIRED)
  execute_process(COMMAND ${CMAKE_READELF} -d ${OIC_DAV1D_LIBRARY} OUTPUT_VARIABLE dav1d_dynamic
                  RESULT_VARIABLE dav1d_readelf)
  string(REGEX MATCH "Library soname: \\[([^]]+)\\]" dav1d_soname_line "${dav1d_dynamic}")
  set(OIC_DAV1D_SONAME "${CMAKE_MATCH_1}")
  if(NOT dav1d_readelf EQUAL 0 OR OIC_DAV1D_SONAME STREQUAL "")
    message(FATAL_ERROR "cannot read the soname of ${OIC_DAV1D_LIBRARY} with ${CMAKE_READELF}")
  endif()
  message(STATUS "AV1: dav1d loaded at run time as ${OIC_DAV1D_SONAME}, libaom linked")
endif()
find_package(glm CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
# Debian 12's OpenImageIO CMake config names /usr/include/opencv4; its pkg-config module works as is. Only the
# run-time module oic_oiio.so and tests link it (codec/ingest/image_reader.h).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# EXR through OpenEXRCore, the C library: the C++ Imf libraries would cost the tools start-up (docs/performance.md).
find_package(OpenEXR CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
# PCD's binary_compressed data (codec/ingest). Debian's liblzf-dev ships a CMake config: liblzf::liblzf.
find_package(liblzf CONFIG REQUIRED)

if(OIC_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(decoder)
add_subdirectory(codec)
add_subdirectory(renderer)
add_subdirectory(tools)  # its libraries always; oicenc and oicdec with OIC_BUILD_TOOLS
if(OIC_BUILD_TESTS)
  add_subdirectory(testing)  # oic::test_support, the fixtures several tests share
  add_subdirectory(conformance)
  # Every source as .clang-format has it (clang-format 14): CI fails on a formatting difference.
  add_test(NAME source_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format)
  # No folder includes upward, and heavy libraries stay where docs/architecture.md puts them.
  add_test(NAME source_layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P
                                        ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
endif()
if(OIC_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
if(OIC_ENABLE_FUZZERS)
  add_subdirectory(fuzz)
endif()

# cmake --install: liboic.so, oic/oic.h and oic/oic.hpp, the tools, the CMake package and oic.pc.
include(cmake/oic_install.cmake)
if(OIC_BUILD_TESTS)
  oic_add_package_test()
endif()

oic_sources(decoder_sources decoder_tests ${CMAKE_CURRENT_SOURCE_DIR})

# What both builds of the decoder's sources need besides them: libpng and libjpeg-turbo behind the image adapter
# (decoder/image_decoder.*), and dav1d's headers (decoder/av1_decoder.cc loads the library itself when an AV1
# stream needs it).
function(oic_decoder_dependencies target)
  target_link_libraries(${target} PRIVATE ZLIB::ZLIB PNG::PNG PkgConfig::TURBOJPEG Threads::Threads)
  target_compile_definitions(${target} PRIVATE OIC_VERSION="${PROJECT_VERSION}"
                                               OIC_HAVE_DAV1D=$<BOOL:${OIC_WITH_AV1}>)
  if(OIC_WITH_AV1)
    target_include_directories(${target} SYSTEM PRIVATE ${DAV1D_INCLUDE_DIRS})
    target_compile_definitions(${target} PRIVATE OIC_DAV1D_SONAME="${OIC_DAV1D_SONAME}")
    target_link_libraries(${target} PRIVATE ${CMAKE_DL_LIBS})
  endif()
endfunction()

oic_add_library(decoder SOURCES ${decoder_sources})
oic_decoder_dependencies(oic_decoder)
target_include_directories(oic_decoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

# liboic.so: the C API (include/oic/oic.h) and the decoder behind it, for embedders. The same sources compiled
# again, position independent with hidden visibility; the version script exports only oic_* (hidden visibility
# alone would still export the std:: template instances libstdc++ marks default).
set(oic_exports_map ${PROJECT_SOURCE_DIR}/cmake/oic_exports.map)
add_library(oic SHARED ${decoder_sources})
add_library(oic::oic ALIAS oic)
oic_target_defaults(oic)
# The C API asks nothing of its users' compiler: the C++ standard stays the library's own.
set_property(TARGET oic PROPERTY INTERFACE_COMPILE_FEATURES)
target_include_directories(oic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
oic_decoder_dependencies(oic)
target_link_options(oic PRIVATE "LINKER:--version-script=${oic_exports_map}")
if(NOT OIC_SANITIZE AND NOT OIC_ENABLE_FUZZERS)
  # Every dependency named at link time. Not with sanitizers: their runtime comes with the executable.
  target_link_options(oic PRIVATE "LINKER:--no-undefined")
endif()
if(OIC_SANITIZE)
  # A sanitized liboic needs its sanitizer runtime in the executable; its users (in-tree, or through the
  # installed package and oic.pc) link it. clang's C driver leaves out the runtime's C++ half, which liboic's
  # C++ checks (-fsanitize=vptr) need, and that half needs libstdc++ on the link line.
  target_link_options(oic INTERFACE -fsanitize=${OIC_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_link_options(oic INTERFACE -fsanitize-link-c++-runtime)
    target_link_libraries(oic INTERFACE stdc++)
  endif()
endif()
set_target_properties(oic PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${oic_exports_map})

if(OIC_BUILD_TESTS)
  oic_add_test_binary(decoder_tests SOURCES ${decoder_tests} LIBS oic::decoder oic::test_support)

  # liboic.so exports the API's functions and nothing else, has soname liboic.so.<major>, and needs neither
  # OpenImageIO nor assimp.
  add_test(NAME liboic_exports
           COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:oic> -DSONAME=$<TARGET_SONAME_FILE_NAME:oic>
                   -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/include/oic/oic.h -DNM=${CMAKE_NM} -DREADELF=${CMAKE_READELF}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_exports.cmake)

  # The C API suite (conformance/c_api_test.cc, c_api_check.c) once more, against liboic.so instead of the
  # static decoder: liboic.so comes first on the link line, so the oic_* calls bind to it (the test checks that
  # with dladdr); the encoder (static) only makes the streams.
  add_executable(liboic_tests ${PROJECT_SOURCE_DIR}/conformance/c_api_test.cc
                              ${PROJECT_SOURCE_DIR}/conformance/c_api_check.c)
  oic_target_defaults(liboic_tests)
  target_link_libraries(liboic_tests PRIVATE oic::oic oic::codec oic::test_support GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
  target_compile_definitions(liboic_tests PRIVATE OIC_TEST_SHARED_LIBRARY=1 OIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             OIC_TEST_VERSION="${PROJECT_VERSION}")
  gtest_discover_tests(liboic_tests TEST_PREFIX "liboic." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

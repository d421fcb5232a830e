# The conformance suite's definition (bitstreams/README.md): the streams, their canonical decoded forms and the
# manifests, shared by the generator and the tests.
add_library(oic_conformance STATIC conformance_streams.cc sha256.cc)
oic_target_defaults(oic_conformance)
target_link_libraries(oic_conformance PUBLIC oic::codec oic::decoder nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::TURBOJPEG)  # a CMYK JPEG for the malformed corpus

# make_conformance --out bitstreams rebuilds the suite (a deliberate format change only); --check compares.
add_executable(make_conformance make_conformance.cc)
oic_target_defaults(make_conformance)
target_link_libraries(make_conformance PRIVATE oic_conformance)
add_test(NAME make_conformance_check COMMAND make_conformance --check "${PROJECT_SOURCE_DIR}/bitstreams")

file(GLOB conformance_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
# c_api_check.c is plain C: it proves oic/oic.h compiles as C. OpenImageIO reads the tools' EXR frames back.
oic_add_test_binary(conformance_tests SOURCES ${conformance_tests} c_api_check.c LIBS oic_conformance oic::codec oic_ply_writer oic::test_support
                    oic::decoder oic::renderer nlohmann_json::nlohmann_json liblzf::liblzf PkgConfig::OIIO)
if(TARGET conformance_tests AND OIC_BUILD_TOOLS)
  add_dependencies(conformance_tests oicenc oicdec)
  target_compile_definitions(conformance_tests PRIVATE OIC_OICENC="$<TARGET_FILE:oicenc>"
                                                       OIC_OICDEC="$<TARGET_FILE:oicdec>")
endif()

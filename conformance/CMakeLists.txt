file(GLOB conformance_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
# c_api_check.c is plain C: it proves oic/oic.h compiles as C.
oic_add_test_binary(conformance_tests SOURCES ${conformance_tests} c_api_check.c LIBS oic::codec oic::decoder oic::renderer
                    nlohmann_json::nlohmann_json)
if(TARGET conformance_tests AND OIC_BUILD_TOOLS)
  add_dependencies(conformance_tests oicenc oicdec)
  target_compile_definitions(conformance_tests PRIVATE OIC_OICENC="$<TARGET_FILE:oicenc>"
                                                       OIC_OICDEC="$<TARGET_FILE:oicdec>")
endif()

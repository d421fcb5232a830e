add_library(oic_tool_support STATIC tool_support.cc)
oic_target_defaults(oic_tool_support)
target_link_libraries(oic_tool_support PUBLIC oic::decoder PRIVATE oic::codec)

# oicdec --render: the option specs and the frame files (PNG, EXR through OpenImageIO).
add_library(oic_render_tool STATIC render_options.cc frame_output.cc)
oic_target_defaults(oic_render_tool)
target_link_libraries(oic_render_tool PUBLIC oic::renderer oic::decoder PRIVATE oic::codec PkgConfig::OIIO)

add_executable(oicenc oicenc.cc)
oic_target_defaults(oicenc)
target_link_libraries(oicenc PRIVATE oic::codec oic_tool_support CLI11::CLI11)
target_compile_definitions(oicenc PRIVATE OIC_VERSION="${PROJECT_VERSION}")

add_executable(oicdec oicdec.cc)
oic_target_defaults(oicdec)
target_link_libraries(oicdec PRIVATE oic::decoder oic::codec oic::renderer oic_render_tool oic_tool_support
                                     CLI11::CLI11)
target_compile_definitions(oicdec PRIVATE OIC_VERSION="${PROJECT_VERSION}")

if(OIC_BUILD_TESTS)
  oic_add_test_binary(tools_tests SOURCES render_options_test.cc LIBS oic_render_tool oic::codec PkgConfig::OIIO)
endif()

install(TARGETS oicenc oicdec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

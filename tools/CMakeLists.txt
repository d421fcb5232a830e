# The tools' libraries are built whatever OIC_BUILD_TOOLS says: tests link them too.
add_library(oic_ply_writer STATIC ply_writer.cc)
oic_target_defaults(oic_ply_writer)
target_link_libraries(oic_ply_writer PUBLIC oic::encoders oic::decoder)

add_library(oic_tool_support STATIC tool_support.cc output_files.cc)
oic_target_defaults(oic_tool_support)
target_link_libraries(oic_tool_support PUBLIC oic::decoder PRIVATE oic::ingest_base)

# oicdec --render: the option specs and the frame files (PNG, EXR through OpenImageIO).
add_library(oic_render_tool STATIC render_options.cc frame_output.cc)
oic_target_defaults(oic_render_tool)
target_link_libraries(oic_render_tool PUBLIC oic::renderer oic::decoder PRIVATE oic_tool_support oic::encoders PkgConfig::OIIO)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(tools_tests SOURCES render_options_test.cc tool_support_test.cc LIBS oic_render_tool
                      oic_tool_support oic::encoders PkgConfig::OIIO)
endif()

if(NOT OIC_BUILD_TOOLS)
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)

add_executable(oicenc oicenc.cc)
oic_target_defaults(oicenc)
target_link_libraries(oicenc PRIVATE oic::views oic::ingest oic::encoders oic_tool_support CLI11::CLI11)
target_compile_definitions(oicenc PRIVATE OIC_VERSION="${PROJECT_VERSION}")

# No ingest library here: oicdec starts without assimp (docs/performance.md, start-up).
add_executable(oicdec oicdec.cc)
oic_target_defaults(oicdec)
target_link_libraries(oicdec PRIVATE oic::decoder oic::encoders oic::ingest_base oic::renderer oic_render_tool
                                     oic_ply_writer oic_tool_support CLI11::CLI11)
target_compile_definitions(oicdec PRIVATE OIC_VERSION="${PROJECT_VERSION}")

install(TARGETS oicenc oicdec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_library(oic_tool_support STATIC tool_support.cc)
oic_target_defaults(oic_tool_support)
target_link_libraries(oic_tool_support PUBLIC oic::decoder PRIVATE oic::codec)

add_executable(oicenc oicenc.cc)
oic_target_defaults(oicenc)
target_link_libraries(oicenc PRIVATE oic::codec oic_tool_support CLI11::CLI11)
target_compile_definitions(oicenc PRIVATE OIC_VERSION="${PROJECT_VERSION}")

add_executable(oicdec oicdec.cc)
oic_target_defaults(oicdec)
target_link_libraries(oicdec PRIVATE oic::decoder oic::codec oic::renderer oic_tool_support CLI11::CLI11)
target_compile_definitions(oicdec PRIVATE OIC_VERSION="${PROJECT_VERSION}")

oic_sources(decoder_sources decoder_tests ${CMAKE_CURRENT_SOURCE_DIR})
add_library(oic_decoder ${decoder_sources})
add_library(oic::decoder ALIAS oic_decoder)
oic_target_defaults(oic_decoder)
target_include_directories(oic_decoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# libpng and libjpeg-turbo only behind the image adapter (decoder/image_decoder.*).
target_link_libraries(oic_decoder PRIVATE ZLIB::ZLIB PNG::PNG PkgConfig::TURBOJPEG Threads::Threads)
target_compile_definitions(oic_decoder PRIVATE OIC_VERSION="${PROJECT_VERSION}")
set_target_properties(oic_decoder PROPERTIES OUTPUT_NAME oicdecoder)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(decoder_tests SOURCES ${decoder_tests} LIBS oic::decoder)
endif()

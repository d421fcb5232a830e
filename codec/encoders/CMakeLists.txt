# The encoder halves of the format: links the decoder (shared model code), libpng, libjpeg-turbo and zlib only.
oic_sources(encoders_sources encoders_tests ${CMAKE_CURRENT_SOURCE_DIR})
add_library(oic_encoders ${encoders_sources})
add_library(oic::encoders ALIAS oic_encoders)
oic_target_defaults(oic_encoders)
target_link_libraries(oic_encoders PUBLIC oic::decoder PRIVATE PNG::PNG PkgConfig::TURBOJPEG ZLIB::ZLIB
                                                               Threads::Threads)
set_target_properties(oic_encoders PROPERTIES OUTPUT_NAME oicencoders)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(encoders_tests SOURCES ${encoders_tests} LIBS oic::encoders ZLIB::ZLIB oic::test_support)
endif()

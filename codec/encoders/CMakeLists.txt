# The encoder halves of the format: links the decoder (shared model code), libpng, libjpeg-turbo, zlib and
# (OIC_WITH_AV1) libaom only.
oic_sources(encoders_sources encoders_tests ${CMAKE_CURRENT_SOURCE_DIR})
oic_add_library(encoders SOURCES ${encoders_sources} PUBLIC oic::decoder
                PRIVATE PNG::PNG PkgConfig::LIBJPEG ZLIB::ZLIB Threads::Threads)
if(OIC_WITH_AV1)
  target_link_libraries(oic_encoders PRIVATE PkgConfig::AOM)
endif()
target_compile_definitions(oic_encoders PRIVATE OIC_HAVE_AOM=$<BOOL:${OIC_WITH_AV1}>)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(encoders_tests SOURCES ${encoders_tests} LIBS oic::encoders ZLIB::ZLIB oic::test_support)
endif()

oic_sources(codec_sources codec_tests ${CMAKE_CURRENT_SOURCE_DIR})
add_library(oic_codec ${codec_sources})
add_library(oic::codec ALIAS oic_codec)
oic_target_defaults(oic_codec)
target_link_libraries(oic_codec PUBLIC oic::decoder PRIVATE glm::glm assimp::assimp PkgConfig::OIIO PNG::PNG PkgConfig::TURBOJPEG ZLIB::ZLIB
                                                            nlohmann_json::nlohmann_json
                                                            Threads::Threads)
set_target_properties(oic_codec PROPERTIES OUTPUT_NAME oiccodec)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(codec_tests SOURCES ${codec_tests} LIBS oic::codec glm::glm ZLIB::ZLIB)
endif()

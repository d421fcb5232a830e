# Reference views of an ingested scene: the rasterizer, camera rigs and the OctreeImage builder.
oic_sources(views_sources views_tests ${CMAKE_CURRENT_SOURCE_DIR})
oic_add_library(views SOURCES ${views_sources} PUBLIC oic::ingest oic::encoders oic::decoder
                PRIVATE glm::glm Threads::Threads)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(views_tests SOURCES ${views_tests} LIBS oic::views oic::ingest oic::test_support)
endif()

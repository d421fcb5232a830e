# Reference views of an ingested scene: the rasterizer, camera rigs and the OctreeImage builder.
oic_sources(views_sources views_tests ${CMAKE_CURRENT_SOURCE_DIR})
add_library(oic_views ${views_sources})
add_library(oic::views ALIAS oic_views)
oic_target_defaults(oic_views)
target_link_libraries(oic_views PUBLIC oic::ingest oic::encoders oic::decoder PRIVATE glm::glm Threads::Threads)
set_target_properties(oic_views PROPERTIES OUTPUT_NAME oicviews)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(views_tests SOURCES ${views_tests} LIBS oic::views oic::ingest)
endif()

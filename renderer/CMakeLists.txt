oic_sources(renderer_sources renderer_tests ${CMAKE_CURRENT_SOURCE_DIR})
oic_add_library(renderer SOURCES ${renderer_sources} PUBLIC oic::decoder PRIVATE glm::glm)

if(OIC_BUILD_TESTS)
  oic_add_test_binary(renderer_tests SOURCES ${renderer_tests} LIBS oic::renderer oic::test_support)
endif()

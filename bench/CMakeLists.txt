file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
# startup_bench runs the tools as programs: it needs their paths, not the libraries (below).
list(REMOVE_ITEM bench_sources "${CMAKE_CURRENT_SOURCE_DIR}/startup_bench.cc")
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  oic_target_defaults(${name})
  target_link_libraries(${name} PRIVATE oic::codec oic_ply_writer oic::decoder oic::renderer benchmark::benchmark ZLIB::ZLIB)
  target_compile_definitions(${name} PRIVATE OIC_SHARED_MODELS_DIR="${OIC_SHARED_MODELS_DIR}")
endforeach()

# Static and tiny, so that its children's peak RSS is their own (startup_probe.c).
add_executable(startup_probe startup_probe.c)
target_compile_options(startup_probe PRIVATE -Wall -Wextra $<$<BOOL:${OIC_WERROR}>:-Werror>)
target_link_options(startup_probe PRIVATE -static)
add_executable(startup_bench startup_bench.cc)
oic_target_defaults(startup_bench)
target_link_libraries(startup_bench PRIVATE oic::encoders)
add_dependencies(startup_bench startup_probe)
target_compile_definitions(startup_bench PRIVATE OIC_BENCH_PROBE="$<TARGET_FILE:startup_probe>"
                                             OIC_SHARED_MODELS_DIR="${OIC_SHARED_MODELS_DIR}")
if(OIC_BUILD_TOOLS)
  add_dependencies(startup_bench oicenc oicdec)
  target_compile_definitions(startup_bench PRIVATE OIC_BENCH_OICDEC="$<TARGET_FILE:oicdec>"
                                                   OIC_BENCH_OICENC="$<TARGET_FILE:oicenc>")
else()
  target_compile_definitions(startup_bench PRIVATE OIC_BENCH_OICDEC="" OIC_BENCH_OICENC="")
endif()

# Another codec's decoded cloud (TMC13's) against its reference, by oicdec --compare's metrics.
add_executable(cloud_compare cloud_compare.cc)
oic_target_defaults(cloud_compare)
target_link_libraries(cloud_compare PRIVATE oic_cloud_metrics oic::ingest_base)
if(TARGET conformance_tests AND OIC_BUILD_TOOLS)
  # tools_test.cc checks it against oicdec --compare on the same clouds.
  add_dependencies(conformance_tests cloud_compare)
  target_compile_definitions(conformance_tests PRIVATE OIC_CLOUD_COMPARE="$<TARGET_FILE:cloud_compare>")
endif()

# libFuzzer targets (fuzz/README.md): configure with CC=clang CXX=clang++ -DOIC_ENABLE_FUZZERS=ON, or run
# scripts/fuzz, which also builds the seeds and runs every target.
file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc")
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  # fuzz_common.cc holds the sanitizer default options; a source, not a library, so the linker keeps them.
  add_executable(${name} ${src} fuzz_common.cc)
  oic_target_defaults(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE oic::encoders oic::decoder)
endforeach()
# The PCD reader lives in ingest; its target writes PCD files too (codec/ingest/pcd_test_writer.h, LZF).
target_link_libraries(pcd_reader_fuzzer PRIVATE oic::ingest liblzf::liblzf)
# So does the OBJ reader.
target_link_libraries(obj_reader_fuzzer PRIVATE oic::ingest)

# Splits streams into per-target seeds and encodes the streams with images the corpora need.
add_executable(oic_fuzz_seeds make_seeds.cc fuzz_common.cc)
oic_target_defaults(oic_fuzz_seeds)
target_link_libraries(oic_fuzz_seeds PRIVATE oic::codec oic::decoder PNG::PNG PkgConfig::TURBOJPEG liblzf::liblzf)

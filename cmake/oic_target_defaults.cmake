# Warnings, sanitizers and include roots shared by every oic target.
set(OIC_SHARED_MODELS_DIR "${CMAKE_SOURCE_DIR}/../shared/models" CACHE PATH
    "Folder of the shared real models used by benchmarks and model tests (optional)")

function(oic_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                             $<$<BOOL:${OIC_WERROR}>:-Werror>)
  endif()
  # GCC 12's SLP vectorizer drops double -> float -> double roundings of adjacent array elements at -O2
  # (wrong code: codec/encoders/compiler_sanity_test.cc reproduces it); keep every build type bit-identical.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -fno-tree-slp-vectorize)
  endif()
  if(OIC_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${OIC_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${OIC_SANITIZE})
  endif()
endfunction()

# A library's sources are its *.cc files that are not tests; its tests are the *_test.cc beside them.
function(oic_sources out_lib out_tests dir)
  file(GLOB all CONFIGURE_DEPENDS "${dir}/*.cc")
  file(GLOB tests CONFIGURE_DEPENDS "${dir}/*_test.cc")
  if(tests)
    list(REMOVE_ITEM all ${tests})
  endif()
  set(${out_lib} ${all} PARENT_SCOPE)
  set(${out_tests} ${tests} PARENT_SCOPE)
endfunction()

# One gtest binary per folder, registered with ctest.
function(oic_add_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  oic_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE OIC_SHARED_MODELS_DIR="${OIC_SHARED_MODELS_DIR}"
                                             OIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Test binaries live outside build/tools, so they find oic_oiio.so through the variable.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "OIC_OIIO_MODULE=${OIC_OIIO_MODULE_PATH}")
endfunction()

# A folder's static library oic_NAME (alias oic::NAME, file liboicNAME.a without underscores) with the defaults:
#   oic_add_library(NAME SOURCES ... [PUBLIC targets...] [PRIVATE targets...])
function(oic_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(oic_${name} ${ARG_SOURCES})
  add_library(oic::${name} ALIAS oic_${name})
  oic_target_defaults(oic_${name})
  target_link_libraries(oic_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  string(REPLACE "_" "" file_name "oic${name}")
  set_target_properties(oic_${name} PROPERTIES OUTPUT_NAME ${file_name})
endfunction()

# ctest tools_dependencies: the shared libraries oicdec, oicenc and the format libraries need at start-up (their
# DT_NEEDED entries) leave out the expensive ones (docs/performance.md, start-up). OpenImageIO (some 260 libraries
# with it on Debian 12) only ever comes through the run-time module oic_oiio.so; OpenEXR only as its C library
# OpenEXRCore, not the C++ Imf/Iex/IlmThread/Imath ones; assimp only in oicenc; dav1d never (the decoder loads it
# when it meets an AV1 image) and libaom only in oicenc.
#   cmake -DREADELF=readelf -DOICDEC=oicdec -DOICENC=oicenc -DPROBE=link_probe [-DOICDEC_STATIC_LIBSTDCXX=ON]
#         -P check_dependencies.cmake
# PROBE is a program that links oic::encoders and oic::decoder alone (conformance/link_probe.cc).
cmake_minimum_required(VERSION 3.25)
foreach(var READELF OICDEC OICENC PROBE)
  if(NOT ${var})
    message(FATAL_ERROR "check_dependencies: ${var} is not set")
  endif()
endforeach()

set(cpp_openexr "libOpenEXR-|libOpenEXRUtil-|libIex-|libIlmThread-|libImath-")
# program, then the pattern of library names it must not need.
set(rules
  "${OICDEC}" "libOpenImageIO|libassimp|libdav1d|libaom|${cpp_openexr}"
  "${OICENC}" "libOpenImageIO|${cpp_openexr}"
  "${PROBE}" "libOpenImageIO|libassimp|libOpenEXR")
list(LENGTH rules count)
math(EXPR last "${count} - 1")
set(failures "")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET rules ${i} program)
  list(GET rules ${j} forbidden)
  execute_process(COMMAND ${READELF} -d ${program} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_dependencies: ${READELF} -d ${program} failed (${rc})")
  endif()
  string(REGEX MATCHALL "Shared library: \\[[^]]*\\]" needed "${dynamic}")
  set(names "")
  foreach(entry IN LISTS needed)
    string(REGEX REPLACE "Shared library: \\[([^]]*)\\]" "\\1" name "${entry}")
    list(APPEND names ${name})
    if(name MATCHES "^(${forbidden})")
      string(APPEND failures "\n  ${program} needs ${name}")
    endif()
  endforeach()
  list(JOIN names " " joined)
  message(STATUS "${program}: ${joined}")
endforeach()
# oicdec with libstdc++ linked in must not load the shared one through any library: two C++ runtimes in one
# process. The loader's view (ldd) covers what the libraries need in turn.
if(OICDEC_STATIC_LIBSTDCXX)
  execute_process(COMMAND ldd ${OICDEC} OUTPUT_VARIABLE closure RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_dependencies: ldd ${OICDEC} failed (${rc})")
  endif()
  if(closure MATCHES "libstdc\\+\\+")
    string(APPEND failures "\n  ${OICDEC} links libstdc++ statically but loads the shared one:\n${closure}")
  endif()
endif()
if(failures)
  message(FATAL_ERROR "check_dependencies: a start-up dependency that must not be there:${failures}")
endif()

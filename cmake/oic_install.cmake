# cmake --install: liboic.so (the C API) with its headers, the tools, the CMake package (oic::oic) and oic.pc.
# Only the shared library is installed: a static archive of the decoder would hand its users libstdc++,
# libpng, libjpeg-turbo and zlib to link, and every internal C++ symbol; in-tree C++ code links oic::decoder.
include(CMakePackageConfigHelpers)

set(OIC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/oic)

# The include directory comes from the target's INSTALL_INTERFACE (decoder/CMakeLists.txt).
install(TARGETS oic EXPORT oicTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/decoder/include/oic/oic.h ${PROJECT_SOURCE_DIR}/decoder/include/oic/oic.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oic)
# With the tools, the OpenImageIO module they load at run time (codec/ingest/image_reader.h); they find it
# relative to their own folder.
if(OIC_BUILD_TOOLS)
  install(TARGETS oic_oiio LIBRARY DESTINATION ${OIC_OIIO_MODULE_INSTALL_DIR})
endif()
# Installed as oic::oic; the in-tree ALIAS targets (oic::decoder, oic::encoders, oic::ingest, oic::views, oic::renderer) are not exported.
install(EXPORT oicTargets NAMESPACE oic:: FILE oicTargets.cmake DESTINATION ${OIC_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/oicConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/oicConfig.cmake INSTALL_DESTINATION ${OIC_INSTALL_CMAKEDIR})
# The soname's major version is the ABI: any 0.x satisfies find_package(oic 0.1).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/oicConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/oicConfig.cmake ${PROJECT_BINARY_DIR}/oicConfigVersion.cmake
        DESTINATION ${OIC_INSTALL_CMAKEDIR})

# oic.pc, relocatable: its prefix is found from the .pc file's own place (pkg-config's pcfiledir), so the same
# file is right for cmake --install --prefix DIR and for DESTDIR staging.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(OIC_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(OIC_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(OIC_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH oic_pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" oic_pc_up "${oic_pc_up}")
  set(OIC_PC_PREFIX "\${pcfiledir}/${oic_pc_up}")
  set(OIC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(OIC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# A sanitized build's users must link its sanitizer runtime (decoder/CMakeLists.txt): the same flags as the
# CMake target's.
set(OIC_PC_LIBS_EXTRA "")
get_target_property(oic_interface_link_options oic INTERFACE_LINK_OPTIONS)
get_target_property(oic_interface_link_libraries oic INTERFACE_LINK_LIBRARIES)
if(oic_interface_link_options)
  foreach(option IN LISTS oic_interface_link_options)
    string(APPEND OIC_PC_LIBS_EXTRA " ${option}")
  endforeach()
endif()
if(oic_interface_link_libraries)
  foreach(library IN LISTS oic_interface_link_libraries)
    string(APPEND OIC_PC_LIBS_EXTRA " -l${library}")
  endforeach()
endif()
# The README's recipe (`cc decode.c $(pkg-config --cflags --libs oic)`) must give a program that starts: outside
# /usr the loader does not search the prefix's libdir, so the link records it (the .pc file's own libdir, wherever
# the prefix was installed).
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  string(APPEND OIC_PC_LIBS_EXTRA " -Wl,-rpath,\${libdir}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/oic.pc.in ${PROJECT_BINARY_DIR}/oic.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/oic.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ctest package_install_and_consume: installs this build into a temporary prefix and builds examples/ against
# it through find_package and through pkg-config (cmake/package_test.sh). The expected voxel count of the
# stream it decodes comes from the conformance manifest.
function(oic_add_package_test)
  set(stream valid/torus_r64_afx.oic)
  file(READ ${PROJECT_SOURCE_DIR}/bitstreams/manifest.json manifest)
  string(JSON count LENGTH "${manifest}" streams)
  math(EXPR last "${count} - 1")
  set(voxels "")
  foreach(i RANGE ${last})
    string(JSON file GET "${manifest}" streams ${i} file)
    if(file STREQUAL stream)
      string(JSON voxels GET "${manifest}" streams ${i} voxels)
    endif()
  endforeach()
  if(voxels STREQUAL "")
    message(FATAL_ERROR "bitstreams/manifest.json has no ${stream}")
  endif()
  find_program(OIC_BASH bash REQUIRED)
  add_test(NAME package_install_and_consume
           COMMAND ${OIC_BASH} ${PROJECT_SOURCE_DIR}/cmake/package_test.sh
                   --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} --cc ${CMAKE_C_COMPILER}
                   --cxx ${CMAKE_CXX_COMPILER} --generator ${CMAKE_GENERATOR} --make ${CMAKE_MAKE_PROGRAM}
                   --libdir ${CMAKE_INSTALL_LIBDIR} --version ${PROJECT_VERSION} --sanitize "${OIC_SANITIZE}"
                   --stream ${PROJECT_SOURCE_DIR}/bitstreams/${stream} --voxels ${voxels}
                   --bad ${PROJECT_SOURCE_DIR}/bitstreams/malformed/bad_crc.oic
                   --tools $<BOOL:${OIC_BUILD_TOOLS}>)
  set_tests_properties(package_install_and_consume PROPERTIES TIMEOUT 600)
endfunction()

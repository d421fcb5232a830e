# ctest source_layering: what each folder's library sources may include (docs/architecture.md, "Rules").
#   cmake -DSOURCE_DIR=<repository> -P cmake/check_layering.cmake
# A folder may include its own headers and those of the folders below it, never one above; the decoder and
# the encoders include no assimp, OpenImageIO, JSON, OpenEXR, CLI11 or GLM; OpenImageIO only in the run-time
# module (codec/ingest/oiio.h, codec/ingest/oiio_module/); libpng and libjpeg-turbo only behind the image
# adapters. Tests and test-support headers (a name with "test" in it) may include anything.

cmake_minimum_required(VERSION 3.25)

# Per folder: the project folders it may include from.
set(allowed_decoder "decoder;oic")
set(allowed_codec_encoders "decoder;codec/encoders")
set(allowed_codec_ingest "decoder;codec/encoders;codec/ingest")
set(allowed_codec_views "decoder;codec/encoders;codec/ingest;codec/views")
set(allowed_renderer "decoder;renderer")
set(allowed_tools "decoder;codec/encoders;codec/ingest;codec/views;renderer;tools")
set(project_folders decoder codec/encoders codec/ingest codec/views renderer tools conformance bench fuzz)
# Headers of heavy or optional libraries, by the first part of their path, and the folders that may not use them.
set(heavy_prefixes assimp OpenImageIO nlohmann OpenEXR CLI glm Imath)

set(failures "")
foreach(folder decoder codec/encoders codec/ingest codec/views renderer tools)
  string(REPLACE "/" "_" key "${folder}")
  set(allowed "${allowed_${key}}")
  file(GLOB_RECURSE sources RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/${folder}/*.cc" "${SOURCE_DIR}/${folder}/*.h"
       "${SOURCE_DIR}/${folder}/*.c")
  foreach(source ${sources})
    get_filename_component(name "${source}" NAME)
    if(name MATCHES "test")
      continue()
    endif()
    file(STRINGS "${SOURCE_DIR}/${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line ${includes})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*" "\\1" header "${line}")
      # A project header: its folder must be allowed.
      set(header_folder "")
      foreach(candidate ${project_folders})
        if(header MATCHES "^${candidate}/")
          set(header_folder "${candidate}")
        endif()
      endforeach()
      if(header MATCHES "^oic/")
        set(header_folder "oic")
      endif()
      if(header_folder AND NOT header_folder IN_LIST allowed)
        string(REPLACE ";" ", " allowed_text "${allowed}")
        list(APPEND failures "${source} includes ${header}: ${folder}/ may include only from ${allowed_text}")
      endif()
      # Heavy libraries: never in the decoder or the encoders; OpenImageIO only in its module; assimp, JSON
      # and OpenEXR only in ingest (and OpenEXR in the tools' frame writer).
      string(REGEX MATCH "^[^/]+" first "${header}")
      if(header MATCHES "/" AND first IN_LIST heavy_prefixes)
        set(ok FALSE)
        if(first STREQUAL "OpenImageIO")
          if(source STREQUAL "codec/ingest/oiio.h" OR source MATCHES "^codec/ingest/oiio_module/")
            set(ok TRUE)
          endif()
        elseif(first STREQUAL "glm")
          if(folder STREQUAL "renderer" OR folder STREQUAL "codec/views" OR folder STREQUAL "codec/ingest")
            set(ok TRUE)
          endif()
        elseif(first STREQUAL "CLI")
          if(folder STREQUAL "tools")
            set(ok TRUE)
          endif()
        elseif(first STREQUAL "OpenEXR" OR first STREQUAL "Imath")
          if(folder STREQUAL "codec/ingest" OR folder STREQUAL "tools")
            set(ok TRUE)
          endif()
        elseif(folder STREQUAL "codec/ingest")  # assimp, nlohmann
          set(ok TRUE)
        endif()
        if(NOT ok)
          list(APPEND failures "${source} includes ${header}: ${folder}/ may not use ${first}")
        endif()
      endif()
      # The image codecs' libraries behind the adapters only.
      if(header MATCHES "^(png|turbojpeg|jpeglib)\\.h$" AND (folder STREQUAL "decoder" OR
                                                             folder STREQUAL "codec/encoders"))
        if(NOT source MATCHES "/image_(de|en)coder\\.cc$")
          list(APPEND failures "${source} includes ${header}: only the image adapters may")
        endif()
      endif()
      # AV1: dav1d in the decoder's AV1 adapter only, libaom in the encoder's.
      if(header MATCHES "^dav1d/" AND NOT source STREQUAL "decoder/av1_decoder.cc")
        list(APPEND failures "${source} includes ${header}: only decoder/av1_decoder.cc may")
      endif()
      if(header MATCHES "^aom/" AND NOT source STREQUAL "codec/encoders/av1_encoder.cc")
        list(APPEND failures "${source} includes ${header}: only codec/encoders/av1_encoder.cc may")
      endif()
    endforeach()
  endforeach()
endforeach()

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "source_layering: includes that break docs/architecture.md's rules:\n  ${text}")
endif()
message(STATUS "source_layering: every library source includes only what its folder may")

// OpenImageIO's headers, with the warnings our flags (-Wconversion, -Wshadow, -Wpedantic) would raise inside
// them silenced: they are not our code. Only the run-time module oic_oiio.so (oiio_module/) and tests include
// it: no library or tool links OpenImageIO (codec/ingest/image_reader.h).
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#pragma GCC diagnostic pop

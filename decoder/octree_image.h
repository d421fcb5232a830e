// The decoded OctreeImage: what a bitstream carries, in memory. Cameras and reference images join it when the
// image chunks land; today it is the geometry and how it was coded.
#pragma once

#include "decoder/bvo.h"
#include "decoder/container.h"

namespace oic {

struct OctreeImage {
  Profile profile = Profile::kRaw;
  Bvo bvo;  // carries the cube mapping back to model coordinates
};

}  // namespace oic

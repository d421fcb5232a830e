// The reference renderer (DESIGN.md §5). Skeleton: the traversal, splatting and shading arrive with their issue.
#pragma once

#include "decoder/bvo.h"

namespace oic {

// The version of the renderer's algorithms, reported by the tools.
const char* RendererVersion();

}  // namespace oic

#include "renderer/renderer.h"

namespace oic {

const char* RendererVersion() { return "skeleton"; }

}  // namespace oic

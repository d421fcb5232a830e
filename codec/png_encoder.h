// Kept for existing includes: EncodePng now lives in codec/image_encoder.h with the other reference-image codecs.
#pragma once

#include "codec/image_encoder.h"

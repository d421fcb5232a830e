// AV1 still images, oic's extension to the AFX reference-image codecs (colour_codec 3, docs/bitstream.md §5):
// dav1d parses and reconstructs the planes, decoder/ycbcr.h turns them into RGB. Reached through
// DefaultImageDecoder (decoder/image_decoder.h); a build without dav1d (OIC_WITH_AV1=OFF) reports AV1 streams
// as Unsupported.
#pragma once

#include <cstdint>
#include <span>

#include "decoder/image_decoder.h"
#include "decoder/status.h"

namespace oic {

// True when this build decodes AV1.
bool Av1DecodingAvailable();

// One AV1 stream in the low-overhead OBU format (AV1 §5.2: a temporal unit, no Annex B sizes, no ISOBMFF/AVIF
// box): a sequence header and exactly one shown frame, 8 bits per sample, 4:0:0, 4:2:0, 4:2:2 or 4:4:4. Grey
// for 4:0:0, RGB otherwise. The sequence header's maximum frame size is checked against max_pixels before
// anything is allocated (LimitExceeded); film grain parameters are ignored. Errors start with "AV1: ": an
// empty stream or one that ends before its frame is Truncated, a malformed one Corrupt, forms outside those
// above (10-bit, an unknown matrix) Corrupt, a build without dav1d Unsupported.
StatusOr<DecodedImage> DecodeAv1(std::span<const uint8_t> bytes, uint64_t max_pixels);

}  // namespace oic

// Encoder of the `afx` BVO profile: the node bytes, range coded with the staged context model of
// decoder/afx_context_model.h. Decoder: decoder/afx_bvo_decoder.h; the scheme: docs/afx-coding.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/afx_context_model.h"

namespace oic {

// The coded payload of a BVO. node_bytes: breadth first, valid for `depth` (oic::ValidateNodeBytes); the
// position of each node in its parent follows from the level structure (for each byte of a level in order,
// each set bit in ascending child index is the next node of the next level). Bytes beyond what the levels
// reach are not coded. An empty octree codes to the 4 bytes of a flushed coder.
std::vector<uint8_t> EncodeAfxBvo(std::span<const uint8_t> node_bytes, int depth);

// The ideal adaptive code length, in bits, of the final-stage context model: every node in its full
// (parent class, canonical position) context (the root in a context of its own), each context's symbols in
// the canonical frame costed with the Krichevsky-Trofimov estimator (Dirichlet(1/2) over 256 symbols), which
// does not depend on the order within a context:
//   sum over contexts of log2 G(n + 128) - log2 G(128) - sum_s [log2 G(n_s + 1/2) - log2 G(1/2)].
// Floating point; for measurement only, not part of the format.
double AfxIdealCodeLengthBits(std::span<const uint8_t> node_bytes, int depth);

// The code length, in bits, that the staged integer model itself assigns (sum of -log2(frequency / total)
// over the symbols coded), for any model configuration: what the range coder would produce with no overhead.
// For measuring the constants; the format uses kAfxModelConfig.
double AfxModelCodeLengthBits(std::span<const uint8_t> node_bytes, int depth,
                              const AfxModelConfig& config = kAfxModelConfig);

}  // namespace oic

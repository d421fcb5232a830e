// Whole-file reading for the encoder side (ingest, tools): one place, one error wording.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "decoder/status.h"

namespace oic {

// The whole file; IoError naming the path and the system's reason when it cannot be opened or read.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path);

// Everything left in an open stream (standard input, a pipe); `name` is for the error message.
StatusOr<std::vector<uint8_t>> ReadStreamBytes(std::FILE* file, const std::string& name);

}  // namespace oic

#include "decoder/status.h"

#include <array>

#include "decoder/enum_names.h"

namespace oic {

const char* StatusCodeName(StatusCode code) {
  static constexpr std::array<const char*, 9> kNames = {"ok",        "invalid argument", "truncated",
                                                        "corrupt",   "limit exceeded",   "unsupported",
                                                        "i/o error", "out of memory",    "internal error"};
  static_assert(kNames.size() == static_cast<size_t>(StatusCode::kInternal) + 1);
  return EnumName(code, kNames, "unknown");
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return StrCat(StatusCodeName(code_), ": ", message_);
}

}  // namespace oic

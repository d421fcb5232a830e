// OpenEXRCore's C API (openexr.h), with the warnings our flags (-Wpedantic: anonymous structs) would raise
// inside it silenced: it is not our code; and what its reader (codec/ingest/image_reader.cc) and writer
// (tools/frame_output.cc) share. The C++ Imf libraries are not used: they cost start-up
// (docs/performance.md).
#pragma once

#include <cstdio>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <OpenEXR/openexr.h>
#pragma GCC diagnostic pop

namespace oic {

// The first message OpenEXRCore reports (the specific one), which it would otherwise print on stderr. The
// context's user data must point at this struct (the base of the callbacks' state).
struct ExrMessage {
  char text[256] = {};
};

inline void KeepExrMessage(exr_const_context_t context, exr_result_t, const char* message) {
  void* user = nullptr;
  if (exr_get_user_data(context, &user) != EXR_ERR_SUCCESS || user == nullptr) return;
  auto* kept = static_cast<ExrMessage*>(user);
  if (kept->text[0] == '\0') std::snprintf(kept->text, sizeof kept->text, "%s", message);
}

// The kept message, else the library's text for the code.
inline const char* ExrReason(const ExrMessage& kept, exr_result_t result) {
  return kept.text[0] != '\0' ? kept.text : exr_get_default_error_message(result);
}

// Owns a context; exr_finish (which also writes a written file's chunk offsets) runs on every path.
class ExrContext {
 public:
  ExrContext() = default;
  ~ExrContext() {
    if (context_ != nullptr) exr_finish(&context_);
  }
  ExrContext(const ExrContext&) = delete;
  ExrContext& operator=(const ExrContext&) = delete;

  exr_context_t* out() { return &context_; }
  exr_context_t get() const { return context_; }
  exr_result_t Finish() {
    const exr_result_t result = exr_finish(&context_);
    context_ = nullptr;
    return result;
  }

 private:
  exr_context_t context_ = nullptr;
};

}  // namespace oic

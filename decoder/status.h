// Status and StatusOr: how every decode path reports failure. No exceptions cross the library boundary.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <variant>

namespace oic {

enum class StatusCode : uint8_t {
  kOk = 0,
  kInvalidArgument,  // the caller asked for something impossible (bad resolution, voxel outside the cube)
  kTruncated,        // the input ended before the structure did
  kCorrupt,          // the input is malformed (bad magic, CRC mismatch, inconsistent counts)
  kLimitExceeded,    // the input asks for more than the caller's limits allow
  kUnsupported,      // well-formed but not something this build can handle (unknown profile, format)
  kIoError,          // the operating system refused a read or write
  kOutOfMemory,      // the system refused an allocation within the limits (std::bad_alloc)
  kInternal,         // a broken invariant of oic itself, never the input's fault: a bug to report
};

const char* StatusCodeName(StatusCode code);

// Concatenates anything streamable into one string; used to build error messages.
template <class... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "corrupt: BVO chunk at byte 52: CRC mismatch" — the one line the tools print.
  std::string ToString() const;

  // Adds context in front of the message ("PLY file foo.ply: " + message), keeping the code.
  Status WithContext(const std::string& context) const {
    return ok() ? *this : Status(code_, context + message_);
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// The factories, one per code: Corrupt("CAMS chunk: ", n, " cameras") is Status(StatusCode::kCorrupt,
// StrCat(...)).
template <StatusCode kCode>
struct StatusFactory {
  template <class... Args>
  Status operator()(const Args&... args) const {
    return Status(kCode, StrCat(args...));
  }
};
inline constexpr StatusFactory<StatusCode::kInvalidArgument> InvalidArgument;
inline constexpr StatusFactory<StatusCode::kTruncated> Truncated;
inline constexpr StatusFactory<StatusCode::kCorrupt> Corrupt;
inline constexpr StatusFactory<StatusCode::kLimitExceeded> LimitExceeded;
inline constexpr StatusFactory<StatusCode::kUnsupported> Unsupported;
inline constexpr StatusFactory<StatusCode::kIoError> IoError;
inline constexpr StatusFactory<StatusCode::kOutOfMemory> OutOfMemory;
inline constexpr StatusFactory<StatusCode::kInternal> Internal;

template <class T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(Status status) : value_(std::move(status)) {}  // NOLINT: implicit by design, like absl
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT

  bool ok() const { return std::holds_alternative<T>(value_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(value_); }
  T& value() & { return std::get<T>(value_); }
  const T& value() const& { return std::get<T>(value_); }
  T&& value() && { return std::get<T>(std::move(value_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<Status, T> value_;
};

}  // namespace oic

#define OIC_CONCAT_INNER(a, b) a##b
#define OIC_CONCAT(a, b) OIC_CONCAT_INNER(a, b)

#define OIC_RETURN_IF_ERROR(expr)              \
  do {                                         \
    ::oic::Status oic_status_ = (expr);        \
    if (!oic_status_.ok()) return oic_status_; \
  } while (0)

#define OIC_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  if (!tmp.ok()) return tmp.status();             \
  lhs = std::move(tmp).value()

#define OIC_ASSIGN_OR_RETURN(lhs, expr) \
  OIC_ASSIGN_OR_RETURN_IMPL(OIC_CONCAT(oic_statusor_, __LINE__), lhs, expr)

#include "codec/ingest/camera_json.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numbers>
#include <optional>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#include <nlohmann/json.hpp>
#pragma GCC diagnostic pop

#include "codec/ingest/file_io.h"

namespace oic {
namespace {

using Json = nlohmann::json;

constexpr const char* kCameraKeys[] = {"position", "orientation",  "fieldOfView", "nearPlane",
                                       "farPlane", "orthographic", "width",       "height"};

// Errors of one camera object, all prefixed "source: camera i: ".
class CameraContext {
 public:
  CameraContext(const std::string& source, size_t index)
      : prefix_(StrCat(source, ": camera ", index, ": ")) {}

  template <class... Args>
  Status Error(const Args&... args) const {
    return InvalidArgument(prefix_, args...);
  }
  Status Wrap(const Status& status) const { return status.WithContext(prefix_); }

 private:
  std::string prefix_;
};

// A JSON number rounded to float, which must stay finite.
StatusOr<float> ToFloat(const Json& value, const CameraContext& context, const std::string& what) {
  if (!value.is_number()) return context.Error(what, " must be a number");
  const double d = value.get<double>();
  const float f = static_cast<float>(d);
  if (!std::isfinite(f)) return context.Error(what, " ", d, " is outside the float range");
  return f;
}

template <size_t N>
Status ReadFloats(const Json& object, const char* key, const CameraContext& context,
                  std::array<float, N>& out) {
  const auto it = object.find(key);
  if (it == object.end()) return Status::Ok();
  if (!it->is_array() || it->size() != N) return context.Error(key, " must be an array of ", N, " numbers");
  for (size_t k = 0; k < N; ++k) {
    OIC_ASSIGN_OR_RETURN(out[k], ToFloat((*it)[k], context, StrCat(key, "[", k, "]")));
  }
  return Status::Ok();
}

Status ReadFloat(const Json& object, const char* key, const CameraContext& context, float& out) {
  const auto it = object.find(key);
  if (it == object.end()) return Status::Ok();
  OIC_ASSIGN_OR_RETURN(out, ToFloat(*it, context, key));
  return Status::Ok();
}

// A positive integer that fits uint32; an integral float (256.0) is accepted too. Absent: `out` unchanged.
Status ReadSize(const Json& object, const char* key, const CameraContext& context, uint32_t& out) {
  const auto it = object.find(key);
  if (it == object.end()) return Status::Ok();
  const Json& v = *it;
  std::optional<uint64_t> n;
  if (v.is_number_unsigned()) {
    n = v.get<uint64_t>();
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d >= 0 && d <= 4294967295.0 && d == std::floor(d)) n = static_cast<uint64_t>(d);
  }
  if (!n || *n == 0 || *n > UINT32_MAX)
    return context.Error(key, " must be a positive integer (", v.dump(), ")");
  out = static_cast<uint32_t>(*n);
  return Status::Ok();
}

// The checks of CheckCamera, one member at a time, so the message can name the member.
Status CheckMembers(const Camera& c, const CameraContext& context) {
  const auto& o = c.orientation;
  if (o[3] != 0 && o[0] == 0 && o[1] == 0 && o[2] == 0) {
    return context.Error("orientation turns by ", o[3], " about a zero axis");
  }
  for (size_t k = 0; k < 2; ++k) {
    const float f = c.field_of_view[k];
    if (!(f > 0)) return context.Error("fieldOfView[", k, "] ", f, " must be positive");
    if (!c.orthographic && !(f < std::numbers::pi_v<float>)) {
      return context.Error("fieldOfView[", k, "] ", f, " must be below pi for a perspective camera");
    }
  }
  if (c.near_plane < 0) return context.Error("nearPlane ", c.near_plane, " must not be negative");
  if (!c.orthographic && !(c.near_plane > 0)) {
    return context.Error("nearPlane must be positive for a perspective camera");
  }
  if (!(c.near_plane < c.far_plane)) {
    return context.Error("nearPlane ", c.near_plane, " must be less than farPlane ", c.far_plane);
  }
  return Status::Ok();
}

bool IsKnownKey(const std::string& key, const CameraJsonExtension& extension) {
  for (const char* k : kCameraKeys) {
    if (key == k) return true;
  }
  for (const auto& spellings : extension.string_keys) {
    for (const auto& s : spellings) {
      if (key == s) return true;
    }
  }
  return false;
}

StatusOr<CameraJsonEntry> ParseCamera(const Json& object, const CameraContext& context,
                                      const CameraJsonExtension& extension) {
  if (!object.is_object()) return context.Error("must be an object");
  for (const auto& item : object.items()) {
    if (!IsKnownKey(item.key(), extension)) return context.Error("unknown member \"", item.key(), "\"");
  }
  CameraJsonEntry entry;
  Camera& c = entry.camera;
  OIC_RETURN_IF_ERROR(ReadFloats(object, "position", context, c.position));
  OIC_RETURN_IF_ERROR(ReadFloats(object, "orientation", context, c.orientation));
  OIC_RETURN_IF_ERROR(ReadFloats(object, "fieldOfView", context, c.field_of_view));
  OIC_RETURN_IF_ERROR(ReadFloat(object, "nearPlane", context, c.near_plane));
  OIC_RETURN_IF_ERROR(ReadFloat(object, "farPlane", context, c.far_plane));
  if (const auto it = object.find("orthographic"); it != object.end()) {
    if (!it->is_boolean()) return context.Error("orthographic must be true or false");
    c.orthographic = it->get<bool>();
  }
  if (extension.size_optional) c.width = c.height = 0;
  OIC_RETURN_IF_ERROR(ReadSize(object, "width", context, c.width));
  OIC_RETURN_IF_ERROR(ReadSize(object, "height", context, c.height));
  OIC_RETURN_IF_ERROR(CheckMembers(c, context));

  for (const auto& spellings : extension.string_keys) {
    const Json* found = nullptr;
    const std::string* found_key = nullptr;
    for (const auto& key : spellings) {
      const auto it = object.find(key);
      if (it == object.end()) continue;
      if (found) return context.Error("give ", *found_key, " or ", key, ", not both");
      found = &*it;
      found_key = &key;
    }
    if (!found) {
      if (extension.strings_required) return context.Error("missing ", spellings[0]);
      entry.strings.emplace_back();
      continue;
    }
    if (!found->is_string() || found->get_ref<const std::string&>().empty()) {
      return context.Error(*found_key, " must be a non-empty string");
    }
    entry.strings.push_back(found->get<std::string>());
  }
  return entry;
}

StatusOr<std::vector<CameraJsonEntry>> ParseEntries(std::string_view text, const std::string& source,
                                                    const CameraJsonExtension& extension) {
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.what() starts with "[json.exception.parse_error.101] "; the rest is the useful part.
    std::string what = e.what();
    if (const size_t end = what.find("] "); what.starts_with("[json.") && end != std::string::npos) {
      what.erase(0, end + 2);
    }
    return InvalidArgument(source, ": malformed JSON: ", what);
  }
  if (!root.is_object())
    return InvalidArgument(source, ": the top level must be an object with a \"cameras\" array");
  for (const auto& item : root.items()) {
    if (item.key() != "cameras") return InvalidArgument(source, ": unknown member \"", item.key(), "\"");
  }
  const auto cameras = root.find("cameras");
  if (cameras == root.end())
    return InvalidArgument(source, ": missing \"cameras\" (an array of camera objects)");
  if (!cameras->is_array())
    return InvalidArgument(source, ": \"cameras\" must be an array of camera objects");
  std::vector<CameraJsonEntry> entries;
  entries.reserve(cameras->size());
  for (size_t i = 0; i < cameras->size(); ++i) {
    OIC_ASSIGN_OR_RETURN(CameraJsonEntry entry,
                         ParseCamera((*cameras)[i], CameraContext(source, i), extension));
    entries.push_back(std::move(entry));
  }
  return entries;
}

// Parses a number as nlohmann does for a token with a fraction or an exponent: strtod (here the locale-free
// from_chars, which rounds the same), then to float.
std::optional<float> ParseBack(std::string_view s) {
  double d = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (error != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return static_cast<float>(d);
}

template <class T>
std::string ShortestText(T value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string s(buffer, result.ptr);
  // A float token always: "10" would parse as an integer, and "-0" as integer zero without its sign.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// The shortest float text parses back to the float; should the detour through double ever round it
// elsewhere, the shortest text of the float's exact double value cannot.
std::string FloatText(float f) {
  if (!std::isfinite(f)) return "null";  // JSON has no such numbers; CheckCamera rejects such cameras anyway
  std::string s = ShortestText(f);
  const std::optional<float> back = ParseBack(s);
  if (back && std::bit_cast<uint32_t>(*back) == std::bit_cast<uint32_t>(f)) return s;
  return ShortestText(static_cast<double>(f));
}

template <size_t N>
std::string FloatArray(const std::array<float, N>& values) {
  std::string s = "[";
  for (size_t k = 0; k < N; ++k) s += (k ? ", " : "") + FloatText(values[k]);
  return s + "]";
}

// Quoted and escaped; bytes that are not UTF-8 become U+FFFD rather than an exception.
std::string JsonString(const std::string& s) {
  return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

StatusOr<std::vector<CameraJsonEntry>> ParseCameraEntriesJson(std::string_view text,
                                                              const std::string& source_name,
                                                              const CameraJsonExtension& extension) {
  try {
    return ParseEntries(text, source_name, extension);
  } catch (const std::exception& e) {  // nlohmann may throw beyond parse errors (bad_alloc, type errors)
    return InvalidArgument(source_name, ": cannot read cameras: ", e.what());
  }
}

StatusOr<std::vector<Camera>> ParseCamerasJson(std::string_view text, const std::string& source_name) {
  OIC_ASSIGN_OR_RETURN(const std::vector<CameraJsonEntry> entries,
                       ParseCameraEntriesJson(text, source_name, CameraJsonExtension{}));
  std::vector<Camera> cameras;
  cameras.reserve(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const Status status = CheckCamera(entries[i].camera);
    if (!status.ok()) {
      // CheckMembers already caught what CheckCamera reports as corrupt; what is left is the pixel limit.
      return Status(status.code() == StatusCode::kCorrupt ? StatusCode::kInvalidArgument : status.code(),
                    StrCat(source_name, ": camera ", i, ": ", status.message()));
    }
    cameras.push_back(entries[i].camera);
  }
  return cameras;
}

StatusOr<std::vector<Camera>> ReadCameraFile(const std::string& path) {
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> text, ReadFileBytes(path));
  CameraJsonExtension rig_members;
  rig_members.string_keys = {{"colour", "color"}, {"depth"}};
  rig_members.strings_required = false;
  const std::string name = StrCat("'", path, "'");
  OIC_ASSIGN_OR_RETURN(
      const std::vector<CameraJsonEntry> entries,
      ParseCameraEntriesJson(std::string_view(reinterpret_cast<const char*>(text.data()), text.size()), name,
                             rig_members));
  std::vector<Camera> cameras;
  cameras.reserve(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    if (const Status valid = CheckCamera(entries[i].camera); !valid.ok()) {
      return InvalidArgument(name, ": camera ", i, ": ", valid.message());
    }
    cameras.push_back(entries[i].camera);
  }
  return cameras;
}

std::string CameraEntriesToJson(const std::vector<CameraJsonEntry>& entries,
                                const CameraJsonExtension& extension) {
  if (entries.empty()) return "{\n  \"cameras\": []\n}\n";
  std::string out = "{\n  \"cameras\": [\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    const Camera& c = entries[i].camera;
    out += "    {\n";
    out += "      \"position\": " + FloatArray(c.position) + ",\n";
    out += "      \"orientation\": " + FloatArray(c.orientation) + ",\n";
    out += "      \"fieldOfView\": " + FloatArray(c.field_of_view) + ",\n";
    out += "      \"nearPlane\": " + FloatText(c.near_plane) + ",\n";
    out += "      \"farPlane\": " + FloatText(c.far_plane) + ",\n";
    out += StrCat("      \"orthographic\": ", c.orthographic ? "true" : "false", ",\n");
    out += StrCat("      \"width\": ", c.width, ",\n");
    out += StrCat("      \"height\": ", c.height);
    const std::vector<std::string>& strings = entries[i].strings;
    for (size_t k = 0; k < extension.string_keys.size() && k < strings.size(); ++k) {
      if (strings[k].empty() || extension.string_keys[k].empty()) continue;
      out += ",\n      " + JsonString(extension.string_keys[k][0]) + ": " + JsonString(strings[k]);
    }
    out += i + 1 < entries.size() ? "\n    },\n" : "\n    }\n";
  }
  return out + "  ]\n}\n";
}

std::string CamerasToJson(const std::vector<Camera>& cameras) {
  std::vector<CameraJsonEntry> entries(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) entries[i].camera = cameras[i];
  return CameraEntriesToJson(entries, CameraJsonExtension{});
}

}  // namespace oic

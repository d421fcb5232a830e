#include "tools/render_options.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace oic {
namespace {

// Comma-separated finite numbers; `count` from min_count to max_count. `form` is what the option expects, for
// the message: "--background 'red': expected R,G,B[,A] ...; 'red' is not a number".
StatusOr<std::vector<double>> Numbers(std::string_view text, size_t min_count, size_t max_count,
                                      const std::string& what, const char* form) {
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    double v = 0;
    const char* end = item.data() + item.size();
    const bool plus = !item.empty() && item[0] == '+';
    const auto [ptr, ec] = std::from_chars(item.data() + plus, end, v);
    if (item.empty() || (plus && item.size() > 1 && item[1] == '-') || ec != std::errc() || ptr != end ||
        !std::isfinite(v)) {
      return InvalidArgument(what, ": expected ", form, "; '", std::string(item), "' is not a finite number");
    }
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() < min_count || values.size() > max_count) {
    return InvalidArgument(what, ": expected ",
                           min_count == max_count       ? std::to_string(min_count)
                           : max_count == min_count + 1 ? StrCat(min_count, " or ", max_count)
                                                        : StrCat(min_count, " to ", max_count),
                           " comma-separated numbers, got ", values.size());
  }
  return values;
}

constexpr const char* kViewForms = "orbit:AZ,EL[,DIST], camera:PX,PY,PZ,AX,AY,AZ,ANGLE or FILE.json[#K]";
constexpr const char* kBackgroundForms = "R,G,B[,A] (integers 0 to 255) or #rrggbb[aa]";

std::string Quoted(const char* option, std::string_view text) {
  return StrCat(option, " '", std::string(text), "'");
}

bool StartsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

bool IsJsonName(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

}  // namespace

StatusOr<ViewSpec> ParseViewSpec(std::string_view text) {
  const std::string what = Quoted("--view", text);
  ViewSpec spec;
  if (StartsWith(text, "orbit:")) {
    OIC_ASSIGN_OR_RETURN(const std::vector<double> v, Numbers(text.substr(6), 2, 3, what, kViewForms));
    spec.azimuth_deg = v[0];
    spec.elevation_deg = v[1];
    if (v.size() == 3) spec.distance = v[2];
    if (!(spec.distance > 1)) {
      return InvalidArgument(what, ": the distance is in bounding radii from the centre and must be above 1");
    }
    return spec;
  }
  if (StartsWith(text, "camera:")) {
    OIC_ASSIGN_OR_RETURN(const std::vector<double> v, Numbers(text.substr(7), 7, 7, what, kViewForms));
    spec.kind = ViewSpec::Kind::kCamera;
    spec.position = {v[0], v[1], v[2]};
    spec.orientation = {v[3], v[4], v[5], v[6]};
    if (v[6] != 0 && v[3] == 0 && v[4] == 0 && v[5] == 0) {
      return InvalidArgument(what, ": the orientation turns about a zero axis");
    }
    return spec;
  }
  spec.kind = ViewSpec::Kind::kFile;
  // FILE.json, or FILE.json#K (a '#' inside a name ending in .json belongs to the name).
  spec.path = std::string(text);
  const size_t hash = text.rfind('#');
  if (!IsJsonName(spec.path) && hash != std::string_view::npos) {
    spec.path = std::string(text.substr(0, hash));
    const std::string_view k = text.substr(hash + 1);
    const auto [ptr, ec] = std::from_chars(k.data(), k.data() + k.size(), spec.index);
    if (k.empty() || ec != std::errc() || ptr != k.data() + k.size()) {
      return InvalidArgument(what, ": '#", std::string(k), "' is not a camera index");
    }
  }
  if (!IsJsonName(spec.path)) {
    return InvalidArgument(what, ": expected ", kViewForms);
  }
  return spec;
}

StatusOr<RenderMode> ParseRenderMode(std::string_view text) {
  RenderMode mode;
  bool diffuse = false;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item == "diffuse") {
      diffuse = true;
    } else if (item == "view") {
      mode.view_dependent = true;
    } else if (item == "transparent") {
      mode.transparent = true;
    } else if (item == "lit") {
      mode.lit = true;
    } else {
      return InvalidArgument(Quoted("--mode", text), ": unknown mode '", std::string(item),
                             "' (diffuse, view, transparent, lit)");
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (diffuse && mode.view_dependent) {
    return InvalidArgument(Quoted("--mode", text),
                           ": diffuse and view are alternatives (the colour is one or the "
                           "other)");
  }
  return mode;
}

std::string RenderModeName(const RenderMode& mode) {
  std::string name;
  auto add = [&](bool on, const char* flag) {
    if (!on) return;
    if (!name.empty()) name += '+';
    name += flag;
  };
  add(mode.view_dependent, "view");
  add(mode.transparent, "transparent");
  add(mode.lit, "lit");
  return name.empty() ? "diffuse" : name;
}

StatusOr<Light> ParseLight(std::string_view text) {
  const std::string what = Quoted("--light", text);
  Light light;
  std::string_view rest;
  if (StartsWith(text, "dir:")) {
    rest = text.substr(4);
  } else if (StartsWith(text, "point:")) {
    light.point = true;
    rest = text.substr(6);
  } else {
    return InvalidArgument(what, ": expected dir:X,Y,Z[,R,G,B] or point:X,Y,Z[,R,G,B]");
  }
  OIC_ASSIGN_OR_RETURN(const std::vector<double> v,
                       Numbers(rest, 3, 6, what, "dir:X,Y,Z[,R,G,B] or point:X,Y,Z[,R,G,B]"));
  if (v.size() != 3 && v.size() != 6)
    return InvalidArgument(what, ": expected 3 or 6 numbers, got ", v.size());
  light.vector = {v[0], v[1], v[2]};
  if (!light.point && Dot(light.vector, light.vector) == 0) {
    return InvalidArgument(what, ": a directional light needs a non-zero direction");
  }
  if (v.size() == 6) {
    light.colour = {v[3], v[4], v[5]};
    for (double c : light.colour) {
      if (c < 0) return InvalidArgument(what, ": colour components must be >= 0 (1 is white)");
    }
  }
  return light;
}

StatusOr<Material> ParseMaterial(std::string_view text) {
  const std::string what = Quoted("--material", text);
  OIC_ASSIGN_OR_RETURN(const std::vector<double> v, Numbers(text, 4, 4, what, "KA,KD,KS,SHININESS"));
  for (double c : v) {
    if (c < 0) return InvalidArgument(what, ": ambient, diffuse, specular and shininess must be >= 0");
  }
  return Material{v[0], v[1], v[2], v[3]};
}

StatusOr<Kernel> ParseKernel(std::string_view text) {
  const std::string what = Quoted("--kernel", text);
  OIC_ASSIGN_OR_RETURN(const std::vector<double> v, Numbers(text, 3, 3, what, "A,B,C"));
  const Kernel kernel{v[0], v[1], v[2]};
  if (!kernel.valid()) return InvalidArgument(what, ": a, b and c must be > 0");
  return kernel;
}

StatusOr<std::array<uint32_t, 2>> ParseImageSize(std::string_view text) {
  const std::string what = Quoted("--size", text);
  constexpr uint32_t kMaxSide = 16384;
  const size_t x = text.find_first_of("xX");
  std::array<uint32_t, 2> size{};
  const std::string_view parts[2] = {text.substr(0, x),
                                     x == std::string_view::npos ? text.substr(0, x) : text.substr(x + 1)};
  for (int i = 0; i < 2; ++i) {
    const std::string_view p = parts[i];
    const auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), size[i]);
    if (p.empty() || ec != std::errc() || ptr != p.data() + p.size() || size[i] < 1 || size[i] > kMaxSide) {
      return InvalidArgument(what, ": expected WIDTHxHEIGHT or N, each 1 to ", kMaxSide, " pixels");
    }
  }
  return size;
}

StatusOr<std::array<double, 4>> ParseBackground(std::string_view text) {
  const std::string what = Quoted("--background", text);
  std::array<double, 4> rgba = {0, 0, 0, 1};
  if (StartsWith(text, "#")) {
    const std::string_view hex = text.substr(1);
    if (hex.size() != 6 && hex.size() != 8) return InvalidArgument(what, ": expected ", kBackgroundForms);
    for (size_t i = 0; i < hex.size() / 2; ++i) {
      unsigned v = 0;
      const auto [ptr, ec] = std::from_chars(hex.data() + 2 * i, hex.data() + 2 * i + 2, v, 16);
      if (ec != std::errc() || ptr != hex.data() + 2 * i + 2) {
        return InvalidArgument(what, ": '", std::string(hex.substr(2 * i, 2)), "' is not a hexadecimal byte");
      }
      rgba[i] = v / 255.0;
    }
    return rgba;
  }
  OIC_ASSIGN_OR_RETURN(const std::vector<double> v, Numbers(text, 3, 4, what, kBackgroundForms));
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] > 255 || v[i] != std::floor(v[i])) {
      return InvalidArgument(what, ": expected ", kBackgroundForms, "; components are integers 0 to 255");
    }
    rgba[i] = v[i] / 255.0;
  }
  return rgba;
}

StatusOr<UpAxis> ParseUpAxis(std::string_view text) {
  std::string_view axis = text;
  const bool negative = !axis.empty() && axis[0] == '-';
  if (!axis.empty() && (axis[0] == '-' || axis[0] == '+')) axis.remove_prefix(1);
  const char c =
      axis.size() == 1 ? static_cast<char>(std::tolower(static_cast<unsigned char>(axis[0]))) : '?';
  if (c < 'x' || c > 'z') return InvalidArgument(Quoted("--up", text), ": expected +x, -x, +y, -y, +z or -z");
  return UpAxis{c - 'x', negative};
}

std::string UpAxisName(const UpAxis& up) {
  return StrCat(up.negative ? "-" : "+", static_cast<char>('x' + up.axis));
}

}  // namespace oic

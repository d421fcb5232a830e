#include "codec/views/camera_rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace oic {
namespace {

constexpr int kMaxSphereCameras = 1024;

Status BadRig(const std::string& text) {
  return InvalidArgument("--cameras '", text, "': expected auto, layers, box6, sphere:N with N from 1 to ",
                         kMaxSphereCameras, ", or a camera file FILE.json");
}

std::array<float, 3> ToFloat3(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

}  // namespace

StatusOr<RigSpec> ParseRigSpec(const std::string& text) {
  RigSpec spec;
  if (text == "auto") return spec;
  if (text == "layers") {
    spec.kind = RigSpec::Kind::kLayers;
    spec.count = 0;
    return spec;
  }
  if (text == "box6") {
    spec.kind = RigSpec::Kind::kBox6;
    return spec;
  }
  const std::string prefix = "sphere:";
  if (text.starts_with(prefix)) {
    const std::string digits = text.substr(prefix.size());
    if (digits.empty() || digits.size() > 4 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return BadRig(text);
    }
    const int n = std::stoi(digits);
    if (n < 1 || n > kMaxSphereCameras) return BadRig(text);
    spec.kind = RigSpec::Kind::kSphere;
    spec.count = n;
    return spec;
  }
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
  if (lower.size() > 5 && lower.ends_with(".json")) {
    spec.kind = RigSpec::Kind::kFile;
    spec.count = 0;
    spec.path = text;
    return spec;
  }
  return BadRig(text);
}

std::vector<Camera> SphereRig(int count, const std::array<double, 3>& cube_origin, double cube_side,
                              uint32_t image_size) {
  count = std::clamp(count, 1, kMaxSphereCameras);
  const double half = cube_side * 0.5;
  const Vec3 centre = {cube_origin[0] + half, cube_origin[1] + half, cube_origin[2] + half};
  const double radius = half * std::numbers::sqrt3, distance = 3 * radius;
  // The bounding sphere subtends asin(R / D) from the camera; tan of the half field of view gets 1% more.
  const double tan_half = 1.01 * radius / std::sqrt(distance * distance - radius * radius);
  const float fov = static_cast<float>(2 * std::atan(tan_half));
  const double golden_angle = std::numbers::pi * (3 - std::sqrt(5.0));
  std::vector<Camera> cameras;
  for (int i = 0; i < count; ++i) {
    const double y = 1 - (2.0 * i + 1) / count, r = std::sqrt(std::max(0.0, 1 - y * y));
    const double phi = golden_angle * i;
    const Vec3 dir = {r * std::cos(phi), y, r * std::sin(phi)};
    const std::array<float, 3> position = ToFloat3(
        {centre[0] + distance * dir[0], centre[1] + distance * dir[1], centre[2] + distance * dir[2]});
    cameras.push_back(CameraLookingInwards(position, dir, fov, static_cast<float>(distance - 1.01 * radius),
                                           static_cast<float>(distance + 1.01 * radius), false, image_size));
  }
  return cameras;
}

}  // namespace oic

// oicdec's rendering options as text: the view, mode, light, material, kernel, size and background specs of
// `oicdec --render` (docs/rendering.md). Each parser returns InvalidArgument with a message that names the
// option and quotes the text.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "decoder/status.h"
#include "decoder/vec3.h"
#include "renderer/frame_renderer.h"
#include "renderer/kernel.h"
#include "renderer/view_camera.h"

namespace oic {

struct ViewSpec {
  enum class Kind { kOrbit, kCamera, kFile };
  Kind kind = Kind::kOrbit;
  // kOrbit: "orbit:AZ,EL[,DIST]", degrees and bounding radii (the distance defaults to OrbitView's).
  double azimuth_deg = 30, elevation_deg = 20, distance = 2.6;
  // kCamera: "camera:PX,PY,PZ,AX,AY,AZ,ANGLE", the VRML position and orientation (axis, angle in radians).
  Vec3 position = {0, 0, 0};
  std::array<double, 4> orientation = {0, 0, 1, 0};
  // kFile: "FILE.json[#K]", the K-th camera (default 0) of a camera JSON or DIBR rig file.
  std::string path;
  size_t index = 0;
};

StatusOr<ViewSpec> ParseViewSpec(std::string_view text);

// "diffuse", "view", "transparent", "lit", comma-separated; diffuse is the absence of the others and cannot
// go with view (both choose the colour).
StatusOr<RenderMode> ParseRenderMode(std::string_view text);
// "diffuse", or the flags joined by '+': "view+lit".
std::string RenderModeName(const RenderMode& mode);

// "dir:X,Y,Z[,R,G,B]" (towards the light) or "point:X,Y,Z[,R,G,B]" (its position); colour components >= 0,
// 1 is white.
StatusOr<Light> ParseLight(std::string_view text);

// "KA,KD,KS,SHININESS", each finite and >= 0.
StatusOr<Material> ParseMaterial(std::string_view text);

// "A,B,C" of δ_abc(x) = 1 / (x^A + B)^C, each finite and > 0.
StatusOr<Kernel> ParseKernel(std::string_view text);

// "WxH" or "N" (N x N), each side 1..16384.
StatusOr<std::array<uint32_t, 2>> ParseImageSize(std::string_view text);

// "R,G,B[,A]" with 0..255 integers or "#rrggbb[aa]"; alpha defaults to 255 (opaque) when the colour is given.
// Returned in [0, 1].
StatusOr<std::array<double, 4>> ParseBackground(std::string_view text);

// --up: +x, -x, +y, -y, +z or -z (the sign may be left out for +), any case.
StatusOr<UpAxis> ParseUpAxis(std::string_view text);

// "+z", "-y": the spelling ParseUpAxis reads.
std::string UpAxisName(const UpAxis& up);

}  // namespace oic

// Cameras as JSON text: {"cameras": [ {camera}, ... ]}, one object per DepthImage camera (decoder/camera.h).
//
// A camera object has the members "position" [x, y, z], "orientation" [ax, ay, az, angle] (radians),
// "fieldOfView" [a, b], "nearPlane", "farPlane" (numbers), "orthographic" (true or false), "width" and
// "height" (positive integers). A missing member takes the DepthImage node default (Camera{}); an unknown
// member is an error, so a misspelt key never silently becomes a default. Numbers are read as double and
// rounded to float, the type of the node's fields.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "decoder/camera.h"
#include "decoder/status.h"

namespace oic {

// Every camera passes CheckCamera. Errors are InvalidArgument (LimitExceeded for an image over the default
// pixel limit) and name source_name, the camera index and the member:
// "rig.json: camera 3: nearPlane must be a number".
StatusOr<std::vector<Camera>> ParseCamerasJson(std::string_view text, const std::string& source_name);

// Canonical text: the members in the order above, 2-space indent, arrays on one line, a final newline, and
// every float printed so that ParseCamerasJson gives back the same float bits (-0 included).
std::string CamerasToJson(const std::vector<Camera>& cameras);

// For formats that extend the camera object with string members (the DIBR rig, codec/ingest/dibr_ingest.h).
struct CameraJsonExtension {
  // The extra string members, each as its accepted spellings; the first is the one CameraEntriesToJson
  // writes.
  std::vector<std::vector<std::string>> string_keys;
  bool strings_required = true;  // every camera must have every extra member
  bool size_optional = false;    // width and height may be left out (they are then 0 in the entry)
};

struct CameraJsonEntry {
  Camera camera;
  std::vector<std::string> strings;  // parallel to CameraJsonExtension::string_keys; "" when absent
};

// Like ParseCamerasJson, with the extension's members. Every member is checked as ParseCamerasJson checks
// it, but CheckCamera is left to the caller, who may still have to fill in the size.
StatusOr<std::vector<CameraJsonEntry>> ParseCameraEntriesJson(std::string_view text,
                                                              const std::string& source_name,
                                                              const CameraJsonExtension& extension);
// The cameras of a camera file on disk: a camera list, or a DIBR rig (docs/dibr-rig.md) whose image names are
// not needed. Every camera passes CheckCamera; errors name the file in quotes: "'rig.json': camera 3: ...".
StatusOr<std::vector<Camera>> ReadCameraFile(const std::string& path);

// Canonical text as CamerasToJson, with the extra strings after "height" under their first spelling.
std::string CameraEntriesToJson(const std::vector<CameraJsonEntry>& entries,
                                const CameraJsonExtension& extension);

}  // namespace oic

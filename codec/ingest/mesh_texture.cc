#include "codec/ingest/mesh_texture.h"

#include <cstring>

namespace oic {

Texture ToTexture(const SampleImage& image) {
  static_assert(sizeof(Rgba8) == 4);
  const RgbaImage rgba = ToRgba8(image);
  Texture texture;
  texture.width = static_cast<int>(rgba.width);
  texture.height = static_cast<int>(rgba.height);
  texture.pixels.resize(rgba.pixel_count());
  std::memcpy(texture.pixels.data(), rgba.rgba.data(), rgba.rgba.size());
  return texture;
}

StatusOr<Texture> ReadTextureFile(const std::string& path) {
  StatusOr<SampleImage> image = ReadImage(path, kMaxTexturePixels);
  if (!image.ok()) return image.status().WithContext(StrCat("texture ", path, ": "));
  return ToTexture(*image);
}

}  // namespace oic

// The fuzzers' seed corpora, from real streams: `oic_fuzz_seeds OUT_DIR [FILE.oic ...]` writes
// OUT_DIR/<target>/ for every fuzz target (scripts/fuzz runs it on every bitstreams/**/*.oic).
//
// The streams are the given files plus a few it encodes itself with reference images, since the conformance
// streams carry octrees only: small procedural models with box6 and sphere rigs, PNG, JPEG, AV1 and mixed
// images, alpha (rendered silhouettes, half opacity), a TBVO, and grey and grey+alpha images the encoder
// never writes, in the raw, afx and cm profiles. Each stream becomes:
//   decode_fuzzer, chunk_fuzzer, roundtrip_fuzzer, c_api_fuzzer   the whole file
//   bvo_chunk_fuzzer       the BVO chunk payload behind its header's profile and resolution, and (for an
//                          octree of at most 2^16 nodes in another profile) the octree coded in cm
//   tbvo_fuzzer            the octree's node bytes and the TBVO stream (or, without one, a TBVO encoded for
//                          six images chosen by each voxel's direction from the centre)
//   afx_roundtrip_fuzzer,  the resolution and up to 1024 of the octree's voxels
//   cm_roundtrip_fuzzer
//   image_decoder_fuzzer   every IMAG payload with its camera's size, its colour and alpha streams alone, and
//                          small PNGs, JPEGs and AV1 streams of every layout the adapter handles
// and, from no stream, pcd_reader_fuzzer gets small PCD files of PCL's point types in every encoding, and
// obj_reader_fuzzer OBJ files (each with its material library after a NUL byte) of every feature the reader
// takes. Malformed streams are split leniently (CRCs ignored), so their chunks seed the targets too.
#include <png.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/byte_writer.h"
#include "codec/encoders/container_writer.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/encoders/tbvo_encoder.h"
#include "codec/ingest/ingest.h"
#include "codec/ingest/pcd_test_writer.h"
#include "codec/ingest/procedural.h"
#include "codec/views/octree_image_builder.h"
#include "decoder/byte_reader.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"

namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<uint8_t>;

class SeedWriter {
 public:
  explicit SeedWriter(fs::path root) : root_(std::move(root)) {}
  void Write(const std::string& target, const std::string& name, std::span<const uint8_t> bytes) {
    const fs::path dir = root_ / target;
    fs::create_directories(dir);
    std::ofstream out(dir / name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::cerr << "make_seeds: cannot write " << (dir / name) << "\n";
      std::exit(1);
    }
    ++written_;
  }
  int written() const { return written_; }

 private:
  fs::path root_;
  int written_ = 0;
};

Bytes Check(oic::StatusOr<Bytes> bytes, const char* what) {
  if (!bytes.ok()) {
    std::cerr << "make_seeds: " << what << ": " << bytes.status().ToString() << "\n";
    std::exit(1);
  }
  return std::move(bytes).value();
}

// ---- Streams with images ----

// The colour channels of an RGBA image as grey (their mean), with or without its alpha.
Bytes Grey(const oic::RgbaImage& image, bool alpha) {
  Bytes out;
  for (size_t i = 0; i < image.pixel_count(); ++i) {
    const uint8_t* p = &image.rgba[4 * i];
    out.push_back(static_cast<uint8_t>((p[0] + p[1] + p[2]) / 3));
    if (alpha) out.push_back(p[3]);
  }
  return out;
}

Bytes ImagChunk(uint32_t ordinal, oic::ImageCodec codec, oic::AlphaMode alpha, const Bytes& colour,
                const Bytes& alpha_plane) {
  oic::ImageChunkHeader h;
  h.camera_index = ordinal;
  h.colour_codec = static_cast<uint8_t>(codec);
  h.alpha_mode = static_cast<uint8_t>(alpha);
  h.colour_bytes = static_cast<uint32_t>(colour.size());
  oic::ByteWriter out;
  oic::FieldWriter writer{out};
  oic::VisitImageChunkFields(writer, h);
  out.Bytes(colour);
  out.Bytes(alpha_plane);
  return out.Take();
}

// How image i of a generated stream is coded.
enum class ImageStyle { kPng, kJpeg, kAv1, kMixed, kGrey };

// One IMAG chunk in the given style: kMixed alternates PNG and JPEG; kGrey cycles through a grey PNG, a
// grey+alpha PNG and a grey JPEG with a separate alpha plane (layouts the decoder reads, the encoder never
// writes).
Bytes StyledImageChunk(const oic::ReferenceImage& image, uint32_t i, ImageStyle style, int quality) {
  oic::EncodeOptions options;
  options.jpeg_quality = quality;
  const oic::RgbaImage& p = image.pixels;
  switch (style) {
    case ImageStyle::kPng:
      options.image_codec = oic::ImageCodec::kPng;
      break;
    case ImageStyle::kJpeg:
      options.image_codec = oic::ImageCodec::kJpeg;
      break;
    case ImageStyle::kAv1:
      options.image_codec = oic::ImageCodec::kAv1;
      options.av1_speed = 8;
      break;
    case ImageStyle::kMixed:
      options.image_codec = i % 2 == 0 ? oic::ImageCodec::kPng : oic::ImageCodec::kJpeg;
      break;
    case ImageStyle::kGrey: {
      const Bytes alpha = Grey(p, true);
      Bytes plane;
      for (size_t k = 1; k < alpha.size(); k += 2) plane.push_back(alpha[k]);
      switch (i % 3) {
        case 0:
          return ImagChunk(i, oic::ImageCodec::kPng, oic::AlphaMode::kOpaque,
                           Check(oic::EncodePng(p.width, p.height, 1, Grey(p, false)), "grey PNG"), {});
        case 1:
          return ImagChunk(i, oic::ImageCodec::kPng, oic::AlphaMode::kInColour,
                           Check(oic::EncodePng(p.width, p.height, 2, alpha), "grey+alpha PNG"), {});
        default:
          return ImagChunk(i, oic::ImageCodec::kJpeg, oic::AlphaMode::kSeparatePng,
                           Check(oic::EncodeJpeg(p.width, p.height, 1, Grey(p, false), quality), "grey JPEG"),
                           Check(oic::EncodePng(p.width, p.height, 1, plane), "alpha plane"));
      }
    }
  }
  return Check(oic::EncodeImageChunk(p, image.has_alpha, i, options), "IMAG chunk");
}

// The whole stream, chunk by chunk, so its images can mix codecs and layouts.
Bytes Assemble(const oic::OctreeImage& image, oic::Profile profile, ImageStyle style, int quality) {
  oic::Header header;
  header.octree_resolution = image.bvo.resolution();
  header.origin = image.bvo.mapping().origin;
  header.scale = image.bvo.mapping().scale;
  header.profile = static_cast<uint8_t>(profile);
  header.image_count = static_cast<uint32_t>(image.cameras.size());
  oic::ContainerWriter writer(header);
  writer.AddChunk(oic::kChunkCameras, oic::EncodeCamerasChunk(image.cameras));
  writer.AddChunk(oic::kChunkBvo, oic::EncodeBvoChunk(image.bvo, profile));
  if (!image.voxel_image_index.empty()) {
    writer.AddChunk(
        oic::kChunkTbvo,
        Check(oic::EncodeTbvoChunk(image.bvo, image.voxel_image_index, header.image_count), "TBVO"));
  }
  for (uint32_t i = 0; i < image.images.size(); ++i) {
    writer.AddChunk(oic::kChunkImage, StyledImageChunk(image.images[i], i, style, quality));
  }
  return writer.Finish();
}

struct Generated {
  std::string name;
  Bytes file;
};

std::vector<Generated> GenerateStreams() {
  struct Recipe {
    const char* name;
    const char* model;
    uint32_t resolution;
    const char* rig;
    uint32_t image_size;
    bool tbvo;
    double opacity;
    oic::Profile profile;
    ImageStyle style;
    int quality;
  };
  const Recipe recipes[] = {
      {"gen_torus_r16_box6_png_tbvo_afx", "torus", 16, "box6", 16, true, 1.0, oic::Profile::kAfx,
       ImageStyle::kPng, 90},
      {"gen_torus_r16_sphere3_jpeg420_tbvo_raw", "torus", 16, "sphere:3", 16, true, 1.0, oic::Profile::kRaw,
       ImageStyle::kJpeg, 75},
      {"gen_sphere_r12_sphere2_jpeg444_half_afx", "sphere", 12, "sphere:2", 12, false, 0.5,
       oic::Profile::kAfx, ImageStyle::kJpeg, 95},
      {"gen_box_r8_box6_png_half_raw", "box", 8, "box6", 8, false, 0.5, oic::Profile::kRaw, ImageStyle::kPng,
       90},
      {"gen_torus_r32_sphere4_mixed_tbvo_afx", "torus", 32, "sphere:4", 24, true, 1.0, oic::Profile::kAfx,
       ImageStyle::kMixed, 85},
      {"gen_sphere_r10_sphere3_grey_tbvo_afx", "sphere", 10, "sphere:3", 10, true, 1.0, oic::Profile::kAfx,
       ImageStyle::kGrey, 80},
      {"gen_torus_r16_box6_av1_tbvo_afx", "torus", 16, "box6", 16, true, 1.0, oic::Profile::kAfx,
       ImageStyle::kAv1, 60},
      {"gen_sphere_r12_sphere2_av1_half_raw", "sphere", 12, "sphere:2", 13, false, 0.5, oic::Profile::kRaw,
       ImageStyle::kAv1, 95},
      {"gen_torus_r16_box6_png_tbvo_cm", "torus", 16, "box6", 16, true, 1.0, oic::Profile::kCm,
       ImageStyle::kPng, 90},
      {"gen_sphere_r12_sphere2_jpeg444_half_cm", "sphere", 12, "sphere:2", 12, false, 0.5, oic::Profile::kCm,
       ImageStyle::kJpeg, 95},
      {"gen_sphere_r10_sphere3_grey_tbvo_cm", "sphere", 10, "sphere:3", 10, true, 1.0, oic::Profile::kCm,
       ImageStyle::kGrey, 80},
  };
  std::vector<Generated> out;
  for (const Recipe& r : recipes) {
    oic::IngestOptions ingest;
    ingest.resolution = r.resolution;
    auto scene = oic::LoadProceduralScene(r.model, ingest);
    auto rig = oic::ParseRigSpec(r.rig);
    if (!scene.ok() || !rig.ok()) {
      std::cerr << "make_seeds: " << r.name << ": cannot make the scene or the rig\n";
      std::exit(1);
    }
    oic::ViewOptions views;
    views.rig = *rig;
    views.image_size = r.image_size;
    views.tbvo = r.tbvo;
    views.opacity = r.opacity;
    auto image = oic::BuildOctreeImage(*scene, views);
    if (!image.ok()) {
      std::cerr << "make_seeds: " << r.name << ": " << image.status().ToString() << "\n";
      std::exit(1);
    }
    out.push_back({std::string(r.name) + ".oic", Assemble(*image, r.profile, r.style, r.quality)});
  }
  return out;
}

// ---- Standalone images ----

struct PngSpec {
  const char* name;
  uint32_t width, height;
  int bit_depth, color_type;
  bool interlaced;
  bool trns;
};

// A PNG written through libpng itself, for the layouts EncodePng does not make. Samples follow a gradient.
Bytes WritePng(const PngSpec& spec) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  Bytes out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::cerr << "make_seeds: libpng failed on " << spec.name << "\n";
    std::exit(1);
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, size_t length) {
        auto* bytes = static_cast<Bytes*>(png_get_io_ptr(p));
        bytes->insert(bytes->end(), data, data + length);
      },
      nullptr);
  png_set_IHDR(png, info, spec.width, spec.height, spec.bit_depth, spec.color_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  const int levels = 1 << std::min(spec.bit_depth, 8);
  if (spec.color_type == PNG_COLOR_TYPE_PALETTE) {
    std::vector<png_color> palette(static_cast<size_t>(levels));
    std::vector<png_byte> alpha(static_cast<size_t>(levels));
    for (int i = 0; i < levels; ++i) {
      palette[i] = {static_cast<png_byte>(i * 255 / (levels - 1)),
                    static_cast<png_byte>(255 - i * 255 / (levels - 1)), static_cast<png_byte>(i * 37)};
      alpha[i] = static_cast<png_byte>(i * 255 / (levels - 1));
    }
    png_set_PLTE(png, info, palette.data(), levels);
    if (spec.trns) png_set_tRNS(png, info, alpha.data(), levels / 2, nullptr);
  } else if (spec.trns) {
    png_color_16 key{};
    key.gray = 1;
    key.red = 1;
    key.green = 2;
    key.blue = 3;
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  std::vector<Bytes> rows(spec.height, Bytes(row_bytes));
  std::vector<png_bytep> pointers;
  for (uint32_t y = 0; y < spec.height; ++y) {
    for (size_t x = 0; x < row_bytes; ++x) rows[y][x] = static_cast<uint8_t>(x * 29 + y * 53);
    pointers.push_back(rows[y].data());
  }
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

Bytes Gradient(uint32_t width, uint32_t height, int channels) {
  Bytes pixels(size_t{width} * height * static_cast<size_t>(channels));
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 7 + i / 13 * 31);
  return pixels;
}

Bytes ProgressiveJpeg(uint32_t width, uint32_t height) {
  tjhandle tj = tjInitCompress();
  const Bytes rgb = Gradient(width, height, 3);
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  if (tj == nullptr ||
      tjCompress2(tj, rgb.data(), static_cast<int>(width), 0, static_cast<int>(height), TJPF_RGB, &jpeg,
                  &size, TJSAMP_422, 80, TJFLAG_PROGRESSIVE | TJFLAG_ACCURATEDCT) != 0) {
    std::cerr << "make_seeds: TurboJPEG cannot write a progressive JPEG\n";
    std::exit(1);
  }
  Bytes out(jpeg, jpeg + size);
  tjFree(jpeg);
  tjDestroy(tj);
  return out;
}

Bytes Tagged(uint8_t tag, std::span<const uint8_t> bytes) {
  Bytes out = {tag};
  out.insert(out.end(), bytes.begin(), bytes.end());
  return out;
}

void WriteImageSeeds(SeedWriter& seeds) {
  const std::string target = "image_decoder_fuzzer";
  for (int channels = 1; channels <= 4; ++channels) {
    seeds.Write(target, "png_" + std::to_string(channels) + "ch",
                Tagged(1, Check(oic::EncodePng(7, 5, channels, Gradient(7, 5, channels)), "PNG")));
  }
  const PngSpec specs[] = {
      {"png_palette4_trns", 9, 6, 4, PNG_COLOR_TYPE_PALETTE, false, true},
      {"png_palette8", 5, 5, 8, PNG_COLOR_TYPE_PALETTE, false, false},
      {"png_grey1", 17, 3, 1, PNG_COLOR_TYPE_GRAY, false, false},
      {"png_grey2_trns", 6, 4, 2, PNG_COLOR_TYPE_GRAY, false, true},
      {"png_grey4_interlaced", 11, 9, 4, PNG_COLOR_TYPE_GRAY, true, false},
      {"png_rgb16", 4, 3, 16, PNG_COLOR_TYPE_RGB, false, false},
      {"png_rgba16_interlaced", 9, 9, 16, PNG_COLOR_TYPE_RGB_ALPHA, true, false},
      {"png_rgb8_trns_interlaced", 10, 7, 8, PNG_COLOR_TYPE_RGB, true, true},
      {"png_greyalpha16", 3, 5, 16, PNG_COLOR_TYPE_GRAY_ALPHA, false, false},
  };
  for (const PngSpec& spec : specs) seeds.Write(target, spec.name, Tagged(1, WritePng(spec)));
  seeds.Write(target, "jpeg_grey", Tagged(2, Check(oic::EncodeJpeg(9, 7, 1, Gradient(9, 7, 1), 80), "JPEG")));
  seeds.Write(target, "jpeg_420",
              Tagged(2, Check(oic::EncodeJpeg(17, 9, 3, Gradient(17, 9, 3), 70), "JPEG")));
  seeds.Write(target, "jpeg_444", Tagged(2, Check(oic::EncodeJpeg(8, 8, 3, Gradient(8, 8, 3), 95), "JPEG")));
  seeds.Write(target, "jpeg_422_progressive", Tagged(2, ProgressiveJpeg(19, 11)));
  // AV1 (4:2:0, as EncodeAv1 writes it): the smallest picture, odd and even sizes, lossless to coarse.
  struct Av1Spec {
    const char* name;
    uint32_t width, height;
    int quality, speed;
  };
  const Av1Spec av1[] = {
      {"av1_1x1", 1, 1, 90, 8},          {"av1_2x2_lossless", 2, 2, 100, 8},  {"av1_7x5", 7, 5, 60, 8},
      {"av1_17x9_coarse", 17, 9, 10, 8}, {"av1_16x16_speed4", 16, 16, 75, 4}, {"av1_1x33", 1, 33, 60, 8}};
  for (const Av1Spec& a : av1) {
    seeds.Write(
        target, a.name,
        Tagged(3, Check(oic::EncodeAv1(a.width, a.height, Gradient(a.width, a.height, 3), a.quality, a.speed),
                        "AV1")));
  }
}

// ---- PCD files ----

// A w x h organized cloud of PCL's point type on a wavy sheet, every seventh point a NaN hole; the other
// fields (normals, curvature, an fpfh) get values from the point's index, packed colours bits from it.
oic::PcdRecords PcdSheet(oic::PcdRecords records) {
  const uint64_t w = records.width;
  for (uint64_t i = 0; i < w * records.height; ++i) {
    uint8_t* point = records.data.data() + i * records.point_step;
    const double xyz[3] = {0.25 * static_cast<double>(i % w), 0.25 * static_cast<double>(i / w),
                           std::sin(static_cast<double>(i))};
    for (const oic::PcdWriteField& f : records.fields) {
      for (uint32_t c = 0; c < f.count; ++c) {
        const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
        const bool hole = i % 7 == 3 && f.type == 'F';  // a NaN converted to an integer is undefined
        const double v = axis < 0 ? static_cast<double>(i * 7 + c) : hole ? NAN : xyz[axis];
        oic::StorePcdValue(f, point + f.offset + c * f.size, v);
      }
      if (f.name == "rgb" || f.name == "rgba") {
        const uint32_t bits = static_cast<uint32_t>(i * 0x9E3779B9u) | (f.name == "rgb" ? 0xFF000000u : 0);
        std::memcpy(point + f.offset, &bits, sizeof bits);
      }
    }
  }
  return records;
}

void WritePcdSeeds(SeedWriter& seeds) {
  const std::string target = "pcd_reader_fuzzer";
  // A point with a 33-float fpfh signature, a label and a 64-bit timestamp between its coordinates.
  const std::vector<oic::PcdWriteField> rich = {{"x", 'F', 4, 1, 0},      {"fpfh", 'F', 4, 33, 4},
                                                {"y", 'F', 8, 1, 136},    {"label", 'U', 4, 1, 144},
                                                {"time", 'U', 8, 1, 152}, {"z", 'I', 2, 1, 160}};
  const std::pair<const char*, oic::PcdRecords> clouds[] = {
      {"xyz", PcdSheet(oic::PcdCloud(oic::PclPoint::kXYZ, 5, 3))},
      {"xyzrgb", PcdSheet(oic::PcdCloud(oic::PclPoint::kXYZRGB, 4, 4))},
      {"xyzrgba", PcdSheet(oic::PcdCloud(oic::PclPoint::kXYZRGBA, 9))},
      {"xyzrgbnormal", PcdSheet(oic::PcdCloud(oic::PclPoint::kXYZRGBNormal, 3, 2))},
      {"fpfh", PcdSheet(oic::PcdCloud(rich, 168, 2))},
      {"empty", oic::PcdCloud(oic::PclPoint::kXYZRGB, 0)}};
  oic::PcdWriteOptions packed;
  packed.padding_fields = false;
  oic::PcdWriteOptions old_rgb;
  old_rgb.old_pcl_rgb = true;
  const std::pair<const char*, std::pair<oic::PcdData, oic::PcdWriteOptions>> encodings[] = {
      {"ascii", {oic::PcdData::kAscii, {}}},
      {"ascii_old_rgb", {oic::PcdData::kAscii, old_rgb}},
      {"binary", {oic::PcdData::kBinary, {}}},
      {"binary_packed", {oic::PcdData::kBinary, packed}},
      {"binary_compressed", {oic::PcdData::kBinaryCompressed, {}}}};
  for (const auto& [cloud_name, records] : clouds) {
    for (const auto& [encoding_name, encoding] : encodings) {
      seeds.Write(target, std::string(cloud_name) + "_" + encoding_name + ".pcd",
                  oic::WritePcd(records, encoding.first, encoding.second));
    }
  }
}

// ---- OBJ files ----

// OBJ text, a NUL byte and the library text that obj_reader_fuzzer opens for every mtllib.
Bytes ObjSeed(const std::string& obj, const std::string& mtl) {
  Bytes out(obj.begin(), obj.end());
  if (!mtl.empty()) {
    out.push_back(0);
    out.insert(out.end(), mtl.begin(), mtl.end());
  }
  return out;
}

void WriteObjSeeds(SeedWriter& seeds) {
  const std::string target = "obj_reader_fuzzer";
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  const std::pair<const char*, std::pair<std::string, std::string>> files[] = {
      {"textured_quad",
       {"mtllib quad.mtl\n" + quad + "usemtl t\nf 1/1 2/2 3/3 4/4\n",
        "newmtl t\nKd 1 1 1\nd 0.5\nmap_Kd -s 1 1 1 -o 0 0 -bm 0.5 -clamp on tex ture.png\n"}},
      {"materials",
       {"mtllib m.mtl\n" + quad + "usemtl red\nf 1 2 3\nusemtl grey\nf 1 3 4\nusemtl none\nf 2 3 4\n",
        "newmtl red\nKd 1 0 0\nTr 0.25\nnewmtl grey\nKd 0.5\nnewmtl tex\nmap_Kd a.png\n"}},
      {"vertex_colours", {"v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 1\nf 1 2 3\nf 2 4 3\n", ""}},
      {"polygons",
       {"v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 3 0\nv -1 1 0\nv 10 0 0\nv 14 0 0\nv 14 1 0\nv 11 1 0\n"
        "v 11 4 0\nv 10 4 0\nv 20 0 0\nv 24 2 0\nv 20 4 0\nv 21 2 0\n"
        "f 1 2 3 4 5\nf 6 7 8 9 10 11\nf 12 13 14 15\nf 11 10 9 8 7 6\n",
        ""}},
      {"corner_forms",
       {"vn 0 0 1\nf 4/1/1 5/2/1 6/3/1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5 2\nv 6 5 5\nv 5 6 5\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nf -6//-1 -5//1 -4//1\nf 1/-3 2/-2 3/-1\n",
        ""}},
      {"odd_lines",
       {"# comment\r\no thing\r\ng group\r\ns 1\r\nv 0 0 0\r\nv 1 0 \\\r\n 0\r\nv 0 1 0 # c\r\n"
        "p 1\r\nl 1 2\r\nf 1 \\\n 2 3\r\n",
        ""}},
  };
  for (const auto& [name, texts] : files) {
    seeds.Write(target, std::string(name) + ".obj", ObjSeed(texts.first, texts.second));
  }
  // A procedural torus: a closed mesh of 288 triangles with vertex colours.
  const oic::Mesh torus = oic::MakeTorusMesh(16, 9, 1.0f, 0.35f);
  std::string obj;
  for (size_t i = 0; i < torus.positions.size(); ++i) {
    const auto& p = torus.positions[i];
    const oic::Rgba8& c = torus.vertex_colours[i];
    obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " " +
           std::to_string(c[0] / 255.0) + " " + std::to_string(c[1] / 255.0) + " " +
           std::to_string(c[2] / 255.0) + "\n";
  }
  for (const auto& t : torus.triangles) {
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) +
           "\n";
  }
  seeds.Write(target, "torus.obj", ObjSeed(obj, ""));
}

// ---- Splitting streams ----

void PutU16Le(Bytes& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v));
  out.push_back(static_cast<uint8_t>(v >> 8));
}
void PutU16Be(Bytes& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

Bytes TbvoSeed(const oic::Bvo& bvo, uint32_t images, std::span<const uint8_t> stream) {
  Bytes out = {static_cast<uint8_t>(images - 1)};
  PutU16Le(out, bvo.resolution() - 1);
  oic::ByteWriter n;
  n.U32(static_cast<uint32_t>(bvo.node_count()));
  out.insert(out.end(), n.data().begin(), n.data().end());
  out.insert(out.end(), bvo.nodes().begin(), bvo.nodes().end());
  out.insert(out.end(), stream.begin(), stream.end());
  return out;
}

// Six images, one per direction (+-x, +-y, +-z) a voxel lies in from the cube's centre: patches like a box6
// rig's.
std::vector<uint8_t> DirectionIndices(const oic::Bvo& bvo) {
  std::vector<uint8_t> indices;
  const double c = bvo.resolution() / 2.0;
  for (const oic::Voxel& v : bvo.ToVoxels()) {
    const double d[3] = {v.x + 0.5 - c, v.y + 0.5 - c, v.z + 0.5 - c};
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(d[a]) > std::abs(d[axis])) axis = a;
    }
    indices.push_back(static_cast<uint8_t>(2 * axis + (d[axis] < 0 ? 1 : 0)));
  }
  return indices;
}

void SplitStream(SeedWriter& seeds, const std::string& name, const Bytes& file) {
  for (const char* target : {"decode_fuzzer", "chunk_fuzzer", "roundtrip_fuzzer", "c_api_fuzzer"})
    seeds.Write(target, name, file);
  auto split = oic::SplitChunks(file, /*check_crc=*/false);
  if (!split.ok() || split->empty() || split->front().type != oic::kChunkHeader) return;
  const std::vector<oic::Chunk>& chunks = *split;
  oic::Header header;
  oic::ByteReader fields(chunks.front().payload);
  oic::FieldReader reader{fields};
  oic::VisitHeaderFields(reader, header);
  const oic::DecodeLimits limits;  // the defaults: seeds may be larger than the fuzzers accept
  if (fields.overrun() || !oic::CheckHeader(header, limits).ok()) return;

  const oic::Chunk* bvo_chunk = nullptr;
  const oic::Chunk* cams_chunk = nullptr;
  const oic::Chunk* tbvo_chunk = nullptr;
  std::vector<const oic::Chunk*> imag_chunks;
  for (const oic::Chunk& c : chunks) {
    if (c.type == oic::kChunkBvo && bvo_chunk == nullptr) bvo_chunk = &c;
    if (c.type == oic::kChunkCameras && cams_chunk == nullptr) cams_chunk = &c;
    if (c.type == oic::kChunkTbvo && tbvo_chunk == nullptr) tbvo_chunk = &c;
    if (c.type == oic::kChunkImage) imag_chunks.push_back(&c);
  }
  if (bvo_chunk != nullptr) {
    Bytes seed = {header.profile};
    PutU16Be(seed, header.octree_resolution - 1);
    seed.insert(seed.end(), bvo_chunk->payload.begin(), bvo_chunk->payload.end());
    seeds.Write("bvo_chunk_fuzzer", name, seed);

    auto bvo = oic::DecodeBvoChunk(bvo_chunk->payload, header, limits);
    if (bvo.ok() && header.profile != static_cast<uint8_t>(oic::Profile::kCm) &&
        bvo->node_count() <= (1u << 16)) {
      Bytes cm = {static_cast<uint8_t>(oic::Profile::kCm)};
      PutU16Be(cm, header.octree_resolution - 1);
      const Bytes chunk = oic::EncodeBvoChunk(*bvo, oic::Profile::kCm);
      cm.insert(cm.end(), chunk.begin(), chunk.end());
      seeds.Write("bvo_chunk_fuzzer", name + "_cm", cm);
    }
    if (bvo.ok()) {
      Bytes voxels;
      PutU16Be(voxels, bvo->resolution() - 1);
      const std::vector<oic::Voxel> all = bvo->ToVoxels();
      const size_t step = std::max<size_t>(1, all.size() / 1024);
      for (size_t i = 0; i < all.size(); i += step) {
        for (uint32_t c : {all[i].x, all[i].y, all[i].z}) PutU16Be(voxels, c);
      }
      seeds.Write("afx_roundtrip_fuzzer", name, voxels);
      seeds.Write("cm_roundtrip_fuzzer", name, voxels);

      if (bvo->node_count() <= (1u << 16) && bvo->voxel_count() <= (1u << 18)) {
        if (tbvo_chunk != nullptr && header.image_count >= 1 && header.image_count <= 256 &&
            tbvo_chunk->payload.size() >= oic::kTbvoChunkHeaderSize) {
          seeds.Write(
              "tbvo_fuzzer", name,
              TbvoSeed(*bvo, header.image_count,
                       std::span<const uint8_t>(tbvo_chunk->payload).subspan(oic::kTbvoChunkHeaderSize)));
        }
        if (!bvo->empty()) {
          const Bytes stream = Check(oic::EncodeTbvo(*bvo, DirectionIndices(*bvo), 6), "TBVO");
          seeds.Write("tbvo_fuzzer", name + "_six", TbvoSeed(*bvo, 6, stream));
        }
      }
    }
  }
  if (cams_chunk == nullptr || header.image_count == 0) return;
  auto cameras = oic::DecodeCamerasChunk(cams_chunk->payload, header.image_count, limits);
  if (!cameras.ok()) return;
  for (size_t i = 0; i < imag_chunks.size() && i < cameras->size(); ++i) {
    const Bytes& payload = imag_chunks[i]->payload;
    const oic::Camera& camera = (*cameras)[i];
    const std::string stem = name + "_imag" + std::to_string(i);
    if (camera.width <= 65536 && camera.height <= 65536) {
      Bytes seed = {0};
      PutU16Le(seed, camera.width - 1);
      PutU16Le(seed, camera.height - 1);
      seed.push_back(static_cast<uint8_t>(i));
      seed.insert(seed.end(), payload.begin(), payload.end());
      seeds.Write("image_decoder_fuzzer", stem, seed);
    }
    oic::ByteReader in(payload);
    oic::ImageChunkHeader h;
    oic::FieldReader fields_reader{in};
    oic::VisitImageChunkFields(fields_reader, h);
    if (in.overrun() || h.colour_bytes > in.remaining() || h.colour_codec < 1 || h.colour_codec > 3) continue;
    const std::span<const uint8_t> colour = in.Bytes(h.colour_bytes);
    const std::span<const uint8_t> alpha = in.Bytes(in.remaining());
    seeds.Write("image_decoder_fuzzer", stem + "_colour", Tagged(h.colour_codec, colour));
    if (!alpha.empty()) seeds.Write("image_decoder_fuzzer", stem + "_alpha", Tagged(1, alpha));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: oic_fuzz_seeds OUT_DIR [FILE.oic ...]\n";
    return 2;
  }
  SeedWriter seeds(argv[1]);
  for (int i = 2; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::cerr << "make_seeds: cannot read " << argv[i] << "\n";
      return 1;
    }
    const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The path below the repository's folders keeps names unique (bitstreams/valid/x.oic -> valid_x.oic).
    std::string name =
        fs::path(argv[i]).parent_path().filename().string() + "_" + fs::path(argv[i]).filename().string();
    SplitStream(seeds, name, file);
  }
  for (const Generated& g : GenerateStreams()) SplitStream(seeds, g.name, g.file);
  WriteImageSeeds(seeds);
  WritePcdSeeds(seeds);
  WriteObjSeeds(seeds);
  std::cout << "make_seeds: " << seeds.written() << " seeds in " << argv[1] << "\n";
  return 0;
}

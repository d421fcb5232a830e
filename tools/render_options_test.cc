// The specs of oicdec --render, and its frame files, without running the tool.
#include "tools/render_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "codec/ingest/image_reader.h"
#include "codec/ingest/oiio.h"
#include "tools/frame_output.h"

namespace oic {
namespace {

TEST(RenderOptions, Views) {
  ViewSpec v = ParseViewSpec("orbit:45,-10").value();
  EXPECT_EQ(v.kind, ViewSpec::Kind::kOrbit);
  EXPECT_EQ(v.azimuth_deg, 45);
  EXPECT_EQ(v.elevation_deg, -10);
  EXPECT_EQ(v.distance, 2.6);
  EXPECT_EQ(ParseViewSpec("orbit:0,0,4.5").value().distance, 4.5);

  v = ParseViewSpec("camera:1,2,3,0,1,0,1.5").value();
  EXPECT_EQ(v.kind, ViewSpec::Kind::kCamera);
  EXPECT_EQ(v.position, (Vec3{1, 2, 3}));
  EXPECT_EQ(v.orientation, (std::array<double, 4>{0, 1, 0, 1.5}));

  v = ParseViewSpec("dir/cams.json").value();
  EXPECT_EQ(v.kind, ViewSpec::Kind::kFile);
  EXPECT_EQ(v.path, "dir/cams.json");
  EXPECT_EQ(v.index, 0u);
  v = ParseViewSpec("a#b.JSON#12").value();
  EXPECT_EQ(v.path, "a#b.JSON");
  EXPECT_EQ(v.index, 12u);

  for (const char* bad : {"orbit:1", "orbit:1,2,3,4", "orbit:1,x", "orbit:1,2,1", "orbit:1,2,0.5",
                          "orbit:nan,1", "orbit:,1", "camera:1,2,3", "camera:0,0,0,0,0,0,1", "cams.txt",
                          "cams.json#", "cams.json#-1", "cams.json#1x", ""}) {
    const auto r = ParseViewSpec(bad);
    EXPECT_FALSE(r.ok()) << bad;
    if (!r.ok()) {
      EXPECT_NE(r.status().message().find("--view"), std::string::npos) << r.status().ToString();
    }
  }
}

TEST(RenderOptions, Modes) {
  EXPECT_EQ(ParseRenderMode("diffuse").value(), RenderMode{});
  EXPECT_EQ(ParseRenderMode("view,lit").value(), (RenderMode{true, false, true}));
  EXPECT_EQ(ParseRenderMode("transparent").value(), (RenderMode{false, true, false}));
  EXPECT_EQ(ParseRenderMode("diffuse,lit").value(), (RenderMode{false, false, true}));
  EXPECT_FALSE(ParseRenderMode("diffuse,view").ok());
  EXPECT_FALSE(ParseRenderMode("shiny").ok());
  EXPECT_FALSE(ParseRenderMode("").ok());
  EXPECT_FALSE(ParseRenderMode("view,").ok());
  EXPECT_EQ(RenderModeName({}), "diffuse");
  EXPECT_EQ(RenderModeName({true, true, true}), "view+transparent+lit");
}

TEST(RenderOptions, LightsMaterialKernel) {
  Light l = ParseLight("dir:0,1,0").value();
  EXPECT_FALSE(l.point);
  EXPECT_EQ(l.vector, (Vec3{0, 1, 0}));
  EXPECT_EQ(l.colour, (std::array<double, 3>{1, 1, 1}));
  l = ParseLight("point:1,-2,3.5,1,0.5,0").value();
  EXPECT_TRUE(l.point);
  EXPECT_EQ(l.vector, (Vec3{1, -2, 3.5}));
  EXPECT_EQ(l.colour, (std::array<double, 3>{1, 0.5, 0}));
  EXPECT_TRUE(ParseLight("point:0,0,0").ok());  // a point light may sit at the origin
  for (const char* bad : {"dir:0,0,0", "dir:1,2", "dir:1,2,3,4", "spot:1,2,3", "point:1,2,3,1,-1,1",
                          "dir:1,2,inf", "dir:+-1,1,1", "dir:++1,1,1"}) {
    EXPECT_FALSE(ParseLight(bad).ok()) << bad;
  }
  const Material m = ParseMaterial("0.1,0.6,0.5,64").value();
  EXPECT_EQ(m.ambient, 0.1);
  EXPECT_EQ(m.shininess, 64);
  EXPECT_FALSE(ParseMaterial("0.1,0.6,0.5").ok());
  EXPECT_FALSE(ParseMaterial("0.1,-0.6,0.5,3").ok());
  const Kernel k = ParseKernel("2,0.01,2").value();
  EXPECT_EQ(k.b, 0.01);
  EXPECT_FALSE(ParseKernel("0,1,1").ok());
  EXPECT_FALSE(ParseKernel("1,1").ok());
}

TEST(RenderOptions, SizeAndBackground) {
  EXPECT_EQ(ParseImageSize("640x480").value(), (std::array<uint32_t, 2>{640, 480}));
  EXPECT_EQ(ParseImageSize("96").value(), (std::array<uint32_t, 2>{96, 96}));
  for (const char* bad : {"0", "640x", "x480", "640x480x2", "-5", "20000", "6.5", "axb", ""}) {
    EXPECT_FALSE(ParseImageSize(bad).ok()) << bad;
  }
  EXPECT_EQ(ParseBackground("0,0,0,0").value(), (std::array<double, 4>{0, 0, 0, 0}));
  EXPECT_EQ(ParseBackground("255,0,51").value(), (std::array<double, 4>{1, 0, 0.2, 1}));
  EXPECT_EQ(ParseBackground("#ff0033").value(), (std::array<double, 4>{1, 0, 0.2, 1}));
  EXPECT_EQ(ParseBackground("#FF003300").value(), (std::array<double, 4>{1, 0, 0.2, 0}));
  for (const char* bad : {"256,0,0", "1,2", "1.5,0,0", "#ff00", "#gg0000", "red"}) {
    EXPECT_FALSE(ParseBackground(bad).ok()) << bad;
  }
}

TEST(FrameOutput, Names) {
  EXPECT_EQ(FrameFileNames("out/spin.png", 3).value(),
            (std::vector<std::string>{"out/spin_0000.png", "out/spin_0001.png", "out/spin_0002.png"}));
  EXPECT_EQ(FrameFileNames("a.b/spin", 2).value(),
            (std::vector<std::string>{"a.b/spin_0000", "a.b/spin_0001"}));
  EXPECT_EQ(FrameFileNames("f%d.exr", 11).value()[10], "f10.exr");
  EXPECT_EQ(FrameFileNames("f%03d-x.png", 2).value()[1], "f001-x.png");
  EXPECT_EQ(FrameFileNames("s.png", 12345).value()[12344], "s_12344.png");
  for (const char* bad : {"f%s.png", "f%d%d.png", "f%.png", "f%0d.png", "100%.png", "f%5d.png"}) {
    EXPECT_FALSE(FrameFileNames(bad, 2).ok()) << bad;
  }
  EXPECT_EQ(FrameFormatFromName("x.EXR").value(), FrameFormat::kExr);
  EXPECT_EQ(FrameFormatFromName("x.png").value(), FrameFormat::kPng);
  EXPECT_EQ(FrameFormatFromName("a.b/x.Jpeg").value(), FrameFormat::kJpeg);
  EXPECT_EQ(FrameFormatFromName("x.jpg").value(), FrameFormat::kJpeg);
  EXPECT_EQ(FrameFormatFromName("exr").value(), FrameFormat::kPng);  // no extension
  EXPECT_EQ(FrameFormatFromName("-").value(), FrameFormat::kPng);
  for (const char* bad : {"x.gif", "x.tif", "x.png.bak", "x.ply"}) {
    const auto format = FrameFormatFromName(bad);
    ASSERT_FALSE(format.ok()) << bad;
    EXPECT_NE(format.status().message().find(std::string("--render '") + bad + "'"), std::string::npos)
        << format.status().message();
  }
}

TEST(FrameOutput, ExrHoldsPremultipliedColourAndDepth) {
  Frame frame;
  frame.width = 3;
  frame.height = 2;
  frame.rgba = {1,    0.5f, 0.25f, 1, 0.8f, 0.6f, 0.4f, 0.5f, 0, 0, 0, 0,
                0.1f, 0.2f, 0.3f,  1, 0,    1,    0,    1,    1, 1, 1, 0.25f};
  const float inf = std::numeric_limits<float>::infinity();
  frame.depth = {1.5f, 2, inf, 3, 4, 5};
  for (bool depth : {false, true}) {
    const std::vector<uint8_t> bytes = EncodeFrameExr(frame, depth).value();
    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open("frame.exr", nullptr, &reader);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    ASSERT_EQ(spec.width, 3);
    ASSERT_EQ(spec.height, 2);
    ASSERT_EQ(spec.nchannels, depth ? 5 : 4);
    EXPECT_EQ(spec.format, OIIO::TypeFloat);
    EXPECT_EQ(spec.channelnames[3], "A");
    std::vector<float> pixels(6 * static_cast<size_t>(spec.nchannels));
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, pixels.data()));
    for (size_t p = 0; p < 6; ++p) {
      const float* px = &pixels[p * static_cast<size_t>(spec.nchannels)];
      for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(px[k], frame.rgba[4 * p + k] * frame.rgba[4 * p + 3]) << p;
      EXPECT_FLOAT_EQ(px[3], frame.rgba[4 * p + 3]);
      if (depth) {
        EXPECT_EQ(px[4], frame.depth[p]) << p;
      }
    }
  }
  const std::vector<uint8_t> png = EncodeFramePng(frame).value();
  EXPECT_EQ(png[1], 'P');
}

// The same frames read back through OpenEXRCore by ingest's reader: float channels R, G, B, A (+ Z), ZIP.
TEST(FrameOutput, ExrReadsBackThroughOpenExrCore) {
  Frame frame;
  frame.width = 40;  // 3 ZIP chunks of 16 lines, the last one short
  frame.height = 37;
  const size_t pixels = size_t{frame.width} * frame.height;
  for (size_t p = 0; p < pixels; ++p) {
    const float a = static_cast<float>(p % 5) / 4;
    frame.rgba.insert(frame.rgba.end(), {static_cast<float>(p) / static_cast<float>(pixels), 0.5f, 1.0f, a});
    frame.depth.push_back(p % 7 == 0 ? std::numeric_limits<float>::infinity() : 1.0f + static_cast<float>(p));
  }
  for (bool depth : {false, true}) {
    const std::vector<uint8_t> bytes = EncodeFrameExr(frame, depth).value();
    const auto image = ReadImageFromMemory(bytes, "exr", pixels);
    ASSERT_TRUE(image.ok()) << image.status().ToString();
    EXPECT_EQ(image->width, frame.width);
    EXPECT_EQ(image->height, frame.height);
    EXPECT_EQ(image->channels, depth ? (std::vector<std::string>{"R", "G", "B", "A", "Z"})
                                     : (std::vector<std::string>{"R", "G", "B", "A"}));
    EXPECT_EQ(image->alpha_channel, 3);
    ASSERT_EQ(image->type, SampleType::kF32);
    const std::vector<float>& samples = std::get<std::vector<float>>(image->samples);
    const size_t n = image->channels.size();
    for (size_t p = 0; p < pixels; ++p) {
      const float* in = &frame.rgba[4 * p];
      for (int k = 0; k < 3; ++k) ASSERT_EQ(samples[p * n + k], in[k] * in[3]) << p;
      ASSERT_EQ(samples[p * n + 3], in[3]) << p;
      if (depth) {
        ASSERT_EQ(samples[p * n + 4], frame.depth[p]) << p;
      }
    }
  }
}

}  // namespace
}  // namespace oic

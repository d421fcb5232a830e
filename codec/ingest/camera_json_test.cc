#include "codec/ingest/camera_json.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "decoder/test_rng.h"

namespace oic {
namespace {

// Bit patterns, so that -0 differs from 0 and every float is compared exactly.
template <size_t N>
std::array<uint32_t, N> Bits(const std::array<float, N>& v) {
  std::array<uint32_t, N> out;
  for (size_t k = 0; k < N; ++k) out[k] = std::bit_cast<uint32_t>(v[k]);
  return out;
}

void ExpectSameBits(const Camera& a, const Camera& b) {
  EXPECT_EQ(Bits(a.position), Bits(b.position));
  EXPECT_EQ(Bits(a.orientation), Bits(b.orientation));
  EXPECT_EQ(Bits(a.field_of_view), Bits(b.field_of_view));
  EXPECT_EQ(std::bit_cast<uint32_t>(a.near_plane), std::bit_cast<uint32_t>(b.near_plane));
  EXPECT_EQ(std::bit_cast<uint32_t>(a.far_plane), std::bit_cast<uint32_t>(b.far_plane));
  EXPECT_EQ(a.orthographic, b.orthographic);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
}

TEST(CameraJsonTest, ParsesEveryField) {
  const std::string text = R"({
    "cameras": [
      {"position": [1.5, -2, 3.25], "orientation": [0, 1, 0, 1.5707964], "fieldOfView": [0.8, 0.6],
       "nearPlane": 0.5, "farPlane": 20, "orthographic": false, "width": 640, "height": 480},
      {"position": [0, 0, -7], "fieldOfView": [4, 3], "nearPlane": 0, "farPlane": 1e3, "width": 40.0,
       "height": 30}
    ]
  })";
  const auto cameras = ParseCamerasJson(text, "rig.json");
  ASSERT_TRUE(cameras.ok()) << cameras.status().ToString();
  ASSERT_EQ(cameras->size(), 2u);
  const Camera& a = (*cameras)[0];
  EXPECT_EQ(a.position, (std::array<float, 3>{1.5f, -2.0f, 3.25f}));
  EXPECT_EQ(a.orientation, (std::array<float, 4>{0.0f, 1.0f, 0.0f, 1.5707964f}));
  EXPECT_EQ(a.field_of_view, (std::array<float, 2>{0.8f, 0.6f}));
  EXPECT_EQ(a.near_plane, 0.5f);
  EXPECT_EQ(a.far_plane, 20.0f);
  EXPECT_FALSE(a.orthographic);
  EXPECT_EQ(a.width, 640u);
  EXPECT_EQ(a.height, 480u);
  const Camera& b = (*cameras)[1];
  EXPECT_EQ(b.position, (std::array<float, 3>{0.0f, 0.0f, -7.0f}));
  EXPECT_EQ(b.orientation, Camera{}.orientation);  // left out: the default
  EXPECT_EQ(b.field_of_view, (std::array<float, 2>{4.0f, 3.0f}));
  EXPECT_EQ(b.near_plane, 0.0f);
  EXPECT_EQ(b.far_plane, 1000.0f);
  EXPECT_TRUE(b.orthographic);  // the DepthImage default
  EXPECT_EQ(b.width, 40u);      // an integral float is an integer
  EXPECT_EQ(b.height, 30u);
}

TEST(CameraJsonTest, MissingMembersTakeDepthImageDefaults) {
  const auto cameras = ParseCamerasJson(R"({"cameras": [{}, {"farPlane": 50}]})", "x.json");
  ASSERT_TRUE(cameras.ok()) << cameras.status().ToString();
  ASSERT_EQ(cameras->size(), 2u);
  // The node defaults, spelt out rather than taken from Camera{}, so a changed default shows up here.
  const Camera& c = (*cameras)[0];
  EXPECT_EQ(c.position, (std::array<float, 3>{0.0f, 0.0f, 10.0f}));
  EXPECT_EQ(c.orientation, (std::array<float, 4>{0.0f, 0.0f, 1.0f, 0.0f}));
  EXPECT_EQ(c.field_of_view, (std::array<float, 2>{0.785398f, 0.785398f}));
  EXPECT_EQ(c.near_plane, 10.0f);
  EXPECT_EQ(c.far_plane, 100.0f);
  EXPECT_TRUE(c.orthographic);
  EXPECT_EQ(c.width, 256u);
  EXPECT_EQ(c.height, 256u);
  Camera expected;
  expected.far_plane = 50;
  EXPECT_EQ((*cameras)[1], expected);

  const auto none = ParseCamerasJson(R"({"cameras": []})", "x.json");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(CameraJsonTest, CanonicalText) {
  Camera c;
  c.position = {-0.0f, 0.1f, 16777216.0f};
  c.orthographic = false;
  c.near_plane = 1;
  c.width = 3;
  const std::string expected =
      "{\n"
      "  \"cameras\": [\n"
      "    {\n"
      "      \"position\": [-0.0, 0.1, 16777216.0],\n"
      "      \"orientation\": [0.0, 0.0, 1.0, 0.0],\n"
      "      \"fieldOfView\": [0.785398, 0.785398],\n"
      "      \"nearPlane\": 1.0,\n"
      "      \"farPlane\": 100.0,\n"
      "      \"orthographic\": false,\n"
      "      \"width\": 3,\n"
      "      \"height\": 256\n"
      "    },\n"
      "    {\n"
      "      \"position\": [0.0, 0.0, 10.0],\n"
      "      \"orientation\": [0.0, 0.0, 1.0, 0.0],\n"
      "      \"fieldOfView\": [0.785398, 0.785398],\n"
      "      \"nearPlane\": 10.0,\n"
      "      \"farPlane\": 100.0,\n"
      "      \"orthographic\": true,\n"
      "      \"width\": 256,\n"
      "      \"height\": 256\n"
      "    }\n"
      "  ]\n"
      "}\n";
  EXPECT_EQ(CamerasToJson({c, Camera{}}), expected);
  EXPECT_EQ(CamerasToJson({}), "{\n  \"cameras\": []\n}\n");
}

// A random finite float of any magnitude (random bits), including subnormals and -0.
float AnyFinite(TestRng& rng) {
  while (true) {
    const float f = std::bit_cast<float>(rng());
    if (std::isfinite(f)) return f;
  }
}

float PositiveBelow(TestRng& rng, float limit) {
  while (true) {
    const float f = std::abs(AnyFinite(rng));
    if (f > 0 && f < limit) return f;
  }
}

TEST(CameraJsonTest, RoundTripIsBitExactForRandomCameras) {
  TestRng rng(7);
  std::vector<Camera> cameras;
  for (int i = 0; i < 2000; ++i) {
    Camera c;
    for (float& v : c.position) v = AnyFinite(rng);
    for (float& v : c.orientation) v = AnyFinite(rng);
    if (i % 5 == 0) c.orientation = {0.0f, -0.0f, 0.0f, 0.0f};
    c.orthographic = (i & 1) != 0;
    for (float& v : c.field_of_view) {
      // Half the time a plain decimal-looking value, half the time any bits.
      v = i % 4 < 2 ? static_cast<float>(rng.Uniform(0.01, 3.14))
                    : PositiveBelow(rng, std::numbers::pi_v<float>);
    }
    float a = PositiveBelow(rng, std::numeric_limits<float>::max());
    float b = PositiveBelow(rng, std::numeric_limits<float>::max());
    if (a == b) b = std::nextafter(a, std::numeric_limits<float>::infinity());
    c.near_plane = std::min(a, b);
    c.far_plane = std::max(a, b);
    if (c.orthographic && i % 3 == 0) c.near_plane = 0;
    c.width = 1 + rng() % 8192;
    c.height = 1 + rng() % 8192;
    ASSERT_TRUE(CheckCamera(c).ok()) << i;
    cameras.push_back(c);
  }
  const std::string text = CamerasToJson(cameras);
  const auto back = ParseCamerasJson(text, "random.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    SCOPED_TRACE(i);
    ExpectSameBits((*back)[i], cameras[i]);
  }
  EXPECT_EQ(CamerasToJson(*back), text);  // canonical: a fixed point
}

// Of all finite floats, only +-7.038531e-26 (bits 0x15ae43fd) have a shortest text that, parsed as double as
// JSON readers do and then rounded to float, lands on the neighbouring float (double rounding). Their text is
// the shortest one of their exact double value instead.
TEST(CameraJsonTest, DoubleRoundingFloatsStillRoundTrip) {
  Camera c;
  c.position = {std::bit_cast<float>(0x15ae43fdu), std::bit_cast<float>(0x95ae43fdu), 7.038531e-26f};
  const std::string text = CamerasToJson({c});
  EXPECT_NE(text.find("\"position\": [7.038530691851209e-26, -7.038530691851209e-26, "), std::string::npos)
      << text;
  const auto back = ParseCamerasJson(text, "t.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameBits((*back)[0], c);
}

TEST(CameraJsonTest, ExtensionStringsAndOptionalSize) {
  CameraJsonExtension extension;
  extension.string_keys = {{"colour", "color"}, {"depth"}};
  extension.size_optional = true;
  const auto entries = ParseCameraEntriesJson(
      R"({"cameras": [{"color": "a b.png", "depth": "d\"1.exr", "height": 9}]})", "rig.json", extension);
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  ASSERT_EQ(entries->size(), 1u);
  EXPECT_EQ((*entries)[0].strings, (std::vector<std::string>{"a b.png", "d\"1.exr"}));
  EXPECT_EQ((*entries)[0].camera.width, 0u);  // left out
  EXPECT_EQ((*entries)[0].camera.height, 9u);
  // Written under the first spelling, escaped; parses back the same.
  std::vector<CameraJsonEntry> written = *entries;
  written[0].camera.width = 4;
  const std::string text = CameraEntriesToJson(written, extension);
  EXPECT_NE(text.find("\"height\": 9,\n      \"colour\": \"a b.png\",\n      \"depth\": \"d\\\"1.exr\"\n"),
            std::string::npos)
      << text;
  const auto again = ParseCameraEntriesJson(text, "rig.json", extension);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ((*again)[0].camera, written[0].camera);
  EXPECT_EQ((*again)[0].strings, written[0].strings);
  // Without the extension, those members are unknown; without size_optional the size is the default.
  EXPECT_EQ(ParseCamerasJson(text, "rig.json").status().message(),
            "rig.json: camera 0: unknown member \"colour\"");
  extension.size_optional = false;
  const auto sized =
      ParseCameraEntriesJson(R"({"cameras": [{"colour": "a", "depth": "b"}]})", "r", extension);
  ASSERT_TRUE(sized.ok());
  EXPECT_EQ((*sized)[0].camera.width, 256u);
}

TEST(CameraJsonTest, ExtensionErrors) {
  CameraJsonExtension extension;
  extension.string_keys = {{"colour", "color"}, {"depth"}};
  auto message = [&](const std::string& camera) {
    return ParseCameraEntriesJson(R"({"cameras": [)" + camera + "]}", "rig.json", extension)
        .status()
        .message();
  };
  EXPECT_EQ(message(R"({"colour": "a", "color": "b", "depth": "c"})"),
            "rig.json: camera 0: give colour or color, not both");
  EXPECT_EQ(message(R"({"colour": "a"})"), "rig.json: camera 0: missing depth");
  EXPECT_EQ(message(R"({"colour": 3, "depth": "c"})"),
            "rig.json: camera 0: colour must be a non-empty string");
  EXPECT_EQ(message(R"({"colour": "", "depth": "c"})"),
            "rig.json: camera 0: colour must be a non-empty string");
  extension.strings_required = false;
  const auto optional = ParseCameraEntriesJson(R"({"cameras": [{"depth": "c"}]})", "rig.json", extension);
  ASSERT_TRUE(optional.ok());
  EXPECT_EQ((*optional)[0].strings, (std::vector<std::string>{"", "c"}));
}

struct ErrorCase {
  std::string text;
  StatusCode code;
  std::string message;
};

TEST(CameraJsonTest, ErrorsNameSourceCameraAndMember) {
  std::vector<ErrorCase> cases = {
      {"[1, 2]", StatusCode::kInvalidArgument,
       "rig.json: the top level must be an object with a \"cameras\" array"},
      {"{}", StatusCode::kInvalidArgument, "rig.json: missing \"cameras\" (an array of camera objects)"},
      {R"({"cameras": {}})", StatusCode::kInvalidArgument,
       "rig.json: \"cameras\" must be an array of camera objects"},
      {R"({"cameras": [], "extra": 1})", StatusCode::kInvalidArgument, "rig.json: unknown member \"extra\""},
      {R"({"cameras": [{}, 5]})", StatusCode::kInvalidArgument, "rig.json: camera 1: must be an object"},
      {R"({"cameras": [{}, {}, {}, {"nearPlane": "1"}]})", StatusCode::kInvalidArgument,
       "rig.json: camera 3: nearPlane must be a number"},
  };
  // One camera's faults, in a file of that camera alone: named "camera 0".
  const ErrorCase camera_cases[] = {
      {R"({"farPlane": null})", StatusCode::kInvalidArgument, "farPlane must be a number"},
      {R"({"position": [1, 2]})", StatusCode::kInvalidArgument, "position must be an array of 3 numbers"},
      {R"({"position": 1})", StatusCode::kInvalidArgument, "position must be an array of 3 numbers"},
      {R"({"orientation": [0, 1, 0, true]})", StatusCode::kInvalidArgument,
       "orientation[3] must be a number"},
      {R"({"position": [0, 1e39, 0]})", StatusCode::kInvalidArgument,
       "position[1] 1e+39 is outside the float range"},
      {R"({"orthographic": 1})", StatusCode::kInvalidArgument, "orthographic must be true or false"},
      {R"({"width": 0})", StatusCode::kInvalidArgument, "width must be a positive integer (0)"},
      {R"({"height": -4})", StatusCode::kInvalidArgument, "height must be a positive integer (-4)"},
      {R"({"width": 2.5})", StatusCode::kInvalidArgument, "width must be a positive integer (2.5)"},
      {R"({"width": 4294967296})", StatusCode::kInvalidArgument,
       "width must be a positive integer (4294967296)"},
      {R"({"width": "256"})", StatusCode::kInvalidArgument, "width must be a positive integer (\"256\")"},
      {R"({"nearPlane": 5, "farPlane": 5})", StatusCode::kInvalidArgument,
       "nearPlane 5 must be less than farPlane 5"},
      {R"({"nearPlane": 6, "farPlane": 5})", StatusCode::kInvalidArgument,
       "nearPlane 6 must be less than farPlane 5"},
      {R"({"nearPlane": -1})", StatusCode::kInvalidArgument, "nearPlane -1 must not be negative"},
      {R"({"orthographic": false, "nearPlane": 0})", StatusCode::kInvalidArgument,
       "nearPlane must be positive for a perspective camera"},
      {R"({"fieldOfView": [1, 0]})", StatusCode::kInvalidArgument, "fieldOfView[1] 0 must be positive"},
      {R"({"orthographic": false, "fieldOfView": [3.5, 1]})", StatusCode::kInvalidArgument,
       "fieldOfView[0] 3.5 must be below pi for a perspective camera"},
      {R"({"orientation": [0, 0, 0, 1]})", StatusCode::kInvalidArgument,
       "orientation turns by 1 about a zero axis"},
      {R"({"nearplane": 1})", StatusCode::kInvalidArgument, "unknown member \"nearplane\""},
      {R"({"width": 65536, "height": 65536})", StatusCode::kLimitExceeded,
       "camera image 65536x65536 exceeds the limit of 67108864 pixels"},
  };
  for (const ErrorCase& c : camera_cases) {
    cases.push_back({R"({"cameras": [)" + c.text + "]}", c.code, "rig.json: camera 0: " + c.message});
  }
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.text);
    const auto result = ParseCamerasJson(c.text, "rig.json");
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.status().code(), c.code);
    EXPECT_EQ(result.status().message(), c.message);
  }
}

TEST(CameraJsonTest, MalformedJsonSaysWhere) {
  for (const char* text : {"", "{\"cameras\": [", "{\"cameras\": [{\"width\": 1,}]}", "{'cameras': []}"}) {
    SCOPED_TRACE(text);
    const auto result = ParseCamerasJson(text, "bad.json");
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(
        result.status().message().starts_with("bad.json: malformed JSON: parse error at line 1, column "))
        << result.status().message();
  }
}

}  // namespace
}  // namespace oic

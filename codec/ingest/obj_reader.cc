#include "codec/ingest/obj_reader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "codec/ingest/file_io.h"
#include "codec/ingest/mesh_texture.h"
#include "codec/ingest/reader_support.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
using Point3 = std::array<float, 3>;
using Point2 = std::array<float, 2>;
using Triangle = std::array<uint32_t, 3>;

// ---------------------------------------------------------------------------------------------------------------
// Words and numbers.

// A UTF-8 byte order mark, which some Windows programs write before the first statement.
std::span<const uint8_t> WithoutBom(std::span<const uint8_t> bytes) {
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) return bytes.subspan(3);
  return bytes;
}

// A statement's words one by one; a word that starts with '#' begins a comment, which ends them.
class Words {
 public:
  explicit Words(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}

  // The next word; empty at the end or at a comment.
  std::string_view Next() {
    while (p_ != end_ && IsBlank(*p_)) ++p_;
    if (p_ == end_ || *p_ == '#') {
      p_ = end_;
      return {};
    }
    const char* start = p_;
    while (p_ != end_ && !IsBlank(*p_)) ++p_;
    return std::string_view(start, static_cast<size_t>(p_ - start));
  }
  // Everything after the words taken so far, blanks trimmed: a name, which may hold blanks and '#'.
  std::string_view Rest() const {
    const char* first = p_;
    const char* last = end_;
    while (first != last && IsBlank(*first)) ++first;
    while (last != first && IsBlank(last[-1])) --last;
    return std::string_view(first, static_cast<size_t>(last - first));
  }

 private:
  const char* p_;
  const char* end_;
};

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// Of a decimal number beyond float's range: whether it is too small (else too large), by the decimal exponent
// of its first digit that is not 0.
bool IsTiny(std::string_view word) {
  size_t i = word.starts_with('-') || word.starts_with('+') ? 1 : 0;
  int64_t integer_digits = 0, zeros_after_point = 0;
  bool point = false, nonzero = false;
  for (; i < word.size() && (word[i] == '.' || (word[i] >= '0' && word[i] <= '9')); ++i) {
    if (word[i] == '.') {
      point = true;
    } else if (word[i] != '0' || nonzero) {
      nonzero = true;
      if (!point) ++integer_digits;
    } else if (point) {
      ++zeros_after_point;
    }
  }
  const int64_t lead = integer_digits > 0 ? integer_digits - 1 : -zeros_after_point - 1;
  if (i + 1 >= word.size()) return lead < 0;  // no exponent
  const std::string_view exponent = word.substr(word[i + 1] == '+' ? i + 2 : i + 1);
  int64_t e = 0;
  const auto [ptr, ec] = std::from_chars(exponent.data(), exponent.data() + exponent.size(), e);
  if (ec == std::errc::result_out_of_range) return exponent.starts_with('-');
  // lead + e < 0, without overflow (lead is within the word's length of 0).
  return e >= 0 ? lead < 0 && lead + e < 0 : e < -lead;
}

// word as a float, correctly rounded (a leading '+' allowed; a value too small for float is 0); `what` says
// what the statement takes, for the message.
Status ParseFloat(std::string_view word, std::string_view what, float* out) {
  const char* first = word.data();
  const char* last = first + word.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  if (ec == std::errc::result_out_of_range && ptr == last) {
    if (!IsTiny(word)) {
      return Corrupt("'", TokenAt(word.data(), last), "' is beyond float's range (", what, ")");
    }
    *out = word.starts_with('-') ? -0.0f : 0.0f;
    return Status::Ok();
  }
  if (ec != std::errc() || ptr != last) {
    return Corrupt("'", TokenAt(word.data(), last), "' is not a number (", what, ")");
  }
  if (!std::isfinite(*out)) return Corrupt("'", TokenAt(word.data(), last), "' is not finite (", what, ")");
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------------------------
// OBJ text.

// The statements of text: its lines, one that ends in '\' joined to the next.
class Statements {
 public:
  explicit Statements(std::span<const uint8_t> bytes) : lines_(WithoutBom(bytes)) {}

  // The next statement without its line end; false at the end.
  bool Next(std::string_view* text) {
    std::string_view line, body;
    if (!lines_.Next(&line)) return false;
    first_line_ = lines_.line_number();
    if (!Continues(line, &body)) {
      *text = line;
      return true;
    }
    joined_.assign(body);
    while (true) {
      joined_ += ' ';
      if (!lines_.Next(&line)) break;  // a '\' on the last line continues into nothing
      if (!Continues(line, &body)) {
        joined_.append(line);
        break;
      }
      joined_.append(body);
    }
    *text = joined_;
    return true;
  }
  size_t line() const { return first_line_; }  // 1-based: the statement's first line

 private:
  // Whether line ends in '\' (blanks may follow it); body: what comes before the '\'.
  static bool Continues(std::string_view line, std::string_view* body) {
    size_t end = line.size();
    while (end > 0 && IsBlank(line[end - 1])) --end;
    if (end == 0 || line[end - 1] != '\\') return false;
    *body = line.substr(0, end - 1);
    return true;
  }

  HeaderLines lines_;
  size_t first_line_ = 0;
  std::string joined_;
};

struct Corner {
  uint32_t v = 0;       // 0-based index of a v line
  uint32_t vt = kNone;  // of a vt line, or none
};

struct Face {
  uint32_t first;     // into ObjText::corners
  uint32_t count;     // corners, >= 3
  uint32_t material;  // into ObjText::materials; 0: before any usemtl
  uint32_t line;
  bool has_uv;
};

struct Library {
  std::string name;  // the rest of the mtllib line
  size_t line;
};

// What an OBJ file holds, indices resolved.
struct ObjText {
  std::vector<Point3> positions;
  std::vector<Point3> colours;  // empty (no v line has one) or parallel to positions
  std::vector<Point2> uvs;
  std::vector<Corner> corners;
  std::vector<Face> faces;
  std::vector<std::string> materials = {""};  // the usemtl names; 0 is "none"
  std::vector<Library> libraries;
};

// The largest positive index of a kind, and where it was first seen: indices may point forward, so they are
// checked against the counts at the end.
struct Farthest {
  uint64_t index = 0;  // 1-based; 0: none yet
  size_t line = 0;

  void See(uint64_t i, size_t at) {
    if (i > index) {
      index = i;
      line = at;
    }
  }
  Status Check(uint64_t count, const char* kind) const {
    if (index <= count) return Status::Ok();
    return Corrupt("line ", line, ": ", kind, " index ", index, ", but the file has ", count, " ", kind,
                   " lines");
  }
};

enum class CornerForm : uint8_t { kV, kVVt, kVVtVn, kVVn };

class ObjParser {
 public:
  explicit ObjParser(std::span<const uint8_t> bytes) : statements_(bytes) {}

  StatusOr<ObjText> Parse() {
    std::string_view text;
    while (statements_.Next(&text)) {
      Words words(text);
      const std::string_view keyword = words.Next();
      Status status = Status::Ok();
      if (keyword == "v") {
        status = ParseVertex(words);
      } else if (keyword == "vt") {
        status = ParseUv(words);
      } else if (keyword == "vn") {
        ++normals_;
      } else if (keyword == "f" || keyword == "fo") {  // fo: the face outline of old files, a face
        status = ParseFace(words);
      } else if (keyword == "usemtl") {
        UseMaterial(words.Rest());
      } else if (keyword == "mtllib") {
        if (!words.Rest().empty()) obj_.libraries.push_back({std::string(words.Rest()), statements_.line()});
      }  // else: p, l, o, g, s, mg, comments, free-form geometry, anything else: ignored
      if (!status.ok()) return status.WithContext(StrCat("line ", statements_.line(), ": "));
    }
    OIC_RETURN_IF_ERROR(farthest_v_.Check(obj_.positions.size(), "v"));
    OIC_RETURN_IF_ERROR(farthest_vt_.Check(obj_.uvs.size(), "vt"));
    OIC_RETURN_IF_ERROR(farthest_vn_.Check(normals_, "vn"));
    return std::move(obj_);
  }

 private:
  static constexpr std::string_view kVertexForm = "v takes x y z, x y z w or x y z r g b";

  Status ParseVertex(Words& words) {
    std::array<float, 6> value{};
    size_t n = 0;
    for (std::string_view word = words.Next(); !word.empty(); word = words.Next()) {
      if (n == value.size()) return Corrupt("more than ", n, " numbers (", kVertexForm, ")");
      OIC_RETURN_IF_ERROR(ParseFloat(word, kVertexForm, &value[n++]));
    }
    if (n != 3 && n != 4 && n != 6) return Corrupt(n, " numbers (", kVertexForm, ")");
    Point3 p = {value[0], value[1], value[2]};
    if (n == 4) {
      if (value[3] == 0) return Corrupt("w is 0 (x y z w is the point (x/w, y/w, z/w))");
      for (float& c : p) c /= value[3];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        return Corrupt("(x/w, y/w, z/w) is not finite (w = ", value[3], ")");
      }
    }
    if (n == 6 && obj_.colours.empty()) obj_.colours.assign(obj_.positions.size(), Point3{1, 1, 1});
    if (n == 6 || !obj_.colours.empty()) {
      obj_.colours.push_back(n == 6 ? Point3{value[3], value[4], value[5]} : Point3{1, 1, 1});
    }
    obj_.positions.push_back(p);
    return Status::Ok();
  }

  Status ParseUv(Words& words) {
    static constexpr std::string_view kForm = "vt takes u [v [w]]";
    std::array<float, 3> value{};
    size_t n = 0;
    for (std::string_view word = words.Next(); !word.empty(); word = words.Next()) {
      if (n == value.size()) return Corrupt("more than ", n, " numbers (", kForm, ")");
      OIC_RETURN_IF_ERROR(ParseFloat(word, kForm, &value[n++]));
    }
    if (n == 0) return Corrupt("no numbers (", kForm, ")");
    obj_.uvs.push_back({value[0], value[1]});
    return Status::Ok();
  }

  Status ParseFace(Words& words) {
    const size_t first = obj_.corners.size();
    std::string_view first_word;
    CornerForm form = CornerForm::kV;
    for (std::string_view word = words.Next(); !word.empty(); word = words.Next()) {
      Corner corner;
      CornerForm this_form = CornerForm::kV;
      OIC_RETURN_IF_ERROR(ParseCorner(word, &corner, &this_form));
      if (first_word.empty()) {
        first_word = word;
        form = this_form;
      } else if (this_form != form) {
        return Corrupt("corner '", word, "' is not of the form of the face's first, '", first_word,
                       "' (v, v/vt, v/vt/vn or v//vn: one form a face)");
      }
      obj_.corners.push_back(corner);
    }
    const size_t count = obj_.corners.size() - first;
    if (count < 3) return Corrupt("a face of ", count, " corners; a face needs 3 or more");
    if (obj_.corners.size() > kNone) return LimitExceeded("more than 2^32 face corners");
    obj_.faces.push_back({static_cast<uint32_t>(first), static_cast<uint32_t>(count), material_,
                          static_cast<uint32_t>(std::min<size_t>(statements_.line(), kNone)),
                          form == CornerForm::kVVt || form == CornerForm::kVVtVn});
    return Status::Ok();
  }

  // One corner: v, v/vt, v/vt/vn or v//vn.
  Status ParseCorner(std::string_view word, Corner* corner, CornerForm* form) {
    std::array<std::string_view, 3> part;
    size_t parts = 0;
    size_t start = 0;
    while (true) {
      const size_t slash = word.find('/', start);
      if (parts == part.size()) {
        return Corrupt("corner '", word, "' has more than 3 indices (v, v/vt, v/vt/vn or v//vn)");
      }
      part[parts++] =
          word.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
      if (slash == std::string_view::npos) break;
      start = slash + 1;
    }
    const bool no_vt = parts == 3 && part[1].empty();
    if (part[0].empty() || (parts == 2 && part[1].empty()) || (parts == 3 && part[2].empty())) {
      return Corrupt("corner '", word, "' is not v, v/vt, v/vt/vn or v//vn");
    }
    *form = parts == 1   ? CornerForm::kV
            : parts == 2 ? CornerForm::kVVt
            : no_vt      ? CornerForm::kVVn
                         : CornerForm::kVVtVn;
    OIC_RETURN_IF_ERROR(ResolveIndex(word, part[0], obj_.positions.size(), "v", farthest_v_, &corner->v));
    if (parts >= 2 && !no_vt) {
      OIC_RETURN_IF_ERROR(ResolveIndex(word, part[1], obj_.uvs.size(), "vt", farthest_vt_, &corner->vt));
    }
    if (parts == 3) {
      uint32_t unused;
      OIC_RETURN_IF_ERROR(ResolveIndex(word, part[2], normals_, "vn", farthest_vn_, &unused));
    }
    return Status::Ok();
  }

  // A 1-based index, or a negative one counting back from the `count` lines of its kind so far, made 0-based.
  Status ResolveIndex(std::string_view corner, std::string_view text, uint64_t count, const char* kind,
                      Farthest& farthest, uint32_t* out) {
    int64_t i = 0;
    const char* first = text.data();
    const char* last = first + text.size();
    if (*first == '+' && text.size() > 1 && first[1] != '-') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, i);
    if (ec != std::errc() || ptr != last) {
      return Corrupt("corner '", corner, "': '", text, "' is not an index of a ", kind, " line");
    }
    if (i == 0) return Corrupt("corner '", corner, "': index 0 (OBJ counts ", kind, " lines from 1)");
    if (i > 0) {
      if (static_cast<uint64_t>(i) > kNone) {
        return Corrupt("corner '", corner, "': index ", i, " of a ", kind, " line is past 2^32");
      }
      farthest.See(static_cast<uint64_t>(i), statements_.line());
      *out = static_cast<uint32_t>(i - 1);
      return Status::Ok();
    }
    if (static_cast<uint64_t>(-(i + 1)) >= count) {
      return Corrupt("corner '", corner, "': index ", i, " counts back past the ", count, " ", kind,
                     " lines before it");
    }
    *out = static_cast<uint32_t>(static_cast<int64_t>(count) + i);
    return Status::Ok();
  }

  void UseMaterial(std::string_view name) {
    if (name.empty()) return;
    const auto [it, added] = material_slots_.try_emplace(std::string(name), obj_.materials.size());
    if (added) obj_.materials.emplace_back(name);
    material_ = static_cast<uint32_t>(it->second);
  }

  Statements statements_;
  ObjText obj_;
  uint64_t normals_ = 0;
  Farthest farthest_v_, farthest_vt_, farthest_vn_;
  std::map<std::string, size_t> material_slots_;
  uint32_t material_ = 0;
};

// ---------------------------------------------------------------------------------------------------------------
// MTL text.

struct MtlMaterial {
  std::array<float, 3> diffuse = {0.6f, 0.6f, 0.6f};  // assimp's default, for a material without Kd
  float alpha = 1;
  std::string texture;  // map_Kd's file as written; empty for none
  std::string library;  // the library that named the texture
};

struct TextureOption {
  std::string_view name;
  int values;    // that must follow
  int optional;  // numbers that may follow those
  bool numeric;
};

// The options a texture statement may carry before its file (the MTL specification's and -cc).
constexpr TextureOption kTextureOptions[] = {
    {"-blendu", 1, 0, false}, {"-blendv", 1, 0, false}, {"-bm", 1, 0, true},       {"-boost", 1, 0, true},
    {"-cc", 1, 0, false},     {"-clamp", 1, 0, false},  {"-imfchan", 1, 0, false}, {"-mm", 2, 0, true},
    {"-o", 1, 2, true},       {"-s", 1, 2, true},       {"-t", 1, 2, true},        {"-texres", 1, 0, true},
    {"-type", 1, 0, false}};

std::string TextureOptionNames() {
  std::string names;
  for (const TextureOption& o : kTextureOptions) names += StrCat(names.empty() ? "" : " ", o.name);
  return names;
}

// Parses one library into materials (by name: a name defined again goes on with the same material, as in
// assimp).
class MtlParser {
 public:
  MtlParser(std::span<const uint8_t> bytes, std::string library,
            std::map<std::string, MtlMaterial>* materials)
      : lines_(WithoutBom(bytes)), library_(std::move(library)), materials_(materials) {}

  Status Parse() {
    std::string_view line;
    while (lines_.Next(&line)) {
      Words words(line);
      const std::string_view keyword = words.Next();
      Status status = Status::Ok();
      if (EqualsIgnoringCase(keyword, "newmtl")) {
        if (words.Rest().empty()) {
          status = Corrupt("newmtl names no material");
        } else {
          current_ = &(*materials_)[std::string(words.Rest())];
        }
      } else if (current_ == nullptr) {
        continue;  // before the first newmtl: nothing to give it to
      } else if (EqualsIgnoringCase(keyword, "Kd")) {
        status = ParseDiffuse(words);
      } else if (EqualsIgnoringCase(keyword, "d")) {
        std::string_view word = words.Next();
        if (word == "-halo") word = words.Next();  // a dissolve that depends on the view: its factor
        status = OneNumber(word, words, "d takes an alpha, or -halo and one", &current_->alpha);
      } else if (EqualsIgnoringCase(keyword, "Tr")) {
        float transparency = 0;
        status = OneNumber(words.Next(), words, "Tr takes a transparency", &transparency);
        current_->alpha = 1 - transparency;
      } else if (EqualsIgnoringCase(keyword, "map_Kd")) {
        status = ParseTexture(words);
      }
      if (!status.ok()) return status.WithContext(StrCat("line ", lines_.line_number(), ": "));
    }
    return Status::Ok();
  }

 private:
  Status ParseDiffuse(Words& words) {
    static constexpr std::string_view kForm = "Kd takes r g b, or r for a grey";
    std::array<float, 3> rgb;
    size_t n = 0;
    for (std::string_view word = words.Next(); !word.empty(); word = words.Next()) {
      if (n == 0 && (word == "spectral" || word == "xyz")) {
        return Unsupported("Kd ", word, " is not read; oic takes Kd r g b");
      }
      if (n == 3) return Corrupt("more than 3 numbers (", kForm, ")");
      OIC_RETURN_IF_ERROR(ParseFloat(word, kForm, &rgb[n++]));
    }
    if (n != 1 && n != 3) return Corrupt(n, " numbers (", kForm, ")");
    current_->diffuse = n == 1 ? std::array<float, 3>{rgb[0], rgb[0], rgb[0]} : rgb;
    return Status::Ok();
  }

  static Status OneNumber(std::string_view word, Words& words, std::string_view form, float* out) {
    if (word.empty()) return Corrupt("no number (", form, ")");
    OIC_RETURN_IF_ERROR(ParseFloat(word, form, out));
    if (!words.Next().empty()) return Corrupt("more than one number (", form, ")");
    return Status::Ok();
  }

  // map_Kd [options] FILE: the options and their values skipped, the rest of the line the file.
  Status ParseTexture(Words& words) {
    while (true) {
      Words after = words;
      const std::string_view word = after.Next();
      if (word.empty() || word.front() != '-') break;
      const TextureOption* option = nullptr;
      for (const TextureOption& o : kTextureOptions) {
        if (EqualsIgnoringCase(word, o.name)) option = &o;
      }
      if (option == nullptr) {
        return Unsupported("map_Kd option '", word, "' is none of ", TextureOptionNames());
      }
      for (int k = 0; k < option->values; ++k) {
        const std::string_view value = after.Next();
        if (value.empty()) return Corrupt("map_Kd option ", option->name, " without its value");
        float number;
        if (option->numeric) OIC_RETURN_IF_ERROR(ParseFloat(value, StrCat("after ", option->name), &number));
      }
      // Optional numbers, as long as a word is left for the file.
      for (int k = 0; k < option->optional; ++k) {
        Words probe = after;
        float number;
        if (!ParseFloat(probe.Next(), "", &number).ok() || probe.Next().empty()) break;
        after.Next();
      }
      words = after;
    }
    const std::string_view file = words.Rest();
    if (file.empty()) return Corrupt("map_Kd names no file");
    current_->texture = std::string(file);
    current_->library = library_;
    return Status::Ok();
  }

  HeaderLines lines_;
  std::string library_;
  std::map<std::string, MtlMaterial>* materials_;
  MtlMaterial* current_ = nullptr;
};

// ---------------------------------------------------------------------------------------------------------------
// Triangulation, as assimp's TriangulateProcess does it, with the same float arithmetic so that the same
// diagonals come out.

Point3 Minus(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
float Dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 Normalized(const Point3& v) {
  const float length = std::sqrt(Dot(v, v));
  if (length == 0) return v;
  const float inverse = 1.0f / length;
  return {v[0] * inverse, v[1] * inverse, v[2] * inverse};
}

// The corner a quad is fanned from: the concave one (its two angles to the opposite corner add up to more
// than pi), else the first.
int QuadFanCorner(const std::array<Point3, 4>& p) {
  constexpr float kPi = 3.1415926538f;  // assimp's AI_MATH_PI_F
  for (int i = 0; i < 4; ++i) {
    const Point3 left = Normalized(Minus(p[(i + 3) % 4], p[i]));
    const Point3 diagonal = Normalized(Minus(p[(i + 2) % 4], p[i]));
    const Point3 right = Normalized(Minus(p[(i + 1) % 4], p[i]));
    if (std::acos(Dot(left, diagonal)) + std::acos(Dot(right, diagonal)) > kPi) return i;
  }
  return 0;
}

// The polygon projected onto the coordinate plane most nearly its own (by its Newell normal), mirrored where
// needed so that it runs counter-clockwise.
void Project(const std::vector<Point3>& p, std::vector<Point2>* q) {
  const size_t n = p.size();
  float xy = 0, yz = 0, zx = 0;
  for (size_t t = 0; t < n; ++t) {
    const Point3& low = p[t];
    const Point3& mid = p[(t + 1) % n];
    const Point3& high = p[(t + 2) % n];
    xy += mid[0] * (high[1] - low[1]);
    yz += mid[1] * (high[2] - low[2]);
    zx += mid[2] * (high[0] - low[0]);
  }
  const Point3 normal = {yz, zx, xy};
  const float ax = std::fabs(normal[0]), ay = std::fabs(normal[1]), az = std::fabs(normal[2]);
  int a = 0, b = 1;
  float sign = normal[2];
  if (ax > ay) {
    if (ax > az) {
      a = 1;
      b = 2;
      sign = normal[0];
    }
  } else if (ay > az) {
    a = 2;
    b = 0;
    sign = normal[1];
  }
  if (sign < 0) std::swap(a, b);
  q->resize(n);
  for (size_t t = 0; t < n; ++t) (*q)[t] = {p[t][a], p[t][b]};
}

// assimp's GetArea2D: half the signed area, negative for a counter-clockwise triangle.
double Area(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * (a[0] * (static_cast<double>(c[1]) - b[1]) + b[0] * (static_cast<double>(a[1]) - c[1]) +
                c[0] * (static_cast<double>(b[1]) - a[1]));
}

// assimp's PointInTriangle2D: p strictly inside triangle (a, b, c), by barycentric coordinates.
bool StrictlyInside(const Point2& a, const Point2& b, const Point2& c, const Point2& p) {
  const Point2 v0 = {b[0] - a[0], b[1] - a[1]}, v1 = {c[0] - a[0], c[1] - a[1]},
               v2 = {p[0] - a[0], p[1] - a[1]};
  auto dot = [](const Point2& x, const Point2& y) { return x[0] * y[0] + x[1] * y[1]; };
  const double d00 = dot(v0, v0), d11 = dot(v1, v1), d01 = dot(v0, v1), d02 = dot(v0, v2), d12 = dot(v1, v2);
  const double denominator = d00 * d11 - d01 * d01;
  if (denominator == 0.0) return false;
  const double inverse = 1.0 / denominator;
  const double u = (d11 * d02 - d01 * d12) * inverse;
  const double v = (d00 * d12 - d01 * d02) * inverse;
  return u > 0 && v > 0 && u + v < 1;
}

// Whether no corner turns the other way (the ear clipper's test of a convex corner, at every corner).
bool IsConvex(const std::vector<Point2>& q) {
  const size_t n = q.size();
  for (size_t t = 0; t < n; ++t) {
    if (Area(q[(t + n - 1) % n], q[t], q[(t + 1) % n]) > 0) return false;
  }
  return true;
}

// Triangles (as corner numbers) of the projected polygon q of 5 or more corners: ear clipping as assimp does
// it, starting from corner 0 and going round. Where no ear is left (a polygon that is not simple) assimp
// drops the rest; here the rest is fanned.
void ClipEars(const std::vector<Point2>& q, std::vector<char>& done, std::vector<Triangle>* out) {
  const int n = static_cast<int>(q.size());
  done.assign(q.size(), 0);
  int left = n, prev = n - 1, next = 0, ear = 0;
  while (left > 3) {
    int wraps = 0;
    bool found = false;
    for (ear = next;; prev = ear, ear = next) {
      for (next = ear + 1; done[static_cast<size_t>(next >= n ? (next = 0) : next)]; ++next) {
      }
      if (next < ear && ++wraps == 2) break;
      const Point2 &p0 = q[prev], &p1 = q[ear], &p2 = q[next];
      if (Area(p0, p1, p2) > 0) continue;  // a reflex corner
      int t = 0;
      for (; t < n; ++t) {
        const Point2& v = q[t];
        if (v != p1 && v != p2 && v != p0 && StrictlyInside(p0, p1, p2, v)) break;
      }
      if (t != n) continue;
      found = true;
      break;
    }
    if (!found) break;
    out->push_back({static_cast<uint32_t>(prev), static_cast<uint32_t>(ear), static_cast<uint32_t>(next)});
    done[ear] = 1;
    --left;
  }
  std::vector<uint32_t> rest;
  for (int t = 0; t < n; ++t) {
    if (!done[t]) rest.push_back(static_cast<uint32_t>(t));
  }
  for (size_t k = 1; k + 1 < rest.size(); ++k) out->push_back({rest[0], rest[k], rest[k + 1]});
}

// ---------------------------------------------------------------------------------------------------------------
// Materials: the libraries, what they define, and the warnings about what they lack.

struct Materials {
  std::map<std::string, MtlMaterial> defined;
  std::vector<std::string> warnings;
};

std::string QuotedList(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += StrCat(out.empty() ? "" : ", ", "'", name, "'");
  return out;
}

std::string Portable(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  return name;
}

std::string UnopenedLibraryWarning(const std::string& name) {
  return StrCat(
      "material library '", name,
      "' (mtllib) cannot be opened: an OBJ read from standard input or memory has no folder to find it in");
}

std::string MissingLibraryWarning(const std::string& path) {
  return StrCat("material library '", path, "' (mtllib) cannot be found");
}

// The usemtl names that no library read defines, or none.
std::optional<std::string> UndefinedMaterialsWarning(const ObjText& obj, const Materials& materials) {
  std::set<std::string> undefined;
  for (size_t m = 1; m < obj.materials.size(); ++m) {
    if (materials.defined.count(obj.materials[m]) == 0) undefined.insert(obj.materials[m]);
  }
  if (undefined.empty()) return std::nullopt;
  return StrCat(undefined.size() == 1 ? "material " : "materials ", QuotedList(undefined),
                undefined.size() == 1 ? " is" : " are",
                " defined in no material library that was read: white (the default colour) instead");
}

// Reads the libraries an OBJ file names through the side files.
class LibraryReader {
 public:
  LibraryReader(const std::string& obj_path, const ObjSideFiles& files, Materials* out)
      : obj_path_(obj_path), files_(files), out_(out) {
    // Named as assimp names them: the OBJ's folder as written, '/', the name.
    const size_t slash = obj_path.find_last_of("\\/");
    folder_ = slash == std::string::npos ? "" : obj_path.substr(0, slash + 1);
  }

  Status Read(const std::vector<Library>& libraries) {
    for (const Library& library : libraries) OIC_RETURN_IF_ERROR(ReadNamed(library.name));
    // Assimp reads <the OBJ's name>.mtl in place of a library it cannot open.
    if (!missing_.empty() && obj_path_.size() >= 3) {
      OIC_RETURN_IF_ERROR(TryRead(obj_path_.substr(0, obj_path_.size() - 3) + "mtl").status());
    }
    for (const std::string& path : missing_) out_->warnings.push_back(MissingLibraryWarning(path));
    return Status::Ok();
  }

 private:
  // The rest of an mtllib line: one file of that name, else each word of it one.
  Status ReadNamed(const std::string& name) {
    OIC_ASSIGN_OR_RETURN(const bool whole, TryRead(Where(name)));
    if (whole) return Status::Ok();
    Words words(name);
    std::vector<std::string> names;
    for (std::string_view word = words.Next(); !word.empty(); word = words.Next()) names.emplace_back(word);
    if (names.size() < 2) names = {name};
    for (const std::string& one : names) {
      OIC_ASSIGN_OR_RETURN(const bool found, TryRead(Where(one)));
      if (!found) missing_.insert(Where(one));
    }
    return Status::Ok();
  }

  std::string Where(const std::string& name) const {
    const std::string portable = Portable(name);
    return portable.starts_with('/') ? portable : folder_ + portable;
  }

  // Whether the library at path could be opened (then it is parsed, once).
  StatusOr<bool> TryRead(const std::string& path) {
    if (read_.count(path) != 0) return true;
    StatusOr<std::vector<uint8_t>> bytes = files_.read_library(path);
    if (!bytes.ok()) return false;
    read_.insert(path);
    const Status parsed = MtlParser(*bytes, path, &out_->defined).Parse();
    if (!parsed.ok()) return parsed.WithContext(StrCat("material library ", path, ": "));
    return true;
  }

  const std::string& obj_path_;
  const ObjSideFiles& files_;
  Materials* out_;
  std::string folder_;
  std::set<std::string> read_, missing_;
};

// obj_path empty: from memory, where no library is opened.
StatusOr<Materials> ReadLibraries(const ObjText& obj, const std::string& obj_path,
                                  const ObjSideFiles& files) {
  Materials out;
  if (obj_path.empty() || !files.read_library) {
    std::set<std::string> names;
    for (const Library& library : obj.libraries) names.insert(library.name);
    for (const std::string& name : names) out.warnings.push_back(UnopenedLibraryWarning(name));
  } else {
    OIC_RETURN_IF_ERROR(LibraryReader(obj_path, files, &out).Read(obj.libraries));
  }
  if (std::optional<std::string> warning = UndefinedMaterialsWarning(obj, out)) {
    out.warnings.push_back(*std::move(warning));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// The Mesh.

using Colour = std::array<double, 4>;

struct Slot {                             // one usemtl name (or none)
  const MtlMaterial* material = nullptr;  // nullptr: none, or defined in no library read: white
  bool used = false;                      // by a face
  int32_t texture = -2;                   // into Mesh::textures; -1 none, -2 not looked up yet
  Colour colour() const {
    if (material == nullptr) return {1, 1, 1, 1};
    return {material->diffuse[0], material->diffuse[1], material->diffuse[2], material->alpha};
  }
};

struct VertexKey {
  uint32_t v, vt, group;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  size_t operator()(const VertexKey& k) const {
    return std::hash<uint64_t>()((uint64_t{k.v} << 32 | k.vt) * 0x9E3779B97F4A7C15ull ^ k.group);
  }
};

class MeshBuilder {
 public:
  MeshBuilder(const ObjText& obj, const Materials& materials, const std::string& obj_path,
              const ObjSideFiles& files, const ObjLimits& limits)
      : obj_(obj), obj_path_(obj_path), files_(files), limits_(limits), slots_(obj.materials.size()) {
    for (size_t m = 1; m < slots_.size(); ++m) {
      const auto it = materials.defined.find(obj.materials[m]);
      if (it != materials.defined.end()) slots_[m].material = &it->second;
    }
  }

  StatusOr<Mesh> Build() {
    for (const Face& face : obj_.faces) slots_[face.material].used = true;
    const Slot* first_used = nullptr;
    bool same_colour = true;
    for (const Slot& slot : slots_) {
      if (!slot.used) continue;
      if (first_used == nullptr) first_used = &slot;
      same_colour = same_colour && slot.colour() == first_used->colour();
    }
    if (first_used != nullptr && same_colour) {
      for (int k = 0; k < 4; ++k) mesh_.base_colour[k] = UnitToByte(first_used->colour()[k]);
    }
    for (const Face& face : obj_.faces) {
      if (face.has_uv) OIC_RETURN_IF_ERROR(LookUpTexture(slots_[face.material]));
    }
    textured_ = !mesh_.textures.empty();
    // Colours are baked into the vertices when the materials differ or the vertices have their own.
    bake_ = !same_colour || !obj_.colours.empty();
    per_material_ = !same_colour;
    first_vertex_.assign(obj_.positions.size(), kNone);
    mesh_.triangles.reserve(obj_.faces.size());
    for (const Face& face : obj_.faces) OIC_RETURN_IF_ERROR(AddFace(face));
    if (mesh_.triangles.empty()) return InvalidArgument("contains no triangles");
    // One texture used by every triangle needs no per-triangle index (see Mesh::triangle_textures).
    const bool all_first =
        std::all_of(triangle_textures_.begin(), triangle_textures_.end(), [](int32_t t) { return t == 0; });
    if (textured_ && !(mesh_.textures.size() == 1 && all_first)) {
      mesh_.triangle_textures = std::move(triangle_textures_);
    }
    return std::move(mesh_);
  }

 private:
  Status LookUpTexture(Slot& slot) {
    if (slot.texture != -2) return Status::Ok();
    slot.texture = -1;
    if (slot.material == nullptr || slot.material->texture.empty()) return Status::Ok();
    const std::string name = Portable(slot.material->texture);
    std::vector<std::string> candidates;
    if (fs::path(name).is_absolute()) {
      candidates = {name};
    } else {
      for (const std::string& beside : {slot.material->library, obj_path_}) {
        fs::path folder = fs::path(beside).parent_path();
        if (folder.empty()) folder = ".";
        const std::string candidate = (folder / name).string();
        if (std::find(candidates.begin(), candidates.end(), candidate) == candidates.end()) {
          candidates.push_back(candidate);
        }
      }
    }
    std::string key;
    for (const std::string& c : candidates) key += fs::path(c).lexically_normal().string() + '\n';
    if (const auto it = textures_.find(key); it != textures_.end()) {
      slot.texture = it->second;
      return Status::Ok();
    }
    if (!files_.read_texture) {
      return Unsupported("texture '", slot.material->texture,
                         "' is an external file, which this read cannot open");
    }
    OIC_ASSIGN_OR_RETURN(Texture texture, files_.read_texture(candidates));
    slot.texture = static_cast<int32_t>(mesh_.textures.size());
    mesh_.textures.push_back(std::move(texture));
    textures_.emplace(key, slot.texture);
    return Status::Ok();
  }

  // The Mesh vertex of a corner of a face of material `material`: one per v line, and more where the vt (when
  // there are textures) or the baked material colour differ.
  StatusOr<uint32_t> VertexOf(const Corner& corner, uint32_t material, size_t line) {
    const uint32_t vt = textured_ ? corner.vt : kNone;
    const uint32_t group = per_material_ ? material : 0;
    uint32_t& first = first_vertex_[corner.v];
    if (first != kNone && vertex_key_[first].vt == vt && vertex_key_[first].group == group) return first;
    const VertexKey key = {corner.v, vt, group};
    if (first != kNone) {
      if (const auto it = other_vertices_.find(key); it != other_vertices_.end()) return it->second;
    }
    if (mesh_.positions.size() >= std::min<uint64_t>(limits_.max_vertices, kNone)) {
      return LimitExceeded("line ", line, ": more than ", std::min<uint64_t>(limits_.max_vertices, kNone),
                           " vertices");
    }
    const uint32_t index = static_cast<uint32_t>(mesh_.positions.size());
    (first == kNone ? first : other_vertices_[key]) = index;
    vertex_key_.push_back(key);
    mesh_.positions.push_back(obj_.positions[corner.v]);
    if (bake_) {
      // Vertex colour times material colour when the materials differ; base_colour then stays white.
      const Point3 c = obj_.colours.empty() ? Point3{1, 1, 1} : obj_.colours[corner.v];
      const Colour m = per_material_ ? slots_[material].colour() : Colour{1, 1, 1, 1};
      mesh_.vertex_colours.push_back({UnitToByte(double{c[0]} * m[0]), UnitToByte(double{c[1]} * m[1]),
                                      UnitToByte(double{c[2]} * m[2]), UnitToByte(m[3])});
    }
    if (textured_) mesh_.uvs.push_back(vt == kNone ? Point2{0, 0} : obj_.uvs[vt]);
    return index;
  }

  // local_: the face's triangles as its corner numbers.
  Status Triangulate(const Face& face) {
    const size_t n = face.count;
    local_.clear();
    if (n == 3) {
      local_.push_back({0, 1, 2});
      return Status::Ok();
    }
    points_.resize(n);
    for (size_t k = 0; k < n; ++k) points_[k] = obj_.positions[obj_.corners[face.first + k].v];
    if (n == 4) {
      const uint32_t s =
          static_cast<uint32_t>(QuadFanCorner({points_[0], points_[1], points_[2], points_[3]}));
      local_.push_back({s, (s + 1) % 4, (s + 2) % 4});
      local_.push_back({s, (s + 2) % 4, (s + 3) % 4});
      return Status::Ok();
    }
    Project(points_, &projected_);
    if (n <= limits_.max_ear_clipped_corners) {
      ClipEars(projected_, done_, &local_);
    } else if (IsConvex(projected_)) {
      // What ear clipping gives a convex polygon: the fan from its last corner.
      const uint32_t last = static_cast<uint32_t>(n - 1);
      for (uint32_t k = 0; k + 1 < last; ++k) local_.push_back({last, k, k + 1});
    } else {
      return LimitExceeded("line ", face.line, ": a concave face of ", n, " corners; oic ear-clips up to ",
                           limits_.max_ear_clipped_corners);
    }
    return Status::Ok();
  }

  Status AddFace(const Face& face) {
    const size_t n = face.count;
    ids_.resize(n);
    for (size_t k = 0; k < n; ++k) {
      OIC_ASSIGN_OR_RETURN(ids_[k], VertexOf(obj_.corners[face.first + k], face.material, face.line));
    }
    OIC_RETURN_IF_ERROR(Triangulate(face));
    if (mesh_.triangles.size() + local_.size() > limits_.max_triangles) {
      return LimitExceeded("line ", face.line, ": more than ", limits_.max_triangles, " triangles");
    }
    const int32_t texture = face.has_uv ? slots_[face.material].texture : -1;
    for (const Triangle& t : local_) {
      mesh_.triangles.push_back({ids_[t[0]], ids_[t[1]], ids_[t[2]]});
      triangle_textures_.push_back(texture);
    }
    return Status::Ok();
  }

  const ObjText& obj_;
  const std::string& obj_path_;
  const ObjSideFiles& files_;
  const ObjLimits& limits_;
  std::vector<Slot> slots_;
  bool textured_ = false, bake_ = false, per_material_ = false;
  Mesh mesh_;
  std::vector<int32_t> triangle_textures_;
  std::map<std::string, int32_t> textures_;  // by the candidate paths
  std::vector<uint32_t> first_vertex_;       // per v line: its first Mesh vertex
  std::vector<VertexKey> vertex_key_;        // per Mesh vertex
  std::unordered_map<VertexKey, uint32_t, VertexKeyHash> other_vertices_;
  // Scratch for one face.
  std::vector<uint32_t> ids_;
  std::vector<Triangle> local_;
  std::vector<Point3> points_;
  std::vector<Point2> projected_;
  std::vector<char> done_;
};

StatusOr<Mesh> Read(std::span<const uint8_t> bytes, const std::string& path, const ObjSideFiles& files,
                    std::vector<std::string>* warnings, const ObjLimits& limits) {
  OIC_ASSIGN_OR_RETURN(const ObjText obj, ObjParser(bytes).Parse());
  OIC_ASSIGN_OR_RETURN(const Materials materials, ReadLibraries(obj, path, files));
  OIC_ASSIGN_OR_RETURN(Mesh mesh, MeshBuilder(obj, materials, path, files, limits).Build());
  if (warnings != nullptr)
    warnings->insert(warnings->end(), materials.warnings.begin(), materials.warnings.end());
  return mesh;
}

}  // namespace

ObjSideFiles ObjFilesOnDisk() {
  ObjSideFiles files;
  files.read_library = [](const std::string& path) { return ReadFileBytes(path); };
  files.read_texture = [](const std::vector<std::string>& candidates) {
    for (const std::string& path : candidates) {
      std::error_code ec;
      if (fs::exists(path, ec)) return ReadTextureFile(path);
    }
    return ReadTextureFile(candidates.front());
  };
  return files;
}

StatusOr<Mesh> ReadObj(std::span<const uint8_t> bytes, const std::string& path, const ObjSideFiles& files,
                       std::vector<std::string>* warnings, const ObjLimits& limits) {
  return InContext(Read(bytes, path, files, warnings, limits),
                   path.empty() ? "OBJ: " : StrCat("'", path, "': OBJ: "));
}

StatusOr<Mesh> ReadObjFromMemory(std::span<const uint8_t> bytes, std::vector<std::string>* warnings,
                                 const ObjLimits& limits) {
  return ReadObj(bytes, "", ObjSideFiles(), warnings, limits);
}

StatusOr<Mesh> ReadObjFile(const std::string& path, std::vector<std::string>* warnings,
                           const ObjLimits& limits) {
  const ObjSideFiles files = ObjFilesOnDisk();
  return ReadWholeFile(path, "OBJ", [&](std::span<const uint8_t> bytes) {
    return Read(bytes, path, files, warnings, limits);
  });
}

}  // namespace oic
